#include "appld/dwa/oscillation_state.hpp"

#include <cmath>

namespace appld::dwa {

void OscillationState::clearFlagsIfMoved(const Pose2D& robot, const DwaFixedConfig& config) {
  if (std::hypot(robot.x - prev_x_, robot.y - prev_y_) > config.oscillation_reset_dist) {
    stuck_left_ = stuck_right_ = rotating_left_ = rotating_right_ = false;
  }
}

void OscillationState::endEscapeIfMoved(const Pose2D& robot, const DwaFixedConfig& config) {
  // angles::shortest_angular_distance: the difference normalised to [-pi, pi].
  const double turned = std::fabs(normalizeAngle(robot.theta - escape_theta_));
  if (std::hypot(robot.x - escape_x_, robot.y - escape_y_) > config.escape_reset_dist ||
      turned > config.escape_reset_theta) {
    escaping_ = false;
  }
}

void OscillationState::afterLegal(double vx, double vtheta, const Pose2D& robot,
                                  const DwaFixedConfig& config) {
  if (!(vx > 0)) {
    if (vtheta < 0) {
      if (rotating_right_) stuck_right_ = true;
      rotating_right_ = true;
    } else if (vtheta > 0) {
      if (rotating_left_) stuck_left_ = true;
      rotating_left_ = true;
    }
    prev_x_ = robot.x;
    prev_y_ = robot.y;
  }
  clearFlagsIfMoved(robot, config);
  endEscapeIfMoved(robot, config);
}

void OscillationState::afterEscape(bool can_escape, const Pose2D& robot,
                                   const DwaFixedConfig& config) {
  clearFlagsIfMoved(robot, config);
  if (!escaping_ && can_escape) {
    escape_x_ = robot.x;
    escape_y_ = robot.y;
    escape_theta_ = robot.theta;
    escaping_ = true;
  }
  endEscapeIfMoved(robot, config);
}

}  // namespace appld::dwa
