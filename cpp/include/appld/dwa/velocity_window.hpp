// The dynamic window: velocities reachable within one control period from the
// current velocity, clipped to the configured limits, and the samples drawn from it
// in TrajectoryPlanner::createTrajectories' order: per vx (from the window's minimum
// in steps of dvx), v_theta = 0 first, then vtheta_samples - 1 forward values (how
// they are spaced is DwaFixedConfig::sampling; ROS's spacing stops one step short of
// the maximum); then vtheta_samples in-place rotations from the minimum in steps of
// dvtheta, which do reach the maximum. Samples accumulate their steps as ROS's loops
// do (v += dv), so the values are ROS's to the last bit.
#pragma once

#include <limits>
#include <vector>

#include "appld/dwa/dwa_config.hpp"
#include "appld/types.hpp"

namespace appld::dwa {

constexpr double kNoPlanEnd = std::numeric_limits<double>::infinity();

struct VelocityWindow {
  double min_vx, max_vx;
  double min_vtheta, max_vtheta;
  double dvx, dvtheta;
};

struct VelocitySample {
  double vx;
  double vtheta;  // the commanded rotation
  bool in_place;
  double sampled_vtheta;  // before min_in_place_vel_theta was enforced
};

// createTrajectories with dwa: true. max_vel_x is first capped at
// plan_end_distance / sim_time (the distance to the last point of the plan, see
// localPlanSpan; infinity: no cap), then
//   max_vx = max(min(max_vel_x, v + acc_lim_x * period), min_vel_x)
//   min_vx = max(min_vel_x, v - acc_lim_x * period)
//   max_vtheta = min(max_vel_theta, omega + acc_lim_theta * period)
//   min_vtheta = max(min_vel_theta, omega - acc_lim_theta * period)
// with period = 1 / controller_frequency (sim_period_) and min_vel_theta =
// -max_vel_theta (what the rosparam export writes). Nothing reorders the bounds:
// faster than a lowered limit, min exceeds max and the samples run downwards from min,
// as ROS's do. dvx and dvtheta are (max - min) / (samples - 1).
APPLD_API VelocityWindow computeWindow(const Velocity& current, const DwaParams& params,
                                       const DwaFixedConfig& config,
                                       double plan_end_distance = kNoPlanEnd);

// Every sample of one cycle, forward rollouts first, then in-place rotations (with
// min_in_place_vel_theta enforced). Samples are appended to `out` (cleared first).
APPLD_API void sampleVelocities(const VelocityWindow& window, const DwaParams& params,
                                const DwaFixedConfig& config, std::vector<VelocitySample>& out);

}  // namespace appld::dwa
