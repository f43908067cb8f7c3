#include "appld/move_base.hpp"

#include <cmath>
#include <vector>

namespace appld {

namespace {

// move_base's default list (loadDefaultRecoveryBehaviors), without the rotations when
// clearing_rotation_allowed is false.
std::vector<RecoveryBehavior> behaviours(const MoveBaseConfig& c) {
  if (!c.clearing_rotation_allowed)
    return {RecoveryBehavior::ConservativeReset, RecoveryBehavior::AggressiveReset};
  return {RecoveryBehavior::ConservativeReset, RecoveryBehavior::RotateRecovery,
          RecoveryBehavior::AggressiveReset, RecoveryBehavior::RotateRecovery};
}

}  // namespace

const char* recoveryName(RecoveryBehavior behavior) {
  switch (behavior) {
    case RecoveryBehavior::ConservativeReset:
      return "conservative_reset";
    case RecoveryBehavior::RotateRecovery:
      return "rotate_recovery";
    case RecoveryBehavior::AggressiveReset:
      return "aggressive_reset";
  }
  return "unknown";
}

const char* triggerName(RecoveryTrigger trigger) {
  switch (trigger) {
    case RecoveryTrigger::None:
      return "none";
    case RecoveryTrigger::Planning:
      return "planning";
    case RecoveryTrigger::Controlling:
      return "controlling";
    case RecoveryTrigger::Oscillation:
      return "oscillation";
  }
  return "unknown";
}

MoveBase::MoveBase(const MoveBaseConfig& config) : config_(config) {
  if (!(config.controller_patience >= 0) || !(config.planner_patience >= 0) ||
      !(config.oscillation_timeout >= 0) || !(config.oscillation_distance >= 0)) {
    throw Error("move_base: patience, oscillation timeout and distance must be >= 0");
  }
}

void MoveBase::start(double t, const Pose2D& pose) {
  state_ = MoveBaseState::Planning;
  trigger_ = RecoveryTrigger::None;
  recovery_index_ = 0;
  last_valid_plan_ = last_valid_control_ = last_oscillation_reset_ = t;
  oscillation_pose_ = {pose.x, pose.y};
}

void MoveBase::observe(double t, const Pose2D& pose) {
  if (std::hypot(pose.x - oscillation_pose_.x, pose.y - oscillation_pose_.y) >=
      config_.oscillation_distance) {
    last_oscillation_reset_ = t;
    oscillation_pose_ = {pose.x, pose.y};
    if (trigger_ == RecoveryTrigger::Oscillation) recovery_index_ = 0;
  }
}

void MoveBase::planned(double t, bool found) {
  if (state_ == MoveBaseState::Clearing || state_ == MoveBaseState::Aborted) return;
  if (found) {
    last_valid_plan_ = t;
    if (trigger_ == RecoveryTrigger::Planning) recovery_index_ = 0;
    state_ = MoveBaseState::Controlling;
    return;
  }
  // While controlling, a failed replan leaves the old plan in force; in PLANNING the
  // planner thread keeps trying until planner_patience has passed since the last plan.
  if (state_ != MoveBaseState::Planning) return;
  if (t > last_valid_plan_ + config_.planner_patience) {
    state_ = MoveBaseState::Clearing;
    trigger_ = RecoveryTrigger::Planning;
  }
}

void MoveBase::controlled(double t, bool valid) {
  if (state_ != MoveBaseState::Controlling) return;
  // Checked before the command as executeCycle does; the cycle's command still goes out.
  if (config_.oscillation_timeout > 0.0 &&
      last_oscillation_reset_ + config_.oscillation_timeout < t) {
    state_ = MoveBaseState::Clearing;
    trigger_ = RecoveryTrigger::Oscillation;
  }
  if (valid) {
    last_valid_control_ = t;
    if (trigger_ == RecoveryTrigger::Controlling) recovery_index_ = 0;
    return;
  }
  if (t > last_valid_control_ + config_.controller_patience) {
    state_ = MoveBaseState::Clearing;
    trigger_ = RecoveryTrigger::Controlling;
  } else {
    last_valid_plan_ = t;
    state_ = MoveBaseState::Planning;
  }
}

bool MoveBase::nextRecovery(RecoveryBehavior& behavior) {
  if (state_ != MoveBaseState::Clearing) return false;
  const std::vector<RecoveryBehavior> list = behaviours(config_);
  if (!config_.recovery_behavior_enabled || recovery_index_ >= static_cast<int>(list.size())) {
    state_ = MoveBaseState::Aborted;
    return false;
  }
  behavior = list[static_cast<std::size_t>(recovery_index_++)];
  return true;
}

void MoveBase::recovered(double t) {
  if (state_ != MoveBaseState::Clearing) return;
  last_oscillation_reset_ = t;
  last_valid_plan_ = t;
  state_ = MoveBaseState::Planning;
}

double MoveBase::resetDistance(RecoveryBehavior behavior) const {
  return behavior == RecoveryBehavior::AggressiveReset ? 4.0 * config_.circumscribed_radius
                                                       : config_.conservative_reset_dist;
}

std::string MoveBase::reason() const {
  if (state_ != MoveBaseState::Aborted) return "";
  switch (trigger_) {
    case RecoveryTrigger::Controlling:
      return "aborted: no valid control, even after the recovery behaviors";
    case RecoveryTrigger::Planning:
      return "aborted: no valid plan, even after the recovery behaviors";
    case RecoveryTrigger::Oscillation:
      return "aborted: the robot kept oscillating, even after the recovery behaviors";
    case RecoveryTrigger::None:
      break;
  }
  return "aborted";
}

}  // namespace appld
