// dwb_critics' PathAlignCritic: PathDist's grid read forward_point_distance ahead of the
// trajectory's last pose, without stop_on_failure (only that pose is looked up; a point
// off the map is still illegal), so it rewards pointing the nose at the path. Within
// forward_point_distance of the global goal its scale is 0, which skips it altogether.
#pragma once

#include "appld/dwb/path_dist_critic.hpp"

namespace appld::dwb {

class APPLD_API PathAlignCritic : public PathDistCritic {
 public:
  PathAlignCritic(double scale, double forward_point_distance)
      : PathDistCritic(scale, "PathAlign"), forward_(forward_point_distance) {
    stop_on_failure_ = false;
  }
  bool prepare(const CriticInputs& in) override;
  double scale() const override { return zero_scale_ ? 0.0 : MapGridCritic::scale(); }

 protected:
  Pose2D scoredPose(const Pose2D& pose) const override;

 private:
  double forward_;
  bool zero_scale_ = false;
};

}  // namespace appld::dwb
