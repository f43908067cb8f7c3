// What TrajectoryPlannerROS commands once the robot is within xy_goal_tolerance of the
// plan's last point but not yet facing the goal's heading: first stop (stopWithAccLimits:
// every velocity one control period of deceleration closer to zero), then, once the
// odometry says the robot stands, turn in place (rotateToGoal: toward the goal heading,
// at least min_in_place_vel_theta, within the acceleration limits and slow enough to stop
// on the heading). Either command is sent only if its rollout is legal (checkTrajectory).
#pragma once

#include <cmath>

#include "appld/dwa/dwa_config.hpp"
#include "appld/types.hpp"

namespace appld::dwa {

// stopWithAccLimits' command from the odometry twist.
APPLD_API Velocity stoppingCommand(const Velocity& odometry, const DwaFixedConfig& config);

// rotateToGoal's v_theta for a robot at heading `yaw` turning at `omega`.
APPLD_API double goalRotation(double yaw, double omega, double goal_yaw, double max_vel_theta,
                              const DwaFixedConfig& config);

// base_local_planner::stopped.
inline bool standing(const Velocity& odometry, const DwaFixedConfig& config) {
  return std::fabs(odometry.omega) <= config.rot_stopped_velocity &&
         std::fabs(odometry.v) <= config.trans_stopped_velocity;
}

}  // namespace appld::dwa
