// The plan TrajectoryPlannerROS hands to TrajectoryPlanner each cycle. transformGlobalPlan
// (goal_functions.cpp) keeps the global plan from its first point within half the local
// costmap's larger side of the robot up to and including the first point past that
// distance again; prunePlan then drops leading points 1 m or more from the robot. The
// last point kept is where createTrajectories caps max_vel_x (its distance / sim_time)
// and what the goal check compares with; MapGrid seeds from the whole span.
#pragma once

#include <vector>

#include "appld/costmap.hpp"
#include "appld/path_distance_map.hpp"

namespace appld::dwa {

// The span of `path` ROS would keep for a robot at (x, y) with this local costmap; false
// when ROS keeps none (no point within the half-size, or none of the kept points within
// 1 m), where TrajectoryPlannerROS gives up on the cycle.
APPLD_API bool localPlanSpan(const std::vector<Point2>& path, double x, double y,
                             const Costmap& map, PlanSpan& span);

}  // namespace appld::dwa
