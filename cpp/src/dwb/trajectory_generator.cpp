#include "appld/dwb/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>

namespace appld::dwb {

int TrajectoryGenerator::stepCount(const Velocity& twist, double sim_time) const {
  double steps;
  if (config_.discretize_by_time) {
    steps = std::ceil(sim_time / config_.time_granularity);
  } else {
    steps = std::ceil(std::max(std::fabs(twist.v) * sim_time / config_.linear_granularity,
                               std::fabs(twist.omega) * sim_time / config_.angular_granularity));
  }
  return steps < 1.0 ? 1 : static_cast<int>(steps);
}

double TrajectoryGenerator::windowTime(double sim_time) const {
  return config_.generator == DwbGenerator::kStandard ? sim_time : config_.sim_period;
}

int TrajectoryGenerator::generate(const Pose2D& start, const Velocity& current,
                                  const Velocity& twist, const KinematicParameters& kin,
                                  double sim_time, Trajectory& out) const {
  const int n = stepCount(twist, sim_time);
  const double dt = sim_time / n;
  out.twist = twist;
  out.poses.clear();
  out.poses.push_back(start);
  Pose2D p = start;
  Velocity vel = current;
  const bool ramp = config_.generator == DwbGenerator::kStandard;
  for (int i = 0; i < n; ++i) {
    if (ramp) {
      vel.v = projectVelocity(vel.v, kin.acc_lim_x, kin.decel_lim_x, dt, twist.v);
      vel.omega =
          projectVelocity(vel.omega, kin.acc_lim_theta, kin.decel_lim_theta, dt, twist.omega);
    } else {
      vel = twist;
    }
    p.x += vel.v * std::cos(p.theta) * dt;
    p.y += vel.v * std::sin(p.theta) * dt;
    // DWB stores the heading in a quaternion, so it reads back in (-pi, pi].
    p.theta = normalizeAngle(p.theta + vel.omega * dt);
    out.poses.push_back(p);
  }
  if (config_.include_last_point) out.poses.push_back(p);
  return n;
}

}  // namespace appld::dwb
