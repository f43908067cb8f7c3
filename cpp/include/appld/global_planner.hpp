// Dijkstra over a costmap with navfn's cell costs: 50 + 0.8 * inflation cost, lethal
// and inscribed cells blocked, 8-connected moves (navfn interpolates a 4-connected
// potential; diagonal steps weighted by sqrt(2) give a similar shortest path on a
// grid). Like navfn, the search runs from the goal outward once, giving a navigation
// function from which the path from any start is traced cheaply, so a replay or a
// closed-loop run can plan from every frame's pose against one computation. A start
// or goal standing inside a blocked cell is moved to the nearest free cell first, as a
// robot whose footprint brushes an inflated wall still has to be able to plan.
#pragma once

#include <functional>
#include <queue>
#include <utility>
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
  // `map` must outlive this object (or the next update()).
  NavigationFunction(const Costmap& map, const Point2& goal, const GlobalPlannerConfig& config);

  // World-frame path from `start` to the goal, one point per cell centre, starting at
  // `start` and ending at the goal. Throws appld::Error when the start lies outside
  // the map or cannot reach the goal. The search from the goal runs only until the
  // start's cell is settled and resumes from there on the next call: Dijkstra's pops
  // come in (potential, cell) order however often it stops, so every path is the one
  // the whole search gives. Not safe to call from two threads at once.
  std::vector<Point2> pathFrom(const Point2& start);

  // Moves onto `map`, a costmap of the same geometry (the next snapshot of a sensed
  // costmap). When every cell the search has read so far is blocked alike and, where
  // free, costs the same on `map`, the search so far is exactly what a fresh search on
  // `map` would have done up to here, so it is kept; otherwise the search starts over.
  // Either way the paths are a fresh NavigationFunction's on `map`. Returns whether the
  // search was kept. Throws appld::Error when the geometry differs, or (having started
  // over) as the constructor does.
  bool update(const Costmap& map);

 private:
  void price(const Costmap& map, std::vector<std::uint8_t>& blocked,
             std::vector<float>& cell_cost) const;
  void start();
  // Pops until `cell` is settled or nothing is left to pop.
  void settle(int cell);

  const Costmap* map_;
  GlobalPlannerConfig config_;
  std::vector<std::uint8_t> blocked_;
  std::vector<float> cell_cost_;
  // Cells whose blocked flag or cost the search has read (the goal's snap, every
  // settled cell and its neighbours).
  std::vector<std::uint8_t> read_;
  std::vector<std::uint8_t> settled_;
  std::vector<int> next_;  // toward the goal; -1 at the goal and where unreachable
  std::vector<float> potential_;
  std::priority_queue<std::pair<float, int>, std::vector<std::pair<float, int>>,
                      std::greater<std::pair<float, int>>>
      open_;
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
