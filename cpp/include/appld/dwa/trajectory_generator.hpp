// Constant-velocity rollouts as base_local_planner generates them: the step count is
// max(v * sim_time / sim_granularity, |v_theta| / angular_sim_granularity) rounded
// (the angular term has no sim_time, a quirk kept for fidelity), at least one step;
// each step first records the pose, then ramps the velocity toward the sample within
// the acceleration limits and integrates.
#pragma once

#include <cmath>

#include "appld/dwa/dwa_config.hpp"
#include "appld/types.hpp"

namespace appld::dwa {

class APPLD_API TrajectoryGenerator {
 public:
  explicit TrajectoryGenerator(const DwaFixedConfig& config) : config_(config) {}

  int stepCount(double vx, double vtheta) const;

  // Calls visit(pose, cos(theta), sin(theta)) for each step's pose in order; stops
  // early when visit returns false. Returns the number of poses visited.
  template <typename Visitor>
  int rollout(const Pose2D& start, const Velocity& current, double vx_samp, double vtheta_samp,
              Visitor&& visit) const {
    return rollout(start, std::cos(start.theta), std::sin(start.theta), current, vx_samp,
                   vtheta_samp, visit);
  }
  // The same, given cos and sin of the start's heading (the rollouts of a cycle share it).
  template <typename Visitor>
  int rollout(const Pose2D& start, double start_cos, double start_sin, const Velocity& current,
              double vx_samp, double vtheta_samp, Visitor&& visit) const;

  const DwaFixedConfig& config() const { return config_; }

 private:
  // `change`: the acceleration limit times dt, the same product every step.
  static double ramp(double target, double v, double change) {
    if (target < v) return (v - change > target) ? v - change : target;
    return (v + change < target) ? v + change : target;
  }

  DwaFixedConfig config_;
};

}  // namespace appld::dwa

#include <cmath>

namespace appld::dwa {

template <typename Visitor>
int TrajectoryGenerator::rollout(const Pose2D& start, double start_cos, double start_sin,
                                 const Velocity& current, double vx_samp, double vtheta_samp,
                                 Visitor&& visit) const {
  const int n = stepCount(vx_samp, vtheta_samp);
  const double dt = config_.sim_time / n;
  Pose2D p = start;
  double vx = current.v;
  double vth = current.omega;
  // The heading's cosine and sine advance by the angle-addition formulas: one sincos
  // per change of rotational speed instead of one per step.
  double c = start_cos, s = start_sin;
  double turn_vth = 0.0, turn_c = 1.0, turn_s = 0.0;
  // Copies, so that what the visitor stores cannot make the loop reload them.
  const double change_x = config_.acc_lim_x * dt, change_theta = config_.acc_lim_theta * dt;
  for (int i = 0; i < n; ++i) {
    if (!visit(p, c, s)) return i + 1;
    vx = ramp(vx_samp, vx, change_x);
    vth = ramp(vtheta_samp, vth, change_theta);
    p.x += vx * c * dt;
    p.y += vx * s * dt;
    p.theta += vth * dt;
    if (vth != turn_vth) {
      turn_vth = vth;
      turn_c = std::cos(vth * dt);
      turn_s = std::sin(vth * dt);
    }
    const double nc = c * turn_c - s * turn_s;
    s = s * turn_c + c * turn_s;
    c = nc;
  }
  return n;
}

}  // namespace appld::dwa
