#include "appld/dwa/goal_approach.hpp"

#include <algorithm>
#include <cmath>

namespace appld::dwa {

namespace {

double period(const DwaFixedConfig& c) {
  return c.controller_frequency > 0.0 ? 1.0 / c.controller_frequency : 0.05;
}

// base_local_planner's sign(): -1, 0 or 1.
double sign(double x) { return x < 0.0 ? -1.0 : (x > 0.0 ? 1.0 : 0.0); }

}  // namespace

Velocity stoppingCommand(const Velocity& odometry, const DwaFixedConfig& c) {
  const double dt = period(c);
  return {sign(odometry.v) * std::max(0.0, std::fabs(odometry.v) - c.acc_lim_x * dt),
          sign(odometry.omega) * std::max(0.0, std::fabs(odometry.omega) - c.acc_lim_theta * dt)};
}

double goalRotation(double yaw, double omega, double goal_yaw, double max_vel_theta,
                    const DwaFixedConfig& c) {
  const double min_vel_theta = -max_vel_theta;
  const double diff = normalizeAngle(goal_yaw - yaw);
  auto enforce_min = [&](double v) {
    return v > 0.0 ? std::min(max_vel_theta, std::max(c.min_in_place_vel_theta, v))
                   : std::max(min_vel_theta, std::min(-c.min_in_place_vel_theta, v));
  };
  double v = enforce_min(diff);
  const double max_acc = std::fabs(omega) + c.acc_lim_theta * period(c);
  const double min_acc = std::fabs(omega) - c.acc_lim_theta * period(c);
  v = sign(v) * std::min(std::max(std::fabs(v), min_acc), max_acc);
  v = sign(v) * std::min(std::sqrt(2.0 * c.acc_lim_theta * std::fabs(diff)), std::fabs(v));
  return enforce_min(v);
}

}  // namespace appld::dwa
