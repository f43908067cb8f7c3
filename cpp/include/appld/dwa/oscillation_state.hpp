// What TrajectoryPlanner remembers between cycles: the oscillation flags that stop it
// from turning in place one way and then straight back, and the escape that backs it up
// when no rollout is legal. ROS keeps both in the planner object, so they survive a
// parameter change (dynamic_reconfigure) and are forgotten only with the planner; the
// DWA's reset() stands for that. Only the differential-drive half is here (the strafe
// flags need holonomic_robot, which the tuned robots do not set).
//
// Reproduced as createTrajectories has them, quirks included:
//  - a rotation to the right (v_theta < 0) is refused while stuck_left is set, and one to
//    the left while stuck_right is set: each direction checks the other's flag;
//  - taking an in-place rotation sets rotating_<dir> (and stuck_<dir> if that was already
//    set) and moves the reference point to the robot; every legal cycle then clears all
//    flags once the robot is more than oscillation_reset_dist from that point;
//  - with no legal rollout the planner rolls out escape_vel (straight back); unless that
//    rollout cannot reach the path (cost -2) it starts an escape at the robot's pose,
//    during which no forward sample is tried, until the robot is more than
//    escape_reset_dist away or has turned more than escape_reset_theta.
#pragma once

#include "appld/dwa/dwa_config.hpp"
#include "appld/types.hpp"

namespace appld::dwa {

class APPLD_API OscillationState {
 public:
  // Whether an in-place rotation sampled at `vtheta_samp` (before min_in_place_vel_theta)
  // may be taken.
  bool allowsRotation(double vtheta_samp) const {
    return (vtheta_samp < 0 && !stuck_left_) || (vtheta_samp > 0 && !stuck_right_);
  }
  bool escaping() const { return escaping_; }

  // After a cycle that chose a legal rollout with commanded (vx, vtheta), the robot at
  // (x, y, theta) as the planner saw it.
  void afterLegal(double vx, double vtheta, const Pose2D& robot, const DwaFixedConfig& config);
  // After a cycle that fell back to the escape rollout; `can_escape` is false when that
  // rollout could not reach the path (ROS's cost -2).
  void afterEscape(bool can_escape, const Pose2D& robot, const DwaFixedConfig& config);

  void reset() { *this = OscillationState(); }

  bool stuckLeft() const { return stuck_left_; }
  bool stuckRight() const { return stuck_right_; }
  bool rotatingLeft() const { return rotating_left_; }
  bool rotatingRight() const { return rotating_right_; }

 private:
  void clearFlagsIfMoved(const Pose2D& robot, const DwaFixedConfig& config);
  void endEscapeIfMoved(const Pose2D& robot, const DwaFixedConfig& config);

  bool stuck_left_ = false, stuck_right_ = false;
  bool rotating_left_ = false, rotating_right_ = false;
  // TrajectoryPlanner's constructor puts both reference points at the origin.
  double prev_x_ = 0.0, prev_y_ = 0.0;
  bool escaping_ = false;
  double escape_x_ = 0.0, escape_y_ = 0.0, escape_theta_ = 0.0;
};

}  // namespace appld::dwa
