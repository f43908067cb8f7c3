// Path and goal distance terms: the path/goal BFS distances (metres, meter_scoring)
// at the rollout's last point, as TrajectoryPlanner takes them. A point whose cell
// cannot reach the path or goal makes the rollout illegal.
#pragma once

#include "appld/costmap.hpp"
#include "appld/path_distance_map.hpp"

namespace appld::dwa {

struct MapGridScore {
  double path_dist;  // metres
  double goal_dist;  // metres
  bool reachable;
};

inline MapGridScore mapGridScore(const PathDistanceMaps& maps, std::size_t cell_index,
                                 double resolution) {
  const auto p = maps.path_dist[cell_index];
  const auto g = maps.goal_dist[cell_index];
  if (p == PathDistanceMaps::kUnreachable || g == PathDistanceMaps::kUnreachable) {
    return {0.0, 0.0, false};
  }
  return {p * resolution, g * resolution, true};
}

// The goal distance MapGrid holds for cell (cx, cy), in cells, as createTrajectories
// reads it at an in-place rotation's look-ahead point: the BFS distance where the local
// goal is reachable; otherwise obstacleCosts() (the map's cell count) for a blocked
// cell the BFS met, i.e. one next to a reached cell, and unreachableCellCosts() (count
// + 1) for every other cell. Both are finite, so a rotation looking at such a cell
// still beats the initial DBL_MAX.
inline double mapGridGoalDistance(const PathDistanceMaps& maps, const Costmap& map, int cx, int cy,
                                  double inscribed_radius) {
  const std::size_t i = map.index(cx, cy);
  const auto g = maps.goal_dist[i];
  if (g != PathDistanceMaps::kUnreachable) return g;
  const double cells = static_cast<double>(map.width()) * map.height();
  if (!pathMapBlocked(map, i, inscribed_radius)) return cells + 1.0;
  const int nx[4] = {cx - 1, cx + 1, cx, cx};
  const int ny[4] = {cy, cy, cy - 1, cy + 1};
  for (int k = 0; k < 4; ++k) {
    if (map.inBounds(nx[k], ny[k]) &&
        maps.goal_dist[map.index(nx[k], ny[k])] != PathDistanceMaps::kUnreachable) {
      return cells;
    }
  }
  return cells + 1.0;
}

}  // namespace appld::dwa
