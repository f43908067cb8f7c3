#include "appld/eband/band_controller.hpp"

#include <algorithm>
#include <cmath>

namespace appld::eband {

namespace {

// eband's own factors: the part of a bubble's expansion it steers and paces by, and how
// much closer than xy_goal_tolerance it gets before the final turn (which may move the
// robot slightly out of position).
constexpr double kBubbleRadiusFraction = 0.7;
constexpr double kFinalTurnFraction = 0.6;
// eband's fixed near-goal slow-down: radius, threshold and the speed below it.
constexpr float kSlowDownRadius = 0.75f;
constexpr double kSlowSpeedThreshold = 0.3;
constexpr double kSlowSpeed = 0.15;

double signOf(double x) { return x < 0.0 ? -1.0 : 1.0; }

// `to - from` expressed in the frame of a robot heading `yaw`.
Point2 inRobotFrame(Point2 from, Point2 to, double yaw) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {dx * c + dy * s, -dx * s + dy * c};
}

double bandLength(const std::vector<Bubble>& band) {
  double s = 0.0;
  for (std::size_t i = 1; i < band.size(); ++i) {
    s += std::hypot(band[i].center.x - band[i - 1].center.x,
                    band[i].center.y - band[i - 1].center.y);
  }
  return s;
}

}  // namespace

double DiffDriveController::inPlaceThreshold(const std::vector<Bubble>& band) const {
  const double d =
      std::hypot(band[1].center.x - band[0].center.x, band[1].center.y - band[0].center.y);
  return config_.rotation_threshold_multiplier *
         std::fabs(std::atan2(kBubbleRadiusFraction * band[1].expansion, d));
}

double DiffDriveController::slowedMaxVelLin(double max_vel_lin, Point2 to_goal) {
  // eband takes the distance with sqrtf and compares it as a float.
  const float d = std::sqrt(static_cast<float>(to_goal.x * to_goal.x + to_goal.y * to_goal.y));
  if (!(d < kSlowDownRadius)) return max_vel_lin;
  return max_vel_lin < kSlowSpeedThreshold ? kSlowSpeed : max_vel_lin / 2.0;
}

ControlOutput DiffDriveController::compute(const std::vector<Bubble>& band, double max_vel_lin,
                                           double max_vel_th) {
  ControlOutput out;
  if (band.size() < 2) return out;
  out.valid = true;
  const double tol = config_.xy_goal_tolerance;
  const double robot_yaw = band.front().theta;
  const double goal_yaw = band.back().theta;

  // (1) Final turn at the end of the band.
  const Point2 to_end = inRobotFrame(band.front().center, band.back().center, robot_yaw);
  if (!config_.disallow_hysteresis && (std::fabs(to_end.x) > tol || std::fabs(to_end.y) > tol)) {
    in_final_goal_turn_ = false;
  }
  if ((std::fabs(to_end.x) <= kFinalTurnFraction * tol &&
       std::fabs(to_end.y) <= kFinalTurnFraction * tol) ||
      in_final_goal_turn_) {
    const double yaw_error = normalizeAngle(goal_yaw - robot_yaw);
    if (std::fabs(yaw_error) > config_.yaw_goal_tolerance) {
      in_final_goal_turn_ = true;
      const double sign = signOf(yaw_error);
      double w = sign * config_.min_in_place_vel_th + config_.k_prop * yaw_error;
      if (std::fabs(w) > max_vel_th) w = sign * max_vel_th;
      out.cmd = {0.0, w};
      out.in_place = true;
    } else {
      in_final_goal_turn_ = false;
      out.goal_reached = true;
    }
    return out;
  }

  // (2) Too misaligned with the next bubble: turn in place.
  const Point2 to_next = inRobotFrame(band[0].center, band[1].center, robot_yaw);
  const double error = normalizeAngle(
      std::atan2(band[1].center.y - band[0].center.y, band[1].center.x - band[0].center.x) -
      robot_yaw);
  const double sign = signOf(error);
  if (std::fabs(error) > inPlaceThreshold(band)) {
    double w = config_.k_prop * error;
    if (std::fabs(w) < config_.min_in_place_vel_th) w = sign * config_.min_in_place_vel_th;
    if (std::fabs(w) > max_vel_th) w = sign * max_vel_th;
    out.cmd = {0.0, w};
    out.in_place = true;
    return out;
  }

  // (3) Drive toward bubble 1, faster in bigger bubbles, slower while turning.
  const double forward = signOf(to_next.x);
  const double vmax = slowedMaxVelLin(max_vel_lin, to_end);
  double v = config_.bubble_velocity_multiplier * (kBubbleRadiusFraction * band[0].expansion) *
             vmax * std::cos(error);
  if (std::fabs(v) > max_vel_lin) {
    v = forward * max_vel_lin;
  } else if (std::fabs(v) < config_.min_vel_lin) {
    v = forward * config_.min_vel_lin;
  }
  if (config_.goal_braking) {
    const double cap = std::sqrt(2.0 * config_.max_translational_acceleration * bandLength(band));
    if (std::fabs(v) > cap) v = signOf(v) * std::max(cap, config_.min_vel_lin);
  }
  double w = config_.k_prop * error;
  if (std::fabs(w) > max_vel_th) {
    w = sign * max_vel_th;
  } else if (std::fabs(w) < config_.min_vel_th) {
    w = sign * config_.min_vel_th;
  }
  out.cmd = {v, w};
  return out;
}

}  // namespace appld::eband
