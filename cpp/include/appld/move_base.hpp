// move_base's navigation state machine around the local planner (MoveBase::executeCycle):
// PLANNING until a global plan exists; CONTROLLING while the planner returns valid
// commands; CLEARING when it has not for controller_patience, when no plan was found for
// planner_patience, or when the robot has not moved oscillation_distance within
// oscillation_timeout (0 disables it, move_base's default). Clearing runs the next of the
// default recoveries - conservative reset, rotate recovery, aggressive reset, rotate
// recovery - and goes back to planning; with none left the goal is aborted. Progress in
// the trigger's own terms (a valid command, a plan, moving oscillation_distance) starts
// the recoveries over. The closed loop owns the costmaps and the clock; this class only
// decides. Defaults are move_base.cpp's own.
#pragma once

#include <string>

#include "appld/rotate_recovery.hpp"
#include "appld/types.hpp"

namespace appld {

struct MoveBaseConfig {
  double controller_patience = 15.0;  // s
  double planner_patience = 5.0;      // s
  double oscillation_timeout = 0.0;   // s; 0 = never
  double oscillation_distance = 0.5;  // m
  bool recovery_behavior_enabled = true;
  bool clearing_rotation_allowed = true;
  double conservative_reset_dist = 3.0;  // m, the side of the square kept
  // move_base reads local_costmap/circumscribed_radius, which costmap_2d never sets, so
  // its 0.46 default makes the aggressive reset keep a 4 x 0.46 = 1.84 m square.
  double circumscribed_radius = 0.46;
  // clear_costmap_recovery clears only layers named "obstacles"; the Jackal's (and
  // BARN's) obstacle layer is "obstacles_layer", so there its resets clear nothing. true
  // clears the local costmap outside the kept square, as a layer named "obstacles" would.
  bool reset_clears_obstacle_layer = false;
  RotateRecoveryConfig rotate;
};

enum class MoveBaseState { Planning, Controlling, Clearing, Aborted };
enum class RecoveryTrigger { None, Planning, Controlling, Oscillation };
enum class RecoveryBehavior { ConservativeReset = 0, RotateRecovery = 1, AggressiveReset = 2 };

APPLD_API const char* recoveryName(RecoveryBehavior behavior);
APPLD_API const char* triggerName(RecoveryTrigger trigger);

class APPLD_API MoveBase {
 public:
  explicit MoveBase(const MoveBaseConfig& config = MoveBaseConfig());

  // A new goal at time t (move_base's executeCb).
  void start(double t, const Pose2D& pose);
  // Start of every cycle: the oscillation clock restarts once the robot has moved
  // oscillation_distance from where it last restarted.
  void observe(double t, const Pose2D& pose);
  // A planning attempt in PLANNING (or a replan while CONTROLLING).
  void planned(double t, bool found);
  // The local planner's verdict in CONTROLLING.
  void controlled(double t, bool valid);
  // In CLEARING: the behaviour to run now (the index advances), or false when none is
  // left (the state is then Aborted and reason() says why).
  bool nextRecovery(RecoveryBehavior& behavior);
  // After the behaviour nextRecovery gave has finished (a rotation may take many cycles).
  void recovered(double t);

  MoveBaseState state() const { return state_; }
  RecoveryTrigger trigger() const { return trigger_; }
  // Side of the square kept by the reset behaviour (cells outside it are cleared).
  double resetDistance(RecoveryBehavior behavior) const;
  const MoveBaseConfig& config() const { return config_; }
  std::string reason() const;

 private:
  MoveBaseConfig config_;
  MoveBaseState state_ = MoveBaseState::Planning;
  RecoveryTrigger trigger_ = RecoveryTrigger::None;
  int recovery_index_ = 0;
  double last_valid_plan_ = 0.0, last_valid_control_ = 0.0, last_oscillation_reset_ = 0.0;
  Point2 oscillation_pose_;
};

}  // namespace appld
