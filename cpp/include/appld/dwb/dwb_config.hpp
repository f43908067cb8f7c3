// DWB's parameters: the eleven APPLD tunes (a theta vector ordered like dwbParamSpec(),
// named exactly as Nav2's parameter files write them under the controller plugin, e.g.
// FollowPath.PathDist.scale, and the local costmap's inflation_layer.inflation_radius),
// and the values that stay fixed, with the defaults of nav2_bringup's nav2_params.yaml
// (its last DWB FollowPath block) or, where that file is silent, of DWB's own
// declare_parameter calls. The tuned ones are declared once, in dwb_config.cpp's table.
#pragma once

#include <vector>

#include "appld/param_spec.hpp"

namespace appld::dwb {

struct APPLD_API DwbParams {
  double max_vel_x;
  double max_vel_theta;
  int vx_samples;
  int vtheta_samples;
  double sim_time;
  double base_obstacle_scale;
  double path_align_scale;
  double path_dist_scale;
  double goal_align_scale;
  double goal_dist_scale;
  double inflation_radius;

  // The table's defaults (nav2_params.yaml's).
  DwbParams();

  // Throws appld::Error (see validateParams): against the table's spec, or a robot's.
  static DwbParams fromVector(const std::vector<double>& values);
  static DwbParams fromVector(const std::vector<double>& values,
                              const std::vector<ParamSpec>& spec);
  std::vector<double> toVector() const;
};

// Which dwb_plugins generator rolls the twists out.
//  kStandard: StandardTrajectoryGenerator, Nav2's default. Its dynamic window is the
//    acceleration reachable in sim_time (not in one control period), so with the default
//    limits every sample of [min, max] is reachable, and each rollout ramps toward its
//    twist within the limits.
//  kLimitedAccel: LimitedAccelGenerator: the window is what sim_period allows, and the
//    rollouts hold the twist from the first step.
enum class DwbGenerator { kStandard, kLimitedAccel };

struct DwbFixedConfig {
  // KinematicParameters (a differential drive: the y velocities are 0). max_speed_xy is
  // not stored: it follows the tuned max_vel_x, as nav2_params.yaml sets both to 0.26,
  // and the export writes it so.
  double min_vel_x = 0.0;
  double min_speed_xy = 0.0;
  double min_speed_theta = 0.0;
  double acc_lim_x = 2.5;
  double acc_lim_theta = 3.2;
  double decel_lim_x = -2.5;
  double decel_lim_theta = -3.2;
  // StandardTrajectoryGenerator.
  DwbGenerator generator = DwbGenerator::kStandard;
  double linear_granularity = 0.05;
  double angular_granularity = 0.025;
  bool discretize_by_time = false;
  double time_granularity = 0.5;
  bool include_last_point = true;
  // LimitedAccelGenerator's sim_period: 1 / controller_frequency (20 Hz).
  double sim_period = 0.05;
  // DWBLocalPlanner.
  bool short_circuit_trajectory_evaluation = true;
  // Critics' fixed settings.
  double path_align_forward_point_distance = 0.1;
  double goal_align_forward_point_distance = 0.1;
  double rotate_to_goal_scale = 32.0;
  double rotate_to_goal_slowing_factor = 5.0;
  double xy_goal_tolerance = 0.25;       // FollowPath's, read by RotateToGoal
  double trans_stopped_velocity = 0.25;  // FollowPath's, read by RotateToGoal
  // RotateToGoal declares "<plugin>path_length_tolerance" (no dot), which no parameter
  // file sets, so it always runs at its default.
  double rotate_to_goal_path_length_tolerance = 1.0;
  double oscillation_scale = 1.0;
  double oscillation_reset_dist = 0.05;
  double oscillation_reset_angle = 0.2;
  double x_only_threshold = 0.05;
  // controller_server: FeasiblePathHandler and SimpleGoalChecker (general_goal_checker).
  double prune_distance = 2.0;
  double goal_xy_tolerance = 0.25;
  double goal_yaw_tolerance = 0.25;
  double goal_path_length_tolerance = 1.0;
  bool goal_checker_stateful = true;
  // local_costmap's inflation_layer.
  double cost_scaling_factor = 3.0;
};

APPLD_API const std::vector<ParamSpec>& dwbParamSpec();

}  // namespace appld::dwb
