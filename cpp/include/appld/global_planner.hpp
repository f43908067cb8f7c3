// Dijkstra from the robot to the goal over a costmap, with navfn's cell costs:
// 50 + 0.8 * inflation cost, lethal and inscribed cells blocked, 8-connected moves
// (navfn interpolates a 4-connected potential; diagonal steps weighted by sqrt(2)
// give a similar shortest path on a grid). A robot or goal standing inside a
// blocked cell is moved to the nearest free cell first, as a robot whose footprint
// brushes an inflated wall still has to be able to plan.
#pragma once

#include <vector>

#include "appld/costmap.hpp"
#include "appld/inflation.hpp"

namespace appld {

struct GlobalPlannerConfig {
  InflationParams inflation;  // the global costmap's inflation (fixed, not tuned)
  double neutral_cost = 50.0;
  double cost_factor = 0.8;
  double snap_radius = 0.5;  // how far a blocked start/goal may be moved, metres
};

// World-frame path from `start` to `goal`, one point per cell centre, ending at `goal`.
// Throws appld::Error when the goal is outside the map or unreachable.
APPLD_API std::vector<Point2> planGlobalPath(const Costmap& costmap, const Point2& start,
                                             const Point2& goal,
                                             const GlobalPlannerConfig& config);

}  // namespace appld
