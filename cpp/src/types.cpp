#include "appld/types.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace appld {

double normalizeAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

void checkGridGeometry(const char* what, int width, int height, double resolution, Point2 origin) {
  const std::string name(what);
  if (width <= 0 || height <= 0) throw Error(name + ": width and height must be positive");
  if (static_cast<double>(width) * height > kMaxGridCells) {
    throw Error(name + ": a " + std::to_string(width) + " x " + std::to_string(height) +
                " grid has more than 2^28 cells");
  }
  // Negated comparisons: a NaN fails them.
  if (!(resolution >= kMinGridResolution && resolution <= kMaxGridResolution)) {
    char shown[32];
    std::snprintf(shown, sizeof shown, "%g", resolution);  // to_string prints 1e-300 as 0.000000
    throw Error(name + ": resolution " + shown +
                " m per cell is outside [1e-4, 1e3] (a finite number of metres per cell)");
  }
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y))
    throw Error(name + ": origin is not finite");
}

}  // namespace appld
