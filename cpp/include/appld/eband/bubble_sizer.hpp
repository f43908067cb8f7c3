// Bubble expansion from the costmap, as eband's calcObstacleKinematicDistance does it:
// the cost c of the cell under the bubble centre is turned back into a clearance,
// expansion = -ln(c / 252) / costmap_weight, i.e. the distance beyond the inscribed
// radius when costmap_weight equals the costmap's cost_scaling_factor. Lethal (254) and
// inscribed (253) cells give 0; a free cell (c = 0) and a point outside the grid are
// treated as c = 1, the lowest non-free cost, so free space gets the cap
// ln(252) / costmap_weight (0.553 m at the default weight 10). Here c is not read from a
// stored cost grid but priced from the cell's obstacle distance with costmap_2d's
// inflation law (InflationModel: the footprint's inscribed radius, a fixed inflation
// radius, cost_scaling_factor), so it carries the same uint8 rounding as a ROS costmap.
// The 256 possible costs are mapped to expansions once, making a lookup one distance
// read, one exp and a table read.
#pragma once

#include <array>
#include <cstdint>

#include "appld/costmap.hpp"
#include "appld/inflation.hpp"

namespace appld::eband {

class APPLD_API BubbleSizer {
 public:
  BubbleSizer(const InflationModel& inflation, double costmap_weight);

  // Expansion (metres) of a bubble centred at `p`; counts one costmap lookup.
  double expansion(const Costmap& map, Point2 p) const {
    ++lookups_;
    int cx, cy;
    if (!map.worldToCell(p.x, p.y, cx, cy)) return table_[1];
    return table_[inflation_.cost(map.distanceAt(cx, cy))];
  }
  // Expansion for a cost value, for tests and documentation.
  double expansionForCost(std::uint8_t cost) const { return table_[cost]; }
  // The free-space cap, ln(252) / costmap_weight.
  double maxExpansion() const { return table_[1]; }

  std::int64_t lookups() const { return lookups_; }
  void resetLookups() const { lookups_ = 0; }
  const InflationModel& inflation() const { return inflation_; }

 private:
  InflationModel inflation_;
  std::array<double, 256> table_{};
  mutable std::int64_t lookups_ = 0;
};

}  // namespace appld::eband
