// dwb_critics' BaseObstacleCritic: the costmap cost of the cell under each pose's
// centre (not the footprint: that is ObstacleFootprintCritic, which Nav2's default
// configuration does not load). A pose off the map, or on a lethal or inscribed cell,
// makes the trajectory illegal; the score is the last pose's cost (sum_scores false),
// i.e. 0-252. The start pose is one of the poses, so a robot whose centre stands in an
// inscribed cell has no legal trajectory. Costs are the local costmap's inflation of the
// frame's lethal cells under the tuned inflation_radius.
#pragma once

#include "appld/dwb/trajectory_critic.hpp"

namespace appld::dwb {

class APPLD_API BaseObstacleCritic : public TrajectoryCritic {
 public:
  explicit BaseObstacleCritic(double scale) : TrajectoryCritic("BaseObstacle", scale) {}
  bool prepare(const CriticInputs& in) override;
  bool score(const Trajectory& traj, double& out) const override;
  // Poses looked up since the last prepare (the compute model's footprint checks).
  std::int64_t checks() const { return checks_; }

 private:
  const Costmap* map_ = nullptr;
  const InflationModel* inflation_ = nullptr;
  mutable std::int64_t checks_ = 0;
};

}  // namespace appld::dwb
