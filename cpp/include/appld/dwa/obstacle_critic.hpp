// Footprint legality and cost along a rollout, as base_local_planner's CostmapModel:
// at every step the polygon's outline is rasterised (Bresenham, closed); touching a
// lethal cell or leaving the map is illegal, and the rollout's occ_cost is the highest
// inflation cost met on any outline or centre cell. Inflation cost falls monotonically
// with the distance to the nearest lethal cell, so that highest cost is the cost at
// the smallest distance met, and the critic only tracks that distance. This makes
// most outline walks unnecessary without changing the answer: a step whose centre is
// so far from obstacles that no outline cell can come nearer than the smallest
// distance already met (the field is 1-Lipschitz), or than the inflation cutoff, is
// skipped, and so is any edge whose end points bound it the same way.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/footprint.hpp"
#include "appld/inflation.hpp"

namespace appld::dwa {

// What the critic carries along one rollout (one per rollout, never shared).
struct RolloutObstacleState {
  float min_dist = std::numeric_limits<float>::infinity();
};

class APPLD_API ObstacleCritic {
 public:
  ObstacleCritic(const Footprint& footprint, const InflationModel& inflation);

  // Adds the footprint at `pose` (cos_theta, sin_theta of its heading, which the
  // caller has already) to the rollout; false when the pose is illegal. On success
  // `cell` is the index of the centre's cell.
  bool visit(const Costmap& costmap, const Pose2D& pose, double cos_theta, double sin_theta,
             RolloutObstacleState& state, std::size_t& cell) const;
  // The rollout's occ_cost so far.
  double cost(const RolloutObstacleState& state) const { return inflation_.cost(state.min_dist); }

  // The single-pose form: -1 when illegal, else max(outline cost, centre cell cost).
  double footprintCost(const Costmap& costmap, const Pose2D& pose) const;

  void setInflation(const InflationModel& inflation) { inflation_ = inflation; }
  const InflationModel& inflation() const { return inflation_; }

 private:
  // min(bound, smallest distance on the outline), or -1 when a vertex leaves the map.
  float outlineDistance(const Costmap& costmap, const Pose2D& pose, double c, double s,
                        float bound) const;

  Footprint footprint_;
  InflationModel inflation_;
};

}  // namespace appld::dwa
