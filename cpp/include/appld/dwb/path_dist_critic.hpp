// dwb_critics' PathDistCritic: MapGrid seeded with every cell of the resolution-adjusted
// plan segment from its first point on the map up to the first that leaves it again.
// With no plan point on the map, prepare fails (a warning in DWB) and every cell stays
// unreachable, so every trajectory is illegal.
#pragma once

#include "appld/dwb/map_grid_critic.hpp"

namespace appld::dwb {

class APPLD_API PathDistCritic : public MapGridCritic {
 public:
  explicit PathDistCritic(double scale, const char* name = "PathDist")
      : MapGridCritic(name, scale) {}
  bool prepare(const CriticInputs& in) override;
};

}  // namespace appld::dwb
