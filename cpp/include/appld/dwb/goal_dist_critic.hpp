// dwb_critics' GoalDistCritic: MapGrid seeded with one cell, the last point of the
// resolution-adjusted plan segment's first stretch on the map (the local goal, not the
// global one). With no plan point on the map, prepare fails and every trajectory is
// illegal.
#pragma once

#include "appld/dwb/map_grid_critic.hpp"

namespace appld::dwb {

class APPLD_API GoalDistCritic : public MapGridCritic {
 public:
  explicit GoalDistCritic(double scale, const char* name = "GoalDist")
      : MapGridCritic(name, scale) {}
  bool prepare(const CriticInputs& in) override;

 protected:
  // Seeds the goal of `plan` into the grid clear() has reset.
  bool prepareWith(const std::vector<Point2>& plan);
};

}  // namespace appld::dwb
