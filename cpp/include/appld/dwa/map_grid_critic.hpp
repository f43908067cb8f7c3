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

}  // namespace appld::dwa
