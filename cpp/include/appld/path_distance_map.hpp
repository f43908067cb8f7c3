// base_local_planner's MapGrid: for every cell of the local costmap, the 4-connected
// grid distance (in cells) to the nearest cell of the global path, and to the local
// goal (the last path point inside the window). Cells within the inscribed radius of
// an obstacle are blocked, as MapGrid blocks inscribed cells; because they are taken
// from the distance field and not from an inflated cost, the maps do not depend on
// the tuned inflation_radius and are computed once per frame.
#pragma once

#include <cstdint>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/inflation.hpp"

namespace appld {

struct PathDistanceMaps {
  static constexpr std::uint16_t kUnreachable = 0xFFFF;
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> path_dist;
  std::vector<std::uint16_t> goal_dist;
  Point2 local_goal;
  bool has_path = false;  // false when no path cell lies inside the window
};

// Whether the maps treat cell `i` as an obstacle: within the inscribed radius of a
// lethal cell.
inline bool pathMapBlocked(const Costmap& map, std::size_t i, double inscribed_radius) {
  return map.distance()[i] <= inscribed_radius + kDistanceTolerance;
}

APPLD_API PathDistanceMaps computePathDistanceMaps(const Costmap& costmap,
                                                   const std::vector<Point2>& path,
                                                   double inscribed_radius);

}  // namespace appld
