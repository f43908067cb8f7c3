// The closed loop: the simulated robot driven by a local planner under the controller
// schedule. Odometry is sampled at odom_rate, scans at scan_rate (on odometry ticks);
// each scan updates the rolling costmap. The global plan is move_base's: traced from
// the goal's navigation function on the global map (the world's, or with
// global_map = Sensed one built from the scans alone) at the robot's pose every
// 1/planner_frequency (and after a cycle without a valid command), kept in between and
// pruned by the local planner's prunePlan as the robot advances.
// A cycle starting at s_k plans from the newest frame and odometry at or before s_k;
// its command reaches the wheels at s_k + c_k (the compute model's latency) and holds
// for epsilon, after which the base halts. move_base (MoveBase) decides between
// planning, control and its recovery behaviours, which run here on the local costmap.
// The run ends at the goal, on collision, when the robot is stuck (stuck_window > 0),
// when move_base aborts, or at the time limit; `reason` says which, `recoveries` lists
// the recovery behaviours that ran and each cycle records its planner's reason. Everything is
// recorded so a run can serve as a demonstration (the planted demonstrator) or be scored
// (evaluation).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "appld/compute_model.hpp"
#include "appld/local_planner.hpp"
#include "appld/move_base.hpp"
#include "appld/rolling_costmap.hpp"
#include "appld/simulator.hpp"

namespace appld {

// What the global planner plans on: the whole world map (known), or a costmap of the
// world's extent built from the scans like the local one, non-rolling (sensed: BARN's
// move_base, whose global costmap has only an obstacle layer fed by the LiDAR).
enum class GlobalMap { Known = 0, Sensed = 1 };

APPLD_API const char* globalMapName(GlobalMap map);

struct ClosedLoopConfig {
  double odom_rate = 50.0;
  double scan_rate = 10.0;
  double controller_frequency = 20.0;
  // move_base's planner_frequency: 20 Hz in the BARN Challenge's Jackal move_base
  // parameters (jackal_helper/configs/params/move_base_params.yaml); 0, move_base's own
  // default, plans once and replans only when the controller fails.
  double planner_frequency = 20.0;
  // Instead: the path re-traced from every scan's pose, kept unpruned until the next
  // scan, as replay plans it (for runs that are replayed, e.g. planted demonstrations).
  bool replan_every_scan = false;
  GlobalMap global_map = GlobalMap::Known;
  double epsilon = 0.25;
  double time_limit = 60.0;
  double goal_tolerance = 0.35;
  double stuck_window = 10.0;    // seconds; 0 disables the check (the BARN protocol)
  double stuck_distance = 0.15;  // metres moved within the window
  ComputeModel compute;
  std::uint64_t seed = 0;  // sensor noise and compute jitter
  CostmapConfig costmap;
  MoveBaseConfig move_base;
};

enum class Outcome { Success = 0, Collision = 1, Stuck = 2, Timeout = 3, Aborted = 4 };

struct RecoveryEvent {
  double time;
  RecoveryBehavior behavior;
  RecoveryTrigger trigger;
};

APPLD_API const char* outcomeName(Outcome outcome);

// Called before every planning cycle; may change the planner's parameters. Returns a
// context index recorded with the cycle (-1 when not meaningful).
struct CycleInputs {
  double time;
  const LaserScan* scan;
  Pose2D pose;
};
using ParameterPolicy = std::function<int(const CycleInputs&, LocalPlanner&)>;

struct ClosedLoopResult {
  Outcome outcome = Outcome::Timeout;
  double time = 0.0;                                  // when the run ended
  std::vector<double> odom_times, poses, velocities;  // m, m x 3, m x 2
  std::vector<double> cmd_times, commands;            // at odometry ticks: the wheels' command
  std::vector<double> scan_times, ranges;             // n, n x beams
  int beams = 0;
  LaserScan scan_geometry;  // angles and limits (ranges empty)
  std::vector<double> cycle_start, publish, out_v, out_omega;
  std::vector<int> cycle_context;
  std::vector<int> cycle_reason;     // index into `reasons`
  std::vector<std::string> reasons;  // distinct cycle reasons ("" = a plain command)
  std::vector<RecoveryEvent> recoveries;
  std::string reason;  // why the run ended
};

APPLD_API ClosedLoopResult runClosedLoop(Simulator& sim, LocalPlanner& planner, const Pose2D& start,
                                         const Pose2D& goal, const ClosedLoopConfig& config,
                                         const ParameterPolicy& policy = {});

}  // namespace appld
