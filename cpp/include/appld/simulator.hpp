// The simulated robot: a differential-drive base that tracks its commanded velocity
// within acceleration limits, a ray-cast LiDAR, and footprint collision against the
// world. Time advances by step(); a collision stops the robot where it touched.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "appld/footprint.hpp"
#include "appld/laser_scan.hpp"
#include "appld/world.hpp"

namespace appld {

struct RobotLimits {
  double max_v = 2.0;      // m/s (Jackal top speed)
  double max_omega = 4.0;  // rad/s
  double acc_v = 4.0;      // m/s^2
  double acc_omega = 8.0;  // rad/s^2
};

struct APPLD_API RobotModel {
  std::string name;
  Footprint footprint;
  RobotLimits limits;
  LidarConfig lidar;

  // "jackal": padded 0.62 x 0.53 m rectangle, 2 m/s; "bwibot": 0.3 m circle, 1 m/s.
  static RobotModel byName(const std::string& name);
};

class APPLD_API Simulator {
 public:
  Simulator(World world, RobotModel robot);

  void reset(const Pose2D& pose, const Velocity& velocity = {});
  // Advances by dt seconds with `command` at the wheels (sub-stepped at <= 5 ms).
  void step(const Velocity& command, double dt);
  LaserScan scan(std::uint64_t seed) const;
  // Whether the footprint at `pose` overlaps an occupied cell.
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
