// Nav2's DWB controller (dwb_core::DWBLocalPlanner) as the controller server runs it
// with nav2_params.yaml's FollowPath configuration. Each cycle takes the plan segment the
// path handler would hand over (planSegment); if SimpleGoalChecker finds the goal reached
// it stops with goal_reached. Otherwise the critics, in Nav2's order (RotateToGoal,
// Oscillation, BaseObstacle, GoalAlign, PathAlign, PathDist, GoalDist), are prepared,
// every twist of the velocity iterator is rolled out and scored as the sum of scale *
// raw score over the critics, skipping critics of scale 0; a critic's veto drops the
// trajectory; with short_circuit_trajectory_evaluation the sum stops once it exceeds a
// positive best so far. The lowest total wins (the first of equals). With no legal
// trajectory DWB throws NoLegalTrajectoriesException and the controller server publishes
// a zero twist: an invalid result here. The critics are debriefed with the command (zero
// when none), and reset on a new goal and by reset().
//
// PlannerWork counts DWB's own work: rollouts are the twists rolled out (419 at the
// defaults), steps their integration steps, footprint_checks the poses BaseObstacle
// looked up (its centre-cell check stands where DWA's footprint check does, and also
// stands for the other critics' per-pose lookups). The four MapGrid grids built each
// cycle are not priced, as DWA's are not.
#pragma once

#include <memory>
#include <vector>

#include "appld/dwb/base_obstacle_critic.hpp"
#include "appld/dwb/dwb_config.hpp"
#include "appld/dwb/goal_checker.hpp"
#include "appld/dwb/trajectory_critic.hpp"
#include "appld/dwb/trajectory_generator.hpp"
#include "appld/local_planner.hpp"

namespace appld::dwb {

class APPLD_API DwbPlanner : public LocalPlanner {
 public:
  // `spec`: the tuned space (a robot's, RobotProfile::spec); the planner starts at its
  // defaults and setParams checks against it.
  explicit DwbPlanner(const DwbFixedConfig& config = DwbFixedConfig(),
                      const Footprint& footprint = Footprint::jackal(),
                      const std::vector<ParamSpec>& spec = dwbParamSpec());

  std::string kind() const override { return "dwb"; }
  const std::vector<ParamSpec>& spec() const override { return spec_; }
  void setParams(const std::vector<double>& values) override;
  const std::vector<double>& params() const override { return values_; }
  const Footprint& footprint() const override { return footprint_; }
  PlanResult plan(const PlanningFrame& frame, const Pose2D& pose,
                  const Velocity& velocity) override;
  void reset() override;

  const DwbParams& dwbParams() const { return params_; }
  const DwbFixedConfig& config() const { return config_; }
  const std::vector<std::unique_ptr<TrajectoryCritic>>& critics() const { return critics_; }

 private:
  void applyScales();

  DwbFixedConfig config_;
  Footprint footprint_;
  std::vector<ParamSpec> spec_;
  DwbParams params_;
  std::vector<double> values_;
  TrajectoryGenerator generator_;
  SimpleGoalChecker goal_checker_;
  std::vector<std::unique_ptr<TrajectoryCritic>> critics_;
  BaseObstacleCritic* obstacle_ = nullptr;
  std::vector<Velocity> twists_;
  Trajectory traj_;
  std::vector<Point2> segment_;
  bool have_goal_ = false;
  Pose2D last_goal_;
};

}  // namespace appld::dwb
