#include "appld/dwb/path_align_critic.hpp"

#include "appld/dwb/alignment_util.hpp"

namespace appld::dwb {

bool PathAlignCritic::prepare(const CriticInputs& in) {
  const double dx = in.pose.x - in.goal.x, dy = in.pose.y - in.goal.y;
  // Near the goal, holding the nose on the path destabilises the approach (DWB's note).
  zero_scale_ = dx * dx + dy * dy <= forward_ * forward_;
  if (zero_scale_) return true;
  return PathDistCritic::prepare(in);
}

Pose2D PathAlignCritic::scoredPose(const Pose2D& pose) const { return forwardPose(pose, forward_); }

}  // namespace appld::dwb
