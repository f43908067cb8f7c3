// dwb_critics' OscillationCritic: remembers, per axis, the sign of the commands sent;
// once a sign flips, the opposite sign is illegal (forward after backward, left after
// right) until the robot has moved more than oscillation_reset_dist or turned more than
// oscillation_reset_angle since the flip (oscillation_reset_time is -1: off). The
// rotation's sign counts only for commands with |v| <= x_only_threshold. It never scores
// anything but 0.
#pragma once

#include "appld/dwb/trajectory_critic.hpp"

namespace appld::dwb {

class APPLD_API OscillationCritic : public TrajectoryCritic {
 public:
  OscillationCritic(double scale, double reset_dist, double reset_angle, double x_only_threshold)
      : TrajectoryCritic("Oscillation", scale),
        reset_dist_(reset_dist),
        reset_angle_(reset_angle),
        x_only_threshold_(x_only_threshold) {}
  bool prepare(const CriticInputs& in) override {
    pose_ = in.pose;
    return true;
  }
  bool score(const Trajectory& traj, double& out) const override;
  void debrief(const Velocity& cmd) override;
  void reset() override { x_ = theta_ = Trend(); }

  // One axis's CommandTrend.
  struct Trend {
    int sign = 0;
    bool positive_only = false, negative_only = false;
    bool update(double v);  // true when a flag was just set
    bool oscillating(double v) const {
      return (positive_only && v < 0.0) || (negative_only && v > 0.0);
    }
    bool flipped() const { return positive_only || negative_only; }
  };
  const Trend& xTrend() const { return x_; }
  const Trend& thetaTrend() const { return theta_; }

 private:
  double reset_dist_, reset_angle_, x_only_threshold_;
  Trend x_, theta_;
  Pose2D pose_, prev_stationary_;
};

}  // namespace appld::dwb
