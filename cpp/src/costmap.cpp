#include "appld/costmap.hpp"

#include "appld/distance_field.hpp"

namespace appld {

Costmap::Costmap(std::vector<std::uint8_t> lethal, int width, int height, double resolution,
                 Point2 origin)
    : lethal_(std::move(lethal)),
      width_(width),
      height_(height),
      resolution_(resolution),
      origin_(origin) {
  if (!(resolution > 0.0)) throw Error("costmap: resolution must be positive");
  distance_ = distanceField(lethal_, width, height, resolution);
}

}  // namespace appld
