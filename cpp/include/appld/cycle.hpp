// One control cycle from raw inputs, for callers that have a scan and a pose but no
// replay cache: build a fresh local costmap from the scan, plan a global path on it
// toward the goal when none is given, compute the path/goal distance maps and call
// the planner. Replay and the simulator precompute these parts instead.
#pragma once

#include <vector>

#include "appld/laser_scan.hpp"
#include "appld/local_planner.hpp"
#include "appld/rolling_costmap.hpp"

namespace appld {

// Throws appld::Error for a non-finite pose, velocity or goal, or when no global
// path to the goal exists in the local costmap.
APPLD_API PlanResult planFromScan(LocalPlanner& planner, const LaserScan& scan, const Pose2D& pose,
                                  const Velocity& velocity, const Pose2D& goal,
                                  const std::vector<Point2>* path = nullptr,
                                  const CostmapConfig& costmap = CostmapConfig());

// The global path the cycle plans when none is given: Dijkstra on `map` from the robot
// to the goal, or to the window cell nearest the goal when the goal lies outside.
APPLD_API std::vector<Point2> localGlobalPath(const Costmap& map, const Pose2D& pose,
                                              const Pose2D& goal, double inscribed_radius);

}  // namespace appld
