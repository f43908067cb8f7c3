// The simulated robot: a differential-drive base that tracks its commanded velocity
// within acceleration limits, a ray-cast LiDAR, and collision of the robot's unpadded
// body against the world. Time advances by step(); a collision stops the robot where it touched.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "appld/footprint.hpp"
#include "appld/laser_scan.hpp"
#include "appld/world.hpp"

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

struct APPLD_API RobotModel {
  std::string name;
  // What collides: the robot's own outline. Footprint padding is a planning margin the
  // planners add, not part of the body.
  Footprint body;
  RobotLimits limits;
  LidarConfig lidar;

  // "jackal": its 0.42 x 0.33 m outline (the planners pad it to 0.62 x 0.53); 2 m/s and
  // 4 rad/s, jackal_control's velocity limits; 4 m/s^2 and 8 rad/s^2, the project's
  // estimate of what the base's motors deliver (jackal_control's controller would allow
  // 20 m/s^2 and 25 rad/s^2; with those the maze's planted demonstration gets stuck, so
  // the change is left to a run of the main job). "bwibot": 0.3 m circle; 1 m/s,
  // 1.5 m/s^2, 2 rad/s, 3 rad/s^2 (the Segway-based BWIBot, for which no controller
  // file is public: the project's own estimate).
  static RobotModel byName(const std::string& name);
};

class APPLD_API Simulator {
 public:
  Simulator(World world, RobotModel robot);

  void reset(const Pose2D& pose, const Velocity& velocity = {});
  // Advances by dt seconds with `command` at the wheels (sub-stepped at <= 5 ms).
  void step(const Velocity& command, double dt);
  LaserScan scan(std::uint64_t seed) const;
  // Whether the robot's body at `pose` overlaps an occupied cell.
  bool collides(const Pose2D& pose) const;

  const Pose2D& pose() const { return pose_; }
  const Velocity& velocity() const { return velocity_; }
  bool collided() const { return collided_; }
  double time() const { return time_; }
  const World& world() const { return world_; }
  const RobotModel& robot() const { return robot_; }

 private:
  World world_;
  RobotModel robot_;
  std::vector<float> distance_;  // world distance field, for quick clearance checks
  Pose2D pose_;
  Velocity velocity_;
  bool collided_ = false;
  double time_ = 0.0;
};

}  // namespace appld
