// A planar laser scan with sensor_msgs/LaserScan's fields. A range that is not
// finite, or outside [range_min, range_max], is "no return": it never marks an
// obstacle.
#pragma once

#include <vector>

#include "appld/types.hpp"

namespace appld {

struct LaserScan {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
  std::vector<double> ranges;

  bool isReturn(double r) const { return r >= range_min && r <= range_max; }
};

// Jackal-like 2D LiDAR: 270 degrees, 720 beams, 30 m.
struct LidarConfig {
  double fov = 4.71238898038469;  // 270 degrees
  int beams = 720;
  double range_min = 0.1;
  double range_max = 30.0;
  double noise_std = 0.01;  // metres, Gaussian, per beam

  double angleMin() const { return -0.5 * fov; }
  double angleIncrement() const { return beams > 1 ? fov / (beams - 1) : 0.0; }
};

}  // namespace appld
