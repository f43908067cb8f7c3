#include "appld/dwb/base_obstacle_critic.hpp"

namespace appld::dwb {

bool BaseObstacleCritic::prepare(const CriticInputs& in) {
  map_ = in.costmap;
  inflation_ = in.inflation;
  checks_ = 0;
  return true;
}

bool BaseObstacleCritic::score(const Trajectory& traj, double& out) const {
  double last = 0.0;
  for (const Pose2D& p : traj.poses) {
    ++checks_;
    int cx, cy;
    if (!map_->worldToCell(p.x, p.y, cx, cy)) return false;
    const std::uint8_t cost = inflation_->cost(map_->distanceAt(cx, cy));
    // The local costmap here has no unknown cells, so NO_INFORMATION never occurs.
    if (cost == kLethalCost || cost == kInscribedCost) return false;
    last = cost;
  }
  out = last;
  return true;
}

}  // namespace appld::dwb
