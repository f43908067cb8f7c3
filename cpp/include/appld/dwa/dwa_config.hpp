// DWA's parameters: the eight the paper tunes (a theta vector ordered like
// dwaParamSpec()) and the Jackal values that stay fixed (base_local_planner names).
// The tuned ones are declared once, in dwa_config.cpp's parameter table: name,
// default, bounds; the spec, the defaults below, fromVector and toVector follow it.
#pragma once

#include <vector>

#include "appld/param_spec.hpp"

namespace appld::dwa {

struct APPLD_API DwaParams {
  double max_vel_x;
  double max_vel_theta;
  int vx_samples;
  int vtheta_samples;
  double occdist_scale;
  double pdist_scale;
  double gdist_scale;
  double inflation_radius;

  // The table's defaults (the Jackal's: the paper's DEFAULT row).
  DwaParams();

  // Throws appld::Error (see validateParams): against the table's spec, or a robot's.
  static DwaParams fromVector(const std::vector<double>& values);
  static DwaParams fromVector(const std::vector<double>& values,
                              const std::vector<ParamSpec>& spec);
  std::vector<double> toVector() const;
};

// How the forward rollouts sample v_theta (see sampleVelocities).
//  kRos: TrajectoryPlanner::createTrajectories' loop, the default and the only choice
//    for a theta meant for a robot: vtheta_samples - 1 values from the window's
//    minimum in steps of (max - min) / (vtheta_samples - 1), never the maximum (with
//    3 samples: 0, the minimum and the middle, so no turn to the left).
//  kFullWindow: ours, not ROS's: the vtheta_samples - 1 values span [min, max]. A
//    theta tuned with it does not carry over to TrajectoryPlanner; never export one.
enum class DwaSampling { kRos, kFullWindow };

// How the path and goal biases weigh a grid step (TrajectoryPlannerROS's meter_scoring).
//  kResolution: configured bias x resolution, i.e. distances in metres: what
//    TrajectoryPlannerROS computes at start-up with meter_scoring true (noetic, melodic),
//    and the default.
//  kNone: the configured bias per cell. TrajectoryPlanner's own meter_scoring_ member is
//    never initialised, and reconfigure() (which dynamic_reconfigure calls at start-up
//    with the parameter server's unscaled values) rescales the biases only when that
//    indeterminate flag reads true; when it reads false the robot runs unscaled biases,
//    20x heavier against occdist_scale at 0.05 m cells. Which one a robot gets is not
//    knowable from its parameters, so it is a setting of the robot.
enum class DwaBiasScaling { kResolution, kNone };

// The Jackal's values from jackal_navigation's base_local_planner_params.yaml (and
// costmap_2d's cost_scaling_factor); a robot profile (robot_profile.hpp) holds another
// robot's.
struct DwaFixedConfig {
  double acc_lim_x = 10.0;
  double acc_lim_theta = 20.0;
  double min_vel_x = 0.1;
  double min_in_place_vel_theta = 0.314;
  double sim_time = 2.0;
  double sim_granularity = 0.02;
  double angular_sim_granularity = 0.02;
  double controller_frequency = 20.0;
  double heading_lookahead = 0.325;
  double xy_goal_tolerance = 0.25;
  double yaw_goal_tolerance = 0.157;
  double escape_vel = -0.5;
  double oscillation_reset_dist = 0.05;
  double escape_reset_dist = 0.1;
  double escape_reset_theta = 0.1;
  // TrajectoryPlannerROS's stopped(): odometry at or below these counts as standing.
  double trans_stopped_velocity = 0.01;
  double rot_stopped_velocity = 0.01;
  double cost_scaling_factor = 10.0;
  // What the planner models: TrajectoryPlannerROS with dwa: true on a differential
  // drive. A robot profile whose parameters say otherwise is refused (RobotProfile::spec).
  bool dwa_mode = true;
  bool holonomic_robot = false;
  DwaSampling sampling = DwaSampling::kRos;
  DwaBiasScaling bias_scaling = DwaBiasScaling::kResolution;
  // Not a robot setting: how the planner finds ROS's choice. false (the default):
  // every sample is rolled out and checked for legality, but the smallest footprint
  // distance is measured only for rollouts whose cost bound can still win (branch and
  // bound, rollout_screen.hpp). true: every rollout is scored in full, as ROS does; the
  // reference the pruned search is tested against. Both give the same command, reason,
  // oscillation state and PlannerWork (which counts ROS's work, not ours).
  bool exhaustive_search = false;
};

APPLD_API const std::vector<ParamSpec>& dwaParamSpec();

}  // namespace appld::dwa
