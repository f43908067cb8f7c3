// A robot profile: everything about the robot that the planners, the simulator and the
// tuned parameter space need and that is not tuned: its outline and costmap_2d padding,
// the base's own velocity and acceleration limits, the simulated LiDAR, the fixed
// TrajectoryPlannerROS and EBandPlannerROS values, and the defaults and bounds of the
// tuned parameters. Built-ins "jackal" and "bwibot" hold the values the paper's robots
// run; a user's robot is read from JSON whose keys are the ROS parameter names of the
// files the user already has (Python's appld.robot turns base_local_planner_params.yaml
// and costmap_common_params.yaml into it). A key the user leaves out takes the value ROS
// itself would run with: for TrajectoryPlannerROS that is the default of
// BaseLocalPlanner.cfg, because dynamic_reconfigure calls reconfigure() with it at
// start-up, overriding the defaults initialize() reads; for costmap_2d and
// EBandPlannerROS, their own defaults. The profile is part of the model file, so the
// robot that deploys a model plans with the footprint and limits it was tuned with.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "appld/dwa/dwa_config.hpp"
#include "appld/eband/eband_config.hpp"
#include "appld/footprint.hpp"
#include "appld/laser_scan.hpp"
#include "appld/param_spec.hpp"

namespace appld {

// What the base itself can do, whatever the planner asks: the wheel controller's
// velocity and acceleration limits. They belong to the robot, not to the planner's
// acc_lim_x / acc_lim_theta, which only shape the planner's velocity window.
struct RobotLimits {
  double max_v;      // m/s
  double max_omega;  // rad/s
  double acc_v;      // m/s^2
  double acc_omega;  // rad/s^2
};

struct APPLD_API RobotProfile {
  std::string name;
  // The robot's own outline (what collides in the simulator); the planners plan with it
  // padded by footprint_padding, as costmap_2d does.
  std::vector<Point2> footprint;
  double footprint_padding = 0.0;
  // costmap_2d's inflation layer: the DWA tunes inflation_radius starting from this
  // value; e-band prices bubbles with it fixed.
  double inflation_radius = 0.55;
  RobotLimits limits{};
  LidarConfig lidar;
  dwa::DwaFixedConfig dwa;
  eband::EbandFixedConfig eband;
  // The robot's own values of tuned parameters, by planner kind and spec name
  // (tuned_defaults["dwa"]["max_vel_x"]): the "default" theta of this robot. Absent: the
  // planner's table. The DWA's inflation_radius is the one above.
  std::map<std::string, std::map<std::string, double>> tuned_defaults;
  // Search bounds set by the user, by spec name; they replace the derived ones.
  std::map<std::string, std::pair<double, double>> bounds;
  // Keys of the user's ROS namespaces that APPLD does not model ("TrajectoryPlannerROS.
  // publish_cost_grid_pc"), kept so the user can see what had no effect.
  std::vector<std::string> ignored;

  // "jackal" or "bwibot"; throws appld::Error naming the known ones.
  static RobotProfile builtin(const std::string& name);
  // The robot a planner kind runs on when none is given: the Jackal for "dwa", the
  // BWIBot for "eband" (the paper's pairs).
  static RobotProfile forPlanner(const std::string& kind);
  // `text` is a JSON object (see toJson; any key may be left out) or a built-in's name;
  // empty: forPlanner(kind). Throws appld::Error naming the bad key.
  static RobotProfile resolve(const std::string& text, const std::string& kind);
  static RobotProfile fromJson(const std::string& json_text);
  // Every value explicit, so a model file says exactly what its robot was.
  std::string toJson() const;

  Footprint body() const;
  Footprint planningFootprint() const;
  // The kind's tuned parameter space for this robot: the table's names and integer
  // flags; defaults from tuned_defaults; bounds the table's, except that a speed's upper
  // bound is the base's own limit when lower (max_vel_x / max_vel_lin at limits.max_v,
  // max_vel_theta / max_vel_th at limits.max_omega) and a lower bound gives way to a
  // smaller default; `bounds` overrides both. Throws appld::Error when a default lies
  // outside its bounds.
  std::vector<ParamSpec> spec(const std::string& kind) const;
  // spec() without the check that the planner models what the robot's parameters select
  // (TrajectoryPlannerROS's dwa / holonomic_robot), e.g. to write the profile out.
  std::vector<ParamSpec> space(const std::string& kind) const;
  // "default" (spec defaults) or, for "eband", "expert" (checked against spec).
  std::vector<double> preset(const std::string& kind, const std::string& preset) const;
};

}  // namespace appld
