#include "appld/dwb/oscillation_critic.hpp"

#include <cmath>

namespace appld::dwb {

bool OscillationCritic::Trend::update(double v) {
  bool set = false;
  if (v < 0.0) {
    if (sign > 0) set = negative_only = true;
    sign = -1;
  } else if (v > 0.0) {
    if (sign < 0) set = positive_only = true;
    sign = 1;
  }
  return set;
}

bool OscillationCritic::score(const Trajectory& traj, double& out) const {
  if (x_.oscillating(traj.twist.v) || theta_.oscillating(traj.twist.omega)) return false;
  out = 0.0;
  return true;
}

void OscillationCritic::debrief(const Velocity& cmd) {
  bool set = x_.update(cmd.v);
  if (x_only_threshold_ < 0.0 || std::fabs(cmd.v) <= x_only_threshold_) {
    set = theta_.update(cmd.omega) || set;
  }
  if (set) prev_stationary_ = pose_;
  if (!x_.flipped() && !theta_.flipped()) return;
  const double dx = pose_.x - prev_stationary_.x, dy = pose_.y - prev_stationary_.y;
  const bool moved = reset_dist_ >= 0.0 && dx * dx + dy * dy > reset_dist_ * reset_dist_;
  const bool turned =
      reset_angle_ >= 0.0 &&
      std::fabs(normalizeAngle(prev_stationary_.theta - pose_.theta)) > reset_angle_;
  if (moved || turned) reset();
}

}  // namespace appld::dwb
