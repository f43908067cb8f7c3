// A rollout as the pruned search first sees it (see DwaFixedConfig::exhaustive_search):
// its poses are generated and each step is checked for legality only (centre on the
// map and not lethal, footprint legal, centre cell reaching the plan and the goal), so
// the step count and legality are the ones scoring the rollout would give, without the
// outline walks that find the smallest distance. Every distance read on the way is one
// the rollout meets, so the cost priced at the smallest of them is a lower bound of the
// rollout's cost. Far from obstacles and the map's edges, the steps a rollout takes
// before its centre can come within the footprint's reach of an obstacle (or its
// blocked cells) are legal and reach the plan, so they are generated but not checked.
// The outlines checked are memoised by their vertex cells (ObstacleCritic::OutlineMemo)
// for as long as the screens stay on one map: the rollouts of a cycle fan out from one
// pose, so most outlines were met by a neighbouring sample already (about 4 in 5 in the
// maze replay), and a cycle on the same costmap as the last one reuses them too.
#pragma once

#include "appld/costmap.hpp"
#include "appld/dwa/dwa_config.hpp"
#include "appld/dwa/map_grid_critic.hpp"
#include "appld/dwa/obstacle_critic.hpp"
#include "appld/dwa/trajectory_generator.hpp"
#include "appld/path_distance_map.hpp"

namespace appld::dwa {

// pdist_scale * path_dist + gdist_scale * goal_dist + occdist_scale * occ_cost: the one
// expression for a rollout's cost and its bound. Every factor is >= 0 and rounding is
// monotone, so a smaller occ_cost never gives a larger result.
inline double rolloutCost(const DwaParams& params, const MapGridScore& last, double occ_cost) {
  return params.pdist_scale * last.path_dist + params.gdist_scale * last.goal_dist +
         params.occdist_scale * occ_cost;
}

struct RolloutScreen {
  int steps = 0;  // up to and including the first illegal step
  bool legal = false;
  // For a legal rollout: the grid distances at its last point, that point, the smallest
  // distance read, and the pose with the smallest centre distance (where the outline is
  // worth measuring to raise the bound).
  MapGridScore last{0.0, 0.0, true};
  Pose2D end;
  float probed = 0.0f;
  Pose2D closest;
  double closest_c = 1.0, closest_s = 0.0;
};

// What every screen of one cycle shares.
class APPLD_API RolloutScreener {
 public:
  // The cycle's rollouts start at `start` with velocity `current`.
  RolloutScreener(const TrajectoryGenerator& generator, const ObstacleCritic& critic,
                  const Costmap& map, const DistanceGrid& path, const DistanceGrid& goal,
                  const MapGridBlocking& blocking, double unit, const Pose2D& start,
                  const Velocity& current);

  RolloutScreen screen(double vx, double vtheta) const;
  // The screens' outline memo, for scoring rollouts of this cycle in full.
  const ObstacleCritic::OutlineMemo& memo() const { return memo_; }

 private:
  const TrajectoryGenerator& generator_;
  const ObstacleCritic& critic_;
  const Costmap& map_;
  const DistanceGrid& path_;
  const DistanceGrid& goal_;
  double unit_;
  Pose2D start_;
  double start_cos_, start_sin_;
  Velocity current_;
  ObstacleCritic::ClearZone zone_;
  ObstacleCritic::OutlineMemo memo_;
  // A centre cell at distance d lets the rollout's centre move d - free_margin_
  // unchecked: every cell it can enter is then farther than the reach and than any
  // blocked distance, and connected to this one through unblocked cells.
  double free_margin_;
};

}  // namespace appld::dwa
