// The simulated environment: a static occupancy grid in metres. Cell (0, 0) has its
// lower-left corner at `origin`; row index grows with y. Used by the ray caster, the
// simulator's collision checks and as a static map for global planning.
#pragma once

#include <cstdint>
#include <vector>

#include "appld/types.hpp"

namespace appld {

class APPLD_API World {
 public:
  // `occupied` holds width*height cells, row-major, non-zero = occupied.
  World(std::vector<std::uint8_t> occupied, int width, int height, double resolution,
        Point2 origin);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  Point2 origin() const { return origin_; }
  const std::vector<std::uint8_t>& cells() const { return cells_; }

  bool inBounds(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  // Outside the grid counts as occupied: the world is closed.
  bool occupiedCell(int cx, int cy) const {
    return !inBounds(cx, cy) || cells_[static_cast<std::size_t>(cy) * width_ + cx] != 0;
  }
  bool occupiedAt(double x, double y) const;
  void worldToCell(double x, double y, int& cx, int& cy) const;

 private:
  std::vector<std::uint8_t> cells_;
  int width_;
  int height_;
  double resolution_;
  Point2 origin_;
};

}  // namespace appld
