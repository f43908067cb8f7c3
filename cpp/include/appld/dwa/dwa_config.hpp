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

  // Throws appld::Error (see validateParams).
  static DwaParams fromVector(const std::vector<double>& values);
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
  double xy_goal_tolerance = 0.2;
  double cost_scaling_factor = 10.0;
  double footprint_padding = 0.1;
  DwaSampling sampling = DwaSampling::kRos;
};

APPLD_API const std::vector<ParamSpec>& dwaParamSpec();

}  // namespace appld::dwa
