// A costmap snapshot as the planners see it: a lethal grid and its Euclidean
// distance field. Only the field is stored: a cell is lethal exactly where its distance
// is 0. Costs are not stored either: they depend on inflation_radius, a tuned parameter,
// and follow from the distance through InflationModel. The field never changes after
// construction, so copies share it. Cell (0, 0) has its lower-left corner at `origin`;
// row index grows with y.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "appld/types.hpp"

namespace appld {

class APPLD_API Costmap {
 public:
  Costmap() = default;
  // Builds from a lethal mask (non-zero = lethal) and computes the distance field.
  Costmap(std::vector<std::uint8_t> lethal, int width, int height, double resolution,
          Point2 origin);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  Point2 origin() const { return origin_; }
  // 1 for a lethal cell, else 0, row-major (derived from the field on each call).
  std::vector<std::uint8_t> lethal() const;
  bool lethalAt(std::size_t i) const { return (*distance_)[i] <= 0.0f; }
  const std::vector<float>& distance() const { return *distance_; }
  // Whether `other` holds the very same field (a copy of this costmap, or a costmap built
  // from it): its memory is counted once.
  bool sharesField(const Costmap& other) const { return distance_ == other.distance_; }

  bool inBounds(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  // Like costmap_2d's worldToMap: false when the point lies outside the grid.
  bool worldToCell(double x, double y, int& cx, int& cy) const {
    // Divided, as Costmap2D::worldToMap does: multiplying by the inverse puts a point
    // exactly on a cell boundary (origin + 0.15 at 0.05 m) into the other cell.
    const double fx = (x - origin_.x) / resolution_;
    const double fy = (y - origin_.y) / resolution_;
    // Compared as doubles before the cast: a NaN or a coordinate beyond int's range (a
    // rollout from a huge velocity) would make the cast undefined and index out of bounds.
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return false;
    cx = static_cast<int>(fx);
    cy = static_cast<int>(fy);
    return true;
  }
  Point2 cellCenter(int cx, int cy) const {
    return {origin_.x + (cx + 0.5) * resolution_, origin_.y + (cy + 0.5) * resolution_};
  }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + cx;
  }
  // Metres from this cell's centre to the nearest lethal cell's centre.
  float distanceAt(int cx, int cy) const { return (*distance_)[index(cx, cy)]; }

 private:
  std::shared_ptr<const std::vector<float>> distance_ =
      std::make_shared<const std::vector<float>>();
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  Point2 origin_;
};

}  // namespace appld
