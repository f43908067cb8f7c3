// Constant-velocity rollouts as base_local_planner generates them: the step count is
// max(v * sim_time / sim_granularity, |v_theta| / angular_sim_granularity) rounded
// (the angular term has no sim_time, a quirk kept for fidelity), at least one step;
// each step first records the pose, then ramps the velocity toward the sample within
// the acceleration limits and integrates.
#pragma once

#include "appld/dwa/dwa_config.hpp"
#include "appld/types.hpp"

namespace appld::dwa {

class APPLD_API TrajectoryGenerator {
 public:
  explicit TrajectoryGenerator(const DwaFixedConfig& config) : config_(config) {}

  int stepCount(double vx, double vtheta) const;

  // Calls visit(pose) for each step's pose in order; stops early when visit returns
  // false. Returns the number of poses visited.
  template <typename Visitor>
  int rollout(const Pose2D& start, const Velocity& current, double vx_samp,
              double vtheta_samp, Visitor&& visit) const;

  const DwaFixedConfig& config() const { return config_; }

 private:
  static double ramp(double target, double v, double acc, double dt) {
    if (target < v) return (v - acc * dt > target) ? v - acc * dt : target;
    return (v + acc * dt < target) ? v + acc * dt : target;
  }

  DwaFixedConfig config_;
};

}  // namespace appld::dwa

#include <cmath>

namespace appld::dwa {

template <typename Visitor>
int TrajectoryGenerator::rollout(const Pose2D& start, const Velocity& current, double vx_samp,
                                 double vtheta_samp, Visitor&& visit) const {
  const int n = stepCount(vx_samp, vtheta_samp);
  const double dt = config_.sim_time / n;
  Pose2D p = start;
  double vx = current.v;
  double vth = current.omega;
  for (int i = 0; i < n; ++i) {
    if (!visit(p)) return i + 1;
    vx = ramp(vx_samp, vx, config_.acc_lim_x, dt);
    vth = ramp(vtheta_samp, vth, config_.acc_lim_theta, dt);
    p.x += vx * std::cos(p.theta) * dt;
    p.y += vx * std::sin(p.theta) * dt;
    p.theta += vth * dt;
  }
  return n;
}

}  // namespace appld::dwa
