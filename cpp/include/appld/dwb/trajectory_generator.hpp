// dwb_plugins' StandardTrajectoryGenerator and LimitedAccelGenerator: a twist rolled out
// over sim_time in equal steps, as many as ceil(max(|v| sim_time / linear_granularity,
// |v_theta| sim_time / angular_granularity)) (or ceil(sim_time / time_granularity) when
// discretising by time), at least one. Unlike base_local_planner, each step first
// updates the velocity (toward the twist within acc/decel limits, or straight to it for
// LimitedAccel), then moves with the new velocity. The poses are the start, one per step,
// and, with include_last_point, the last pose once more: critics that read every pose
// see the start and the end twice as DWB's do.
#pragma once

#include <vector>

#include "appld/dwb/dwb_config.hpp"
#include "appld/dwb/kinematic_parameters.hpp"
#include "appld/types.hpp"

namespace appld::dwb {

struct Trajectory {
  Velocity twist;
  std::vector<Pose2D> poses;
};

class APPLD_API TrajectoryGenerator {
 public:
  explicit TrajectoryGenerator(const DwbFixedConfig& config) : config_(config) {}

  int stepCount(const Velocity& twist, double sim_time) const;
  // The window's step for the velocity iterator: sim_time (standard) or sim_period.
  double windowTime(double sim_time) const;
  // Fills `out` (its buffer is reused); returns the number of integration steps.
  int generate(const Pose2D& start, const Velocity& current, const Velocity& twist,
               const KinematicParameters& kin, double sim_time, Trajectory& out) const;

 private:
  DwbFixedConfig config_;
};

}  // namespace appld::dwb
