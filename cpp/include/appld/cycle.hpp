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

// One control cycle on a costmap the caller already has (what move_base's local costmap
// hands the planner): `map` holds the lethal cells, the planner inflates them with its own
// inflation_radius; `path` is the global plan in the map's frame, with an optional heading
// per point (`headings` empty or one per point; the frame carries them to the planner, and
// the e-band's bubbles take them). The local goal is the last plan point
// inside the map, facing its heading or else along the plan's last step into it. Throws
// appld::Error for non-finite input or when no plan point lies inside the map.
APPLD_API PlanResult planFromCostmap(LocalPlanner& planner, const Costmap& map, const Pose2D& pose,
                                     const Velocity& velocity, const std::vector<Point2>& path,
                                     const std::vector<double>& headings = {});

// The global path the cycle plans when none is given: Dijkstra on `map` from the robot
// to the goal, or to the window cell nearest the goal when the goal lies outside.
APPLD_API std::vector<Point2> localGlobalPath(const Costmap& map, const Pose2D& pose,
                                              const Pose2D& goal, double inscribed_radius);

}  // namespace appld
