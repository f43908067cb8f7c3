// dwb_plugins' KinematicParameters for a differential drive: the limits one cycle plans
// with, from the tuned and the fixed parameters, and isValidSpeed, which decides which
// twists of the sample grid are tried at all. projectVelocity is the one-step
// acceleration model the iterator and the generator share.
#pragma once

#include <algorithm>

#include "appld/dwb/dwb_config.hpp"

namespace appld::dwb {

struct KinematicParameters {
  double min_vel_x, max_vel_x;
  double max_vel_theta;  // the theta range is [-max_vel_theta, max_vel_theta]
  double min_speed_xy, max_speed_xy, min_speed_theta;
  double acc_lim_x, decel_lim_x, acc_lim_theta, decel_lim_theta;

  static KinematicParameters from(const DwbParams& p, const DwbFixedConfig& c) {
    return {c.min_vel_x,       p.max_vel_x, p.max_vel_theta, c.min_speed_xy,  p.max_vel_x,
            c.min_speed_theta, c.acc_lim_x, c.decel_lim_x,   c.acc_lim_theta, c.decel_lim_theta};
  }

  // Too fast in translation (max_speed_xy >= 0), too slow in both translation and
  // rotation (each limit >= 0), or standing still: not sampled. The float epsilon
  // slack is DWB's.
  APPLD_API bool isValidSpeed(double x, double theta) const;
};

// One step of dt toward `target` from v0: accelerating by acc or, at or above it,
// decelerating by decel (negative), without passing the target.
inline double projectVelocity(double v0, double acc, double decel, double dt, double target) {
  if (v0 < target) return std::min(target, v0 + acc * dt);
  return std::max(target, v0 + decel * dt);
}

}  // namespace appld::dwb
