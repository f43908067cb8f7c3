#include "appld/dwb/rotate_to_goal_critic.hpp"

#include <cmath>

namespace appld::dwb {

double pathLength(const std::vector<Point2>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  return length;
}

bool RotateToGoalCritic::prepare(const CriticInputs& in) {
  const double dx = in.pose.x - in.goal.x, dy = in.pose.y - in.goal.y;
  in_window_ = in_window_ || (dx * dx + dy * dy <= xy_tolerance_ * xy_tolerance_ &&
                              pathLength(*in.plan) <= path_length_tolerance_);
  speed_sq_ = in.velocity.v * in.velocity.v;
  rotating_ = rotating_ || (in_window_ && speed_sq_ <= stopped_ * stopped_);
  goal_yaw_ = in.goal.theta;
  return true;
}

bool RotateToGoalCritic::score(const Trajectory& traj, double& out) const {
  if (!in_window_) {
    out = 0.0;
    return true;
  }
  if (traj.poses.empty()) return false;
  const double heading_error = std::fabs(normalizeAngle(goal_yaw_ - traj.poses.back().theta));
  if (!rotating_) {
    const double speed_sq = traj.twist.v * traj.twist.v;
    if (speed_sq >= speed_sq_) return false;  // not slowing down near the goal
    out = speed_sq * slowing_factor_ + heading_error;
    return true;
  }
  if (traj.twist.v != 0.0) return false;  // a translation near the goal
  out = heading_error;
  return true;
}

}  // namespace appld::dwb
