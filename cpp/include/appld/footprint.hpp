// The robot's footprint polygon in the body frame, padded like costmap_2d's
// `footprint_padding`, with the inscribed and circumscribed radii derived from it.
#pragma once

#include <vector>

#include "appld/types.hpp"

namespace appld {

class APPLD_API Footprint {
 public:
  explicit Footprint(std::vector<Point2> polygon);

  // Jackal: +-0.21 m x +-0.165 m padded by 0.1 m.
  static Footprint jackal();
  // The Jackal's own outline, unpadded (what touches an obstacle).
  static Footprint jackalBody();
  // A regular polygon approximating a circular robot of the given radius.
  static Footprint circle(double radius, int sides = 16);

  // Moves every vertex `padding` metres outward along the axes, as costmap_2d does.
  Footprint padded(double padding) const;

  const std::vector<Point2>& polygon() const { return polygon_; }
  // Distance from the origin to the nearest edge.
  double inscribedRadius() const { return inscribed_; }
  // Distance from the origin to the farthest vertex.
  double circumscribedRadius() const { return circumscribed_; }

  // Vertices placed at `pose` in the world frame.
  std::vector<Point2> at(const Pose2D& pose) const;
  // Whether a body-frame point lies inside the polygon.
  bool contains(const Point2& p) const;

 private:
  std::vector<Point2> polygon_;
  double inscribed_ = 0.0;
  double circumscribed_ = 0.0;
};

}  // namespace appld
