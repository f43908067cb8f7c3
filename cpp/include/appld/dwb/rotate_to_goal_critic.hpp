// dwb_critics' RotateToGoalCritic. It scores 0 until the robot has once been within
// xy_goal_tolerance of the global goal with a plan segment no longer than
// path_length_tolerance (then it stays "in the window"); there it forbids any twist not
// slower than the current speed and scores speed^2 * slowing_factor plus the last pose's
// heading error, until the robot has once moved no faster than trans_stopped_velocity;
// from then on only pure rotations are legal, scored by the last pose's heading error.
// Both latches hold until reset() (a new path).
#pragma once

#include "appld/dwb/trajectory_critic.hpp"

namespace appld::dwb {

class APPLD_API RotateToGoalCritic : public TrajectoryCritic {
 public:
  RotateToGoalCritic(double scale, double xy_goal_tolerance, double path_length_tolerance,
                     double trans_stopped_velocity, double slowing_factor)
      : TrajectoryCritic("RotateToGoal", scale),
        xy_tolerance_(xy_goal_tolerance),
        path_length_tolerance_(path_length_tolerance),
        stopped_(trans_stopped_velocity),
        slowing_factor_(slowing_factor) {}
  bool prepare(const CriticInputs& in) override;
  bool score(const Trajectory& traj, double& out) const override;
  void reset() override { in_window_ = rotating_ = false; }
  bool inWindow() const { return in_window_; }
  bool rotating() const { return rotating_; }

 private:
  double xy_tolerance_, path_length_tolerance_, stopped_, slowing_factor_;
  bool in_window_ = false, rotating_ = false;
  double speed_sq_ = 0.0, goal_yaw_ = 0.0;
};

// nav2_util's calculate_path_length.
APPLD_API double pathLength(const std::vector<Point2>& path);

}  // namespace appld::dwb
