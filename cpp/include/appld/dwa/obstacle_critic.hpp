// Footprint legality and cost, as base_local_planner's CostmapModel: the polygon's
// outline is rasterised (Bresenham, closed) at the pose; touching a lethal cell or
// leaving the map is illegal, otherwise the cost is the highest inflation cost on the
// outline. Because inflation cost is monotone in the distance to the nearest lethal
// cell, a pose whose centre is farther than circumscribed radius + cutoff (+ a cell
// of rounding) from every obstacle has cost 0 without walking the outline: the same
// answer, found faster.
#pragma once

#include <vector>

#include "appld/costmap.hpp"
#include "appld/footprint.hpp"
#include "appld/inflation.hpp"

namespace appld::dwa {

class APPLD_API ObstacleCritic {
 public:
  ObstacleCritic(const Footprint& footprint, const InflationModel& inflation);

  // -1 when illegal; else max(outline cost, cost of the centre cell).
  double footprintCost(const Costmap& costmap, const Pose2D& pose) const;

  void setInflation(const InflationModel& inflation) { inflation_ = inflation; }
  const InflationModel& inflation() const { return inflation_; }

 private:
  double outlineCost(const Costmap& costmap, const Pose2D& pose) const;

  Footprint footprint_;
  InflationModel inflation_;
};

}  // namespace appld::dwa
