// dwb_critics' GoalAlignCritic: GoalDist's grid seeded from the plan segment whose last
// point is pushed forward_point_distance further along the direction from the robot to
// the global goal (not along the path), read forward_point_distance ahead of the last
// pose, without stop_on_failure.
#pragma once

#include "appld/dwb/goal_dist_critic.hpp"

namespace appld::dwb {

class APPLD_API GoalAlignCritic : public GoalDistCritic {
 public:
  GoalAlignCritic(double scale, double forward_point_distance)
      : GoalDistCritic(scale, "GoalAlign"), forward_(forward_point_distance) {
    stop_on_failure_ = false;
  }
  bool prepare(const CriticInputs& in) override;

 protected:
  Pose2D scoredPose(const Pose2D& pose) const override;

 private:
  double forward_;
  std::vector<Point2> shifted_;
};

}  // namespace appld::dwb
