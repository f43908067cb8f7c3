// base_local_planner's TrajectoryPlanner with dwa: true, as TrajectoryPlannerROS runs
// it. Each cycle takes the part of the plan ROS would hand over (localPlanSpan); within
// xy_goal_tolerance of its last point it stops and turns to the goal heading
// (goal_approach.hpp). Otherwise it builds MapGrid's path and goal grids (from the
// frame's MapGridCache when the cycle's span and footprint allow, else afresh as lazy
// searches that go only as far as the cycle reads), caps
// max_vel_x by the distance to the span's end, samples the dynamic window
// (velocity_window.hpp), rolls every sample out over sim_time from the float-rounded
// odometry, rejects rollouts whose footprint touches a lethal cell or leaves the map
// (cost -1) or whose points cannot reach the plan (cost -2), scores the rest by
// pdist_scale * path_dist + gdist_scale * goal_dist + occdist_scale * occ_cost
// (distances at the rollout's last point, weighed per DwaBiasScaling), keeps the first
// of equal costs in sample order, and takes an in-place rotation when it scores no
// worse, looks toward a smaller goal distance and the oscillation flags allow it. With
// no legal rollout it backs up at escape_vel (OscillationState), even into a lethal
// cell, unless backing up cannot reach the plan either (then the command is zero).
// State between cycles (oscillation flags, escape, rotating to the goal) persists
// across setParams and is forgotten by reset(). How the samples are searched is
// DwaFixedConfig::exhaustive_search; the answer is the same either way.
#pragma once

#include <utility>
#include <vector>

#include "appld/dwa/dwa_config.hpp"
#include "appld/dwa/obstacle_critic.hpp"
#include "appld/dwa/oscillation_state.hpp"
#include "appld/dwa/rollout_screen.hpp"
#include "appld/dwa/trajectory_generator.hpp"
#include "appld/dwa/velocity_window.hpp"
#include "appld/local_planner.hpp"

namespace appld::dwa {

class APPLD_API DwaPlanner : public LocalPlanner {
 public:
  // `spec`: the tuned space (a robot's, RobotProfile::spec); the planner starts at its
  // defaults and setParams checks against it.
  explicit DwaPlanner(const DwaFixedConfig& config = DwaFixedConfig(),
                      const Footprint& footprint = Footprint::jackal(),
                      const std::vector<ParamSpec>& spec = dwaParamSpec());

  std::string kind() const override { return "dwa"; }
  const std::vector<ParamSpec>& spec() const override { return spec_; }
  void setParams(const std::vector<double>& values) override;
  const std::vector<double>& params() const override { return values_; }
  const Footprint& footprint() const override { return footprint_; }
  PlanResult plan(const PlanningFrame& frame, const Pose2D& pose,
                  const Velocity& velocity) override;
  void reset() override;

  const DwaParams& dwaParams() const { return params_; }
  const DwaFixedConfig& config() const { return generator_.config(); }
  const OscillationState& state() const { return state_; }

 private:
  // A rollout's cost as generateTrajectory leaves it: >= 0 legal, -1 footprint or map
  // edge, -2 a point that cannot reach the plan or the goal.
  struct Scored {
    double cost;
    int steps;
    Pose2D end;
  };
  struct Grids {
    const DistanceGrid* path;
    const DistanceGrid* goal;
  };
  // `memo`: outline distances from its table (the same cost, see ObstacleCritic::visit).
  Scored scoreRollout(const Costmap& map, const Grids& grids, const Pose2D& pose,
                      const Velocity& velocity, double vx, double vtheta,
                      const ObstacleCritic::OutlineMemo* memo = nullptr) const;
  // The sample createTrajectories ends with; cost < 0: no legal one.
  struct Choice {
    double cost = -1.0;
    VelocitySample sample{0.0, 0.0, false, 0.0};
  };
  // Every rollout scored in full, in sample order.
  Choice searchExhaustive(const Costmap& map, const Grids& grids, const MapGridBlocking& blocking,
                          const Pose2D& start, const Velocity& current,
                          const VelocityWindow& window, PlannerWork& work) const;
  // Every rollout screened, the ones whose bound can still win scored in full.
  Choice searchPruned(const Costmap& map, const Grids& grids, const MapGridBlocking& blocking,
                      const Pose2D& start, const Velocity& current, const VelocityWindow& window,
                      PlannerWork& work);
  // An in-place rotation's rules besides its cost, for one that ends at `end`: it turns
  // by more than one v_theta step, the oscillation flags allow it, and it looks
  // (heading_lookahead past `end`) at a map cell with a goal distance `ahead` below
  // `heading_dist`.
  bool rotationQualifies(const Costmap& map, const Grids& grids, const MapGridBlocking& blocking,
                         const VelocitySample& s, const VelocityWindow& window, const Pose2D& end,
                         double heading_dist, double& ahead) const;
  Grids mapGrids(const PlanningFrame& frame, PlanSpan span, const Pose2D& start,
                 const MapGridBlocking& blocking);
  // findBestPath: the chosen command, or an invalid result; updates the state.
  PlanResult bestPath(const Costmap& map, const Grids& grids, const MapGridBlocking& blocking,
                      const Pose2D& start, const Velocity& current, double plan_end_distance);

  Footprint footprint_;
  TrajectoryGenerator generator_;
  std::vector<ParamSpec> spec_;
  DwaParams params_;
  std::vector<double> values_;
  ObstacleCritic obstacle_;
  std::vector<VelocitySample> samples_;
  OscillationState state_;
  bool rotating_to_goal_ = false;
  // Grids built for one cycle: both without a cache (lazy searches), the path grid when
  // the footprint opens blocked cells.
  MapGrids own_;
  std::vector<std::uint8_t> within_robot_;  // all zero between cycles
  std::vector<std::size_t> opened_;
  // The pruned search's screens (one per sample) and its legal forward samples as
  // (bound, sample index).
  std::vector<RolloutScreen> screens_;
  std::vector<std::pair<double, std::size_t>> candidates_;
};

}  // namespace appld::dwa
