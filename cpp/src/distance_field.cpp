#include "appld/distance_field.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace appld {

void computeDistanceField(const std::uint8_t* lethal, int width, int height, double resolution,
                          float* out) {
  if (width <= 0 || height <= 0) throw Error("distance field: empty grid");
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (std::none_of(lethal, lethal + n, [](std::uint8_t v) { return v != 0; })) {
    std::fill(out, out + n, std::numeric_limits<float>::infinity());
    return;
  }
  // distanceTransform measures to the nearest zero pixel: lethal cells become 0.
  cv::Mat src(height, width, CV_8UC1);
  for (std::size_t i = 0; i < n; ++i) src.data[i] = lethal[i] ? 0 : 255;
  cv::Mat dst(height, width, CV_32FC1, out);
  cv::distanceTransform(src, dst, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const float scale = static_cast<float>(resolution);
  for (std::size_t i = 0; i < n; ++i) out[i] *= scale;
}

std::vector<float> distanceField(const std::vector<std::uint8_t>& lethal, int width, int height,
                                 double resolution) {
  if (lethal.size() != static_cast<std::size_t>(width) * height) {
    throw Error("distance field: grid size does not match width*height");
  }
  std::vector<float> out(lethal.size());
  computeDistanceField(lethal.data(), width, height, resolution, out.data());
  return out;
}

}  // namespace appld
