// The dynamic window: velocities reachable within one control period from the
// current velocity, clipped to the configured limits, and the samples drawn from it
// in base_local_planner's order (per vx: v_theta = 0 first, then vtheta_samples - 1
// values across the window; then vtheta_samples in-place rotations). One deliberate
// difference: TrajectoryPlanner steps its forward v_theta samples by
// (max - min) / (vtheta_samples - 1) from the minimum and so never reaches the
// maximum; with few samples that removes every turn to one side (3 samples give only
// 0 and the window's minimum, a right turn). Here the vtheta_samples - 1 forward
// values span [min, max], so the window stays symmetric. In-place rotations keep
// ROS's spacing, which does reach the maximum.
#pragma once

#include <vector>

#include "appld/dwa/dwa_config.hpp"
#include "appld/types.hpp"

namespace appld::dwa {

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

APPLD_API VelocityWindow computeWindow(const Velocity& current, const DwaParams& params,
                                       const DwaFixedConfig& config);

// Every sample of one cycle, forward rollouts first, then in-place rotations (with
// min_in_place_vel_theta enforced). Samples are appended to `out` (cleared first).
APPLD_API void sampleVelocities(const VelocityWindow& window, const DwaParams& params,
                                const DwaFixedConfig& config, std::vector<VelocitySample>& out);

}  // namespace appld::dwa
