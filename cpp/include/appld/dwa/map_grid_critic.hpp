// Path and goal distance terms: the MapGrid distances at the rollout's last point, as
// TrajectoryPlanner takes them. A point whose cell cannot reach the plan or the local
// goal makes the rollout illegal (ROS's cost -2). With bias_scaling kResolution (what
// TrajectoryPlannerROS does with meter_scoring) the distances count in metres, else in
// cells (see DwaBiasScaling).
#pragma once

#include "appld/costmap.hpp"
#include "appld/dwa/dwa_config.hpp"
#include "appld/path_distance_map.hpp"

namespace appld::dwa {

struct MapGridScore {
  double path_dist;
  double goal_dist;
  bool reachable;
};

inline MapGridScore mapGridScore(const DistanceGrid& path, const DistanceGrid& goal,
                                 std::size_t cell_index, double unit) {
  const auto p = path.at(cell_index);
  const auto g = goal.at(cell_index);
  if (p == DistanceGrid::kUnreachable || g == DistanceGrid::kUnreachable) {
    return {0.0, 0.0, false};
  }
  return {p * unit, g * unit, true};
}

// The length one grid step counts for in the cost.
inline double mapGridUnit(const DwaFixedConfig& config, double resolution) {
  return config.bias_scaling == DwaBiasScaling::kResolution ? resolution : 1.0;
}

// The goal distance MapGrid holds for cell (cx, cy), in cells, as createTrajectories
// reads it at an in-place rotation's look-ahead point: the BFS distance where the local
// goal is reachable; otherwise obstacleCosts() (the map's cell count) for a blocked
// cell the BFS met, i.e. one next to a reached cell, and unreachableCellCosts() (count
// + 1) for every other cell. Both are finite, so a rotation looking at such a cell
// still beats the initial DBL_MAX.
inline double mapGridGoalDistance(const DistanceGrid& goal, const Costmap& map,
                                  const MapGridBlocking& blocking, int cx, int cy) {
  const std::size_t i = map.index(cx, cy);
  const auto g = goal.at(i);
  if (g != DistanceGrid::kUnreachable) return g;
  const double cells = static_cast<double>(map.width()) * map.height();
  if (!blocking.blocked(map, i)) return cells + 1.0;
  const int nx[4] = {cx - 1, cx + 1, cx, cx};
  const int ny[4] = {cy, cy, cy - 1, cy + 1};
  for (int k = 0; k < 4; ++k) {
    if (map.inBounds(nx[k], ny[k]) &&
        goal.at(map.index(nx[k], ny[k])) != DistanceGrid::kUnreachable) {
      return cells;
    }
  }
  return cells + 1.0;
}

}  // namespace appld::dwa
