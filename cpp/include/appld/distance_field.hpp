// Euclidean distance from every cell centre to the nearest lethal cell centre, in
// metres: an exact transform, bit for bit the float values OpenCV's precise
// distanceTransform gives (the sqrt of the integer squared cell distance, times the
// resolution as a float). Lethal cells get 0; with no lethal cell anywhere every cell
// gets +inf.
#pragma once

#include <cstdint>
#include <vector>

#include "appld/types.hpp"

namespace appld {

APPLD_API void computeDistanceField(const std::uint8_t* lethal, int width, int height,
                                    double resolution, float* out);

APPLD_API std::vector<float> distanceField(const std::vector<std::uint8_t>& lethal, int width,
                                           int height, double resolution);

}  // namespace appld
