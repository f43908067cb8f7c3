// Dijkstra over a costmap with navfn's cell costs: 50 + 0.8 * inflation cost, lethal
// and inscribed cells blocked, 8-connected moves (navfn interpolates a 4-connected
// potential; diagonal steps weighted by sqrt(2) give a similar shortest path on a
// grid). Like navfn, the search runs from the goal outward, giving a navigation
// function from which the path from any start is traced cheaply, so a replay or a
// closed-loop run can plan from every frame's pose against one computation; it runs
// only as far as the starts asked for need, and follows a changing (sensed) map by
// undoing only the part of the search the change could affect. A start
// or goal standing inside a blocked cell is moved to the nearest free cell first, as a
// robot whose footprint brushes an inflated wall still has to be able to plan.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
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
  // `map` must outlive this object, or the next update() to return.
  NavigationFunction(const Costmap& map, const Point2& goal, const GlobalPlannerConfig& config);

  // World-frame path from `start` to the goal, one point per cell centre, starting at
  // `start` and ending at the goal. Throws appld::Error when the start lies outside
  // the map or cannot reach the goal. The search from the goal runs only until the
  // start's cell is settled and resumes from there on the next call: Dijkstra's pops
  // come in (potential, cell) order however often it stops, so every path is the one
  // the whole search gives. Not safe to call from two threads at once.
  std::vector<Point2> pathFrom(const Point2& start);

  // Moves onto `map`, a costmap of the same geometry (the next snapshot of a sensed
  // costmap; the previous map must still be alive, as only cells whose distance
  // differs between the two are priced again), keeping as much of the search as stays valid: the
  // pops before the first one that read a cell whose blocked flag or (where free) cost differs on
  // `map` are exactly what a fresh search on `map` would begin with, so the search rolls back to
  // just before that pop and resumes from there. Every path is then a fresh
  // NavigationFunction's on `map`. Returns how many settled cells were kept. Throws
  // appld::Error when the geometry differs, or (having started over) as the
  // constructor does.
  std::size_t update(const Costmap& map);

 private:
  static constexpr int kNever = std::numeric_limits<int>::max();

  void start();
  // Pops until `cell` is settled or nothing is left to pop.
  void settle(int cell);
  // Undoes every pop from the `keep`-th on (0 < keep <= pops so far).
  void rollBack(int keep);

  const Costmap* map_;
  GlobalPlannerConfig config_;
  std::vector<std::uint8_t> blocked_;
  std::vector<float> cell_cost_;
  // Per cell: the pop that settled it, and the first pop that read its blocked flag or
  // cost (-1: the goal's snap), kNever for none.
  std::vector<int> popped_at_;
  std::vector<int> read_at_;
  std::vector<int> order_;  // settled cells in pop order
  std::vector<int> next_;   // toward the goal; -1 at the goal and where unreachable
  std::vector<float> potential_;
  // A binary min-heap of (potential, cell), packed into one integer each (std::push_heap
  // with std::greater), kept as a plain vector so that rollBack can filter it. No two
  // entries are equal (a cell is queued again only at a lower potential), so the pops
  // come in the same order from any min-heap.
  std::vector<std::uint64_t> open_;
  std::vector<int> stamp_;  // rollBack's scratch marks
  int stamp_value_ = 0;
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
