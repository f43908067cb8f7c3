// Dijkstra over a costmap with navfn's cell costs: 50 + 0.8 * inflation cost, lethal
// and inscribed cells blocked, 8-connected moves (navfn interpolates a 4-connected
// potential; diagonal steps weighted by sqrt(2) give a similar shortest path on a
// grid). Like navfn, the search runs from the goal outward once, giving a navigation
// function from which the path from any start is traced cheaply, so a replay or a
// closed-loop run can plan from every frame's pose against one computation. A start
// or goal standing inside a blocked cell is moved to the nearest free cell first, as a
// robot whose footprint brushes an inflated wall still has to be able to plan.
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

class APPLD_API NavigationFunction {
 public:
  // Throws appld::Error when the goal lies outside the map or inside an obstacle.
  // `map` must outlive this object.
  NavigationFunction(const Costmap& map, const Point2& goal, const GlobalPlannerConfig& config);

  // World-frame path from `start` to the goal, one point per cell centre, starting at
  // `start` and ending at the goal. Throws appld::Error when the start lies outside
  // the map or cannot reach the goal.
  std::vector<Point2> pathFrom(const Point2& start) const;

 private:
  const Costmap* map_;
  GlobalPlannerConfig config_;
  std::vector<std::uint8_t> blocked_;
  std::vector<int> next_;  // toward the goal; -1 at the goal and where unreachable
  std::vector<float> potential_;
  Point2 goal_;
  int goal_index_ = -1;
};

// Replay's and the closed loop's global planner for a robot of this inscribed radius
// (one definition, so a replayed run plans the paths the run planned): the map inflated
// to 0.25 m past the inscribed radius, so paths keep that clearance where there is room.
APPLD_API GlobalPlannerConfig globalPlannerFor(double inscribed_radius);

// base_local_planner's prunePlan (prune_plan: true): drops points from the front of the
// kept plan while they lie 1 m or more from the robot, stopping at the first one nearer.
// A plan with no point within 1 m is emptied, as ROS empties it. Returns whether any
// point went.
APPLD_API bool prunePlan(const Pose2D& robot, std::vector<Point2>& plan);

// One-shot form: the path from `start` to `goal`.
APPLD_API std::vector<Point2> planGlobalPath(const Costmap& costmap, const Point2& start,
                                             const Point2& goal, const GlobalPlannerConfig& config);

}  // namespace appld
