// The simulated robot: a differential-drive base that tracks its commanded velocity
// within acceleration limits, a ray-cast LiDAR, and collision of the robot's unpadded
// body against the world. Time advances by step(); a collision stops the robot where it touched.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "appld/footprint.hpp"
#include "appld/laser_scan.hpp"
#include "appld/robot_profile.hpp"
#include "appld/world.hpp"

namespace appld {

struct APPLD_API RobotModel {
  std::string name;
  // What collides: the robot's own outline. Footprint padding is a planning margin the
  // planners add, not part of the body.
  Footprint body;
  RobotLimits limits;
  LidarConfig lidar;

  // The profile's body, base limits and LiDAR.
  static RobotModel fromProfile(const RobotProfile& profile);
  // A built-in profile's (RobotProfile::builtin).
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
