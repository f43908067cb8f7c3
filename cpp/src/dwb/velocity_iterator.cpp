#include "appld/dwb/velocity_iterator.hpp"

#include <cmath>
#include <limits>

namespace appld::dwb {

namespace {
// OneDVelocityIterator's tolerance on the window's ends.
constexpr double kEpsilon = 1e-5;
}  // namespace

bool KinematicParameters::isValidSpeed(double x, double theta) const {
  const double eps = std::numeric_limits<float>::epsilon();
  const double vmag_sq = x * x;
  if (max_speed_xy >= 0.0 && vmag_sq > max_speed_xy * max_speed_xy + eps) return false;
  if (min_speed_xy >= 0.0 && vmag_sq + eps < min_speed_xy * min_speed_xy &&
      min_speed_theta >= 0.0 && std::fabs(theta) + eps < min_speed_theta) {
    return false;
  }
  return !(vmag_sq == 0.0 && theta == 0.0);
}

OneDVelocityIterator::OneDVelocityIterator(double current, double min, double max, double acc,
                                           double decel, double dt, int samples) {
  current = std::min(std::max(current, min), max);
  max_vel_ = projectVelocity(current, acc, decel, dt, max);
  min_vel_ = projectVelocity(current, acc, decel, dt, min);
  reset();
  // A window of one value: the first step leaves it.
  if (std::fabs(min_vel_ - max_vel_) < kEpsilon) {
    increment_ = 1.0;
    return;
  }
  samples = std::max(2, samples);
  increment_ = (max_vel_ - min_vel_) / (samples - 1);
}

void OneDVelocityIterator::next() {
  if (return_zero_ && current_ < 0.0 && current_ + increment_ > 0.0 &&
      current_ + increment_ <= max_vel_ + kEpsilon) {
    // Zero is yielded in place of advancing; the next step resumes the grid.
    return_zero_now_ = true;
    return_zero_ = false;
  } else {
    current_ += increment_;
    return_zero_now_ = false;
  }
}

void OneDVelocityIterator::reset() {
  current_ = min_vel_;
  return_zero_ = true;
  return_zero_now_ = false;
}

bool OneDVelocityIterator::finished() const { return current_ > max_vel_ + kEpsilon; }

void sampleTwists(const Velocity& current, const KinematicParameters& kin, double dt,
                  int vx_samples, int vtheta_samples, std::vector<Velocity>& out) {
  out.clear();
  OneDVelocityIterator x(current.v, kin.min_vel_x, kin.max_vel_x, kin.acc_lim_x, kin.decel_lim_x,
                         dt, vx_samples);
  OneDVelocityIterator th(current.omega, -kin.max_vel_theta, kin.max_vel_theta, kin.acc_lim_theta,
                          kin.decel_lim_theta, dt, vtheta_samples);
  // XYThetaIterator advances theta, then (after the single y value) x; iterateToValid
  // and nextTwist amount to yielding every valid pair in that order.
  for (; !x.finished(); x.next()) {
    for (th.reset(); !th.finished(); th.next()) {
      if (kin.isValidSpeed(x.velocity(), th.velocity()))
        out.push_back({x.velocity(), th.velocity()});
    }
  }
}

}  // namespace appld::dwb
