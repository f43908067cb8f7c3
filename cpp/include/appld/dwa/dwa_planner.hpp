// base_local_planner's TrajectoryPlanner with dwa: true, as TrajectoryPlannerROS runs
// it. Each cycle takes the plan ROS would hand over (localPlanEnd) and caps max_vel_x
// by the distance to its end, samples the dynamic window (velocity_window.hpp), rolls
// every sample out over sim_time from the float-rounded odometry, rejects rollouts
// whose footprint touches a lethal cell or whose points cannot reach the path, scores
// the rest by pdist_scale * path_dist + gdist_scale * goal_dist + occdist_scale *
// occ_cost (distances at the rollout's last point), keeps the first of equal costs in
// sample order, and takes an in-place rotation when it scores no worse and looks toward
// a smaller goal distance. No rollout taken gives a zero command.
// Differences from ROS: stateless (no oscillation flags, no escape/backup behaviour),
// and inscribed-cell blocking taken from the distance field (see PathDistanceMaps).
#pragma once

#include <vector>

#include "appld/dwa/dwa_config.hpp"
#include "appld/dwa/obstacle_critic.hpp"
#include "appld/dwa/trajectory_generator.hpp"
#include "appld/dwa/velocity_window.hpp"
#include "appld/local_planner.hpp"

namespace appld::dwa {

class APPLD_API DwaPlanner : public LocalPlanner {
 public:
  explicit DwaPlanner(const DwaFixedConfig& config = DwaFixedConfig(),
                      const Footprint& footprint = Footprint::jackal());

  std::string kind() const override { return "dwa"; }
  const std::vector<ParamSpec>& spec() const override { return dwaParamSpec(); }
  void setParams(const std::vector<double>& values) override;
  const std::vector<double>& params() const override { return values_; }
  const Footprint& footprint() const override { return footprint_; }
  PlanResult plan(const PlanningFrame& frame, const Pose2D& pose,
                  const Velocity& velocity) override;

  const DwaParams& dwaParams() const { return params_; }
  const DwaFixedConfig& config() const { return generator_.config(); }

 private:
  struct Scored {
    double cost;  // < 0: illegal
    int steps;
    Pose2D end;
  };
  Scored scoreRollout(const PlanningFrame& frame, const Pose2D& pose, const Velocity& velocity,
                      const VelocitySample& sample) const;

  Footprint footprint_;
  TrajectoryGenerator generator_;
  DwaParams params_;
  std::vector<double> values_;
  ObstacleCritic obstacle_;
  std::vector<VelocitySample> samples_;
};

}  // namespace appld::dwa
