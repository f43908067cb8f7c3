#include "appld/costmap.hpp"

#include "appld/distance_field.hpp"

namespace appld {

Costmap::Costmap(std::vector<std::uint8_t> lethal, int width, int height, double resolution,
                 Point2 origin)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  if (!(resolution > 0.0)) throw Error("costmap: resolution must be positive");
  distance_ =
      std::make_shared<const std::vector<float>>(distanceField(lethal, width, height, resolution));
}

std::vector<std::uint8_t> Costmap::lethal() const {
  std::vector<std::uint8_t> out(distance_->size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = lethalAt(i);
  return out;
}

}  // namespace appld
