#include "appld/dwb/goal_align_critic.hpp"

#include <cmath>

#include "appld/dwb/alignment_util.hpp"

namespace appld::dwb {

bool GoalAlignCritic::prepare(const CriticInputs& in) {
  clear(*in.costmap);
  if (in.plan->empty()) return false;
  // The nose is drawn to where it will be before the final turn, so the shift follows
  // the robot-to-goal direction (DWB's reasoning: it avoids instability at a 180 degree
  // final turn).
  const double angle = std::atan2(in.goal.y - in.pose.y, in.goal.x - in.pose.x);
  shifted_ = *in.plan;
  shifted_.back().x += forward_ * std::cos(angle);
  shifted_.back().y += forward_ * std::sin(angle);
  return prepareWith(shifted_);
}

Pose2D GoalAlignCritic::scoredPose(const Pose2D& pose) const { return forwardPose(pose, forward_); }

}  // namespace appld::dwb
