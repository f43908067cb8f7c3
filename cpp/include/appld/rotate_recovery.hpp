// rotate_recovery's RotateRecovery: a full turn in place, run by move_base when it is
// clearing. It turns at sqrt(2 * acc_lim_th * angle left), clamped to
// [min_rotational_vel, max_rotational_vel], until it has passed the half turn and come
// back within `tolerance` of its start heading. Before every command it sweeps the
// footprint over the rest of the turn in sim_granularity steps on the local costmap and
// gives up at the first pose whose outline touches a lethal cell or leaves the map.
#pragma once

#include "appld/costmap.hpp"
#include "appld/footprint.hpp"
#include "appld/types.hpp"

namespace appld {

// rotate_recovery's own defaults; it reads the last four from TrajectoryPlannerROS's
// namespace, so a DWA's acc_lim_theta, max_vel_theta, min_in_place_vel_theta and
// yaw_goal_tolerance replace them.
struct RotateRecoveryConfig {
  double sim_granularity = 0.017;  // rad
  double frequency = 20.0;         // Hz
  double acc_lim_th = 3.2;
  double max_rotational_vel = 1.0;
  double min_rotational_vel = 0.4;
  double tolerance = 0.10;
};

class APPLD_API RotateRecovery {
 public:
  enum class Step { Turning, Done, Blocked };

  RotateRecovery(const RotateRecoveryConfig& config, double start_heading);
  // One iteration of runBehavior's loop at the robot's `pose`; `cmd` is the command to
  // publish while Turning (zero otherwise).
  Step step(const Pose2D& pose, const Costmap& local, const Footprint& footprint, Velocity& cmd);

 private:
  RotateRecoveryConfig config_;
  double start_;
  double current_;
  bool got_180_ = false;
};

// Whether the footprint's outline at `pose` touches a lethal cell of `map` or leaves it
// (base_local_planner's CostmapModel::footprintCost < 0).
APPLD_API bool footprintBlocked(const Costmap& map, const Footprint& footprint, const Pose2D& pose);

}  // namespace appld
