// The distance field as the library computed it before it had its own transform:
// OpenCV's exact (DIST_MASK_PRECISE) Euclidean transform, scaled to metres. The
// reference the library's field must match bit for bit; used by the tests and
// bench_frame only.
#pragma once

#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace appld_reference {

inline std::vector<float> openCvField(const std::vector<std::uint8_t>& lethal, int w, int h,
                                      double res) {
  cv::Mat src(h, w, CV_8UC1);
  for (std::size_t i = 0; i < lethal.size(); ++i) src.data[i] = lethal[i] ? 0 : 255;
  std::vector<float> out(lethal.size());
  cv::Mat dst(h, w, CV_32FC1, out.data());
  cv::distanceTransform(src, dst, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const float scale = static_cast<float>(res);
  for (float& v : out) v *= scale;
  return out;
}

}  // namespace appld_reference
