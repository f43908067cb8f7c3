#include "appld/costmap.hpp"

#include <string>

#include "appld/distance_field.hpp"

namespace appld {

Costmap::Costmap(std::vector<std::uint8_t> lethal, int width, int height, double resolution,
                 Point2 origin)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  checkGridGeometry("costmap", width, height, resolution, origin);
  if (lethal.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw Error("costmap: the lethal mask has " + std::to_string(lethal.size()) +
                " cells, expected " + std::to_string(static_cast<long long>(width) * height));
  distance_ =
      std::make_shared<const std::vector<float>>(distanceField(lethal, width, height, resolution));
}

std::vector<std::uint8_t> Costmap::lethal() const {
  std::vector<std::uint8_t> out(distance_->size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = lethalAt(i);
  return out;
}

}  // namespace appld
