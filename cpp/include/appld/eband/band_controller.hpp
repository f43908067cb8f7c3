// The differential-drive law of eband_local_planner's EBandTrajectoryCtrl
// (differential_drive: true, the default and the BWIBot's mode). Kept separate from
// the band so the law can be tested on hand-made bands. The robot's heading is band[0]'s
// and the goal yaw the band's last bubble's, as eband reads them. In order: (1) near the
// band's last bubble (|dx|, |dy| <= 0.6 xy_goal_tolerance in the robot frame, or already
// in the final turn) rotate in place toward the goal yaw (k_prop * error plus
// min_in_place_vel_th, capped by max_vel_th) until within yaw_goal_tolerance, then
// report the goal reached; leaving xy_goal_tolerance ends the final turn (hysteresis).
// (2) If the heading error to bubble 1 exceeds rotation_threshold_multiplier *
// atan2(0.7 * expansion_1, distance_1), rotate in place with k_prop * error, clamped to
// [min_in_place_vel_th, max_vel_th]. (3) Otherwise drive: v = bubble_velocity_multiplier
// * 0.7 * expansion_0 * vmax * cos(error), clamped to [min_vel_lin, max_vel_lin]; vmax is
// max_vel_lin except within 0.75 m (straight line, in float as eband computes it) of the
// band's last bubble, where it is 0.15 if max_vel_lin < 0.3 and max_vel_lin / 2 otherwise
// (the clamps keep the unhalved max_vel_lin); omega = k_prop * error capped by
// max_vel_th. The holonomic law (k_damp, virtual_mass, acceleration limits) is not used
// by eband in this mode and is not modelled; an optional braking cap
// (EbandFixedConfig::goal_braking) is off by default.
#pragma once

#include <vector>

#include "appld/eband/eband_config.hpp"
#include "appld/eband/elastic_band.hpp"

namespace appld::eband {

struct ControlOutput {
  Velocity cmd;
  bool valid = false;
  bool goal_reached = false;
  bool in_place = false;
};

class APPLD_API DiffDriveController {
 public:
  explicit DiffDriveController(const EbandFixedConfig& config) : config_(config) {}

  // band[0] is the robot's bubble (its theta the robot's heading), the last bubble's
  // theta the yaw wanted there. Needs at least two bubbles.
  ControlOutput compute(const std::vector<Bubble>& band, double max_vel_lin, double max_vel_th);
  // The speed scale of step (3), `to_goal` the offset of the band's last bubble.
  static double slowedMaxVelLin(double max_vel_lin, Point2 to_goal);
  // Heading error beyond which the robot turns in place before moving to bubble 1.
  double inPlaceThreshold(const std::vector<Bubble>& band) const;

  bool inFinalGoalTurn() const { return in_final_goal_turn_; }
  void reset() { in_final_goal_turn_ = false; }

 private:
  EbandFixedConfig config_;
  bool in_final_goal_turn_ = false;
};

}  // namespace appld::eband
