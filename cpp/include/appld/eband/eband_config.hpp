// E-band's parameters: the five the paper tunes on the BWIBot (a theta vector ordered
// like ebandParamSpec()) and the eband_local_planner values that stay fixed (ROS
// names from cfg/EBandPlanner.cfg, defaults from there unless noted). Kept apart from
// the planner so Python, the C ABI and the tests share one definition of the space:
// the tuned ones are declared once, in eband_config.cpp's parameter table (name,
// default, bounds), which the spec, the defaults below, fromVector and toVector follow.
#pragma once

#include <vector>

#include "appld/param_spec.hpp"

namespace appld::eband {

struct APPLD_API EbandParams {
  double max_vel_lin;
  double max_vel_th;
  double eband_internal_force_gain;
  double eband_external_force_gain;
  double costmap_weight;

  // The table's defaults (the BWIBot's: the paper's DEFAULT row).
  EbandParams();

  // Throws appld::Error (see validateParams): against the table's spec, or a robot's.
  static EbandParams fromVector(const std::vector<double>& values);
  static EbandParams fromVector(const std::vector<double>& values,
                                const std::vector<ParamSpec>& spec);
  std::vector<double> toVector() const;
};

// The paper's EXPERT row for the BWIBot: 0.5, 0.5, 3, 2, 15.
APPLD_API EbandParams expertParams();

struct EbandFixedConfig {
  // Band (EBandPlanner).
  double eband_min_relative_overlap = 0.7;
  double eband_tiny_bubble_distance = 0.01;
  double eband_tiny_bubble_expansion = 0.01;
  int num_iterations_eband_optimization = 3;
  int eband_equilibrium_approx_max_recursion_depth = 4;
  double eband_equilibrium_relative_overshoot = 0.75;
  double eband_significant_force_lower_bound = 0.15;
  // eband's overshoot test (applyForces, moveApproximateEquilibrium) measures the force
  // before the move as sqrt(fx^2 + fx^2 + tz^2), reading fx where fy was meant; that is
  // what the exported parameters are tuned against. true: the real norm
  // sqrt(fx^2 + fy^2 + tz^2) instead (not eband).
  bool true_overshoot_norm = false;
  // Costmap pricing of bubble centres. The BWIBot's inflation radius is not in the
  // paper; 0.5 m is our choice (the segbot eband config in the eband repository uses
  // 0.55). cost_scaling_factor is costmap_2d's default.
  double inflation_radius = 0.5;
  double cost_scaling_factor = 10.0;

  // Trajectory controller (EBandTrajectoryCtrl, differential_drive: true).
  double min_vel_lin = 0.1;
  double min_vel_th = 0.0;
  double min_in_place_vel_th = 0.0;
  double k_prop = 4.0;
  double xy_goal_tolerance = 0.1;
  double yaw_goal_tolerance = 0.05;
  double bubble_velocity_multiplier = 2.0;
  double rotation_threshold_multiplier = 1.0;
  bool disallow_hysteresis = false;
  // Not part of eband's differential-drive law (whose only braking is the fixed
  // near-goal slow-down, see DiffDriveController): when true the forward speed is also
  // capped by sqrt(2 * max_translational_acceleration * s), s the band length left to
  // the goal, the braking bound eband's holonomic controller applies through
  // getBubbleTargetVel. Off by default for fidelity.
  bool goal_braking = false;
  double max_translational_acceleration = 0.5;

  // Guard against runaway gap filling (not in eband): a band that would exceed this
  // many bubbles counts as broken.
  int max_bubbles = 4000;
};

APPLD_API const std::vector<ParamSpec>& ebandParamSpec();

}  // namespace appld::eband
