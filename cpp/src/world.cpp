#include "appld/world.hpp"

#include <cmath>
#include <string>

namespace appld {

World::World(std::vector<std::uint8_t> occupied, int width, int height, double resolution,
             Point2 origin)
    : cells_(std::move(occupied)),
      width_(width),
      height_(height),
      resolution_(resolution),
      origin_(origin) {
  checkGridGeometry("world", width, height, resolution, origin);
  if (cells_.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw Error("world: occupancy has " + std::to_string(cells_.size()) + " cells, expected " +
                std::to_string(static_cast<long long>(width) * height));
  }
}

void World::worldToCell(double x, double y, int& cx, int& cy) const {
  cx = static_cast<int>(std::floor((x - origin_.x) / resolution_));
  cy = static_cast<int>(std::floor((y - origin_.y) / resolution_));
}

bool World::occupiedAt(double x, double y) const {
  int cx, cy;
  worldToCell(x, y, cx, cy);
  return occupiedCell(cx, cy);
}

}  // namespace appld
