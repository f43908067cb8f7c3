#include "appld/ray_caster.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace appld {

namespace {
constexpr double kHitDepth = 1e-6;  // metres past the boundary; far below any sensor noise
}  // namespace

double castRay(const World& world, double x, double y, double angle, double max_range) {
  const double res = world.resolution();
  const double dx = std::cos(angle);
  const double dy = std::sin(angle);
  // Position in cell units relative to the grid origin.
  const double gx = (x - world.origin().x) / res;
  const double gy = (y - world.origin().y) / res;
  int cx = static_cast<int>(std::floor(gx));
  int cy = static_cast<int>(std::floor(gy));
  if (world.occupiedCell(cx, cy)) return 0.0;

  const int step_x = dx > 0 ? 1 : -1;
  const int step_y = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double t_delta_x = dx != 0.0 ? std::fabs(1.0 / dx) : inf;
  const double t_delta_y = dy != 0.0 ? std::fabs(1.0 / dy) : inf;
  double t_max_x = dx != 0.0 ? ((dx > 0 ? (cx + 1 - gx) : (gx - cx)) * t_delta_x) : inf;
  double t_max_y = dy != 0.0 ? ((dy > 0 ? (cy + 1 - gy) : (gy - cy)) * t_delta_y) : inf;
  const double max_t = max_range / res;

  while (true) {
    double t;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_delta_x;
      cx += step_x;
    } else {
      t = t_max_y;
      t_max_y += t_delta_y;
      cy += step_y;
    }
    if (t > max_t) return inf;
    // The entry point lies on the occupied cell's boundary, where floor() (costmap_2d's
    // worldToMap) files it under the free cell in front whenever the beam travels toward
    // -x or -y. A return a hair past the boundary is inside the cell it hit.
    if (world.occupiedCell(cx, cy)) return t * res + kHitDepth;
  }
}

LaserScan castScan(const World& world, const Pose2D& pose, const LidarConfig& config,
                   std::uint64_t seed) {
  if (config.beams <= 0) throw Error("lidar: beams must be positive");
  if (!(config.range_max > config.range_min) || config.range_min < 0.0) {
    throw Error("lidar: need 0 <= range_min < range_max");
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    throw Error("lidar: pose is not finite");
  }
  LaserScan scan;
  scan.angle_min = config.angleMin();
  scan.angle_increment = config.angleIncrement();
  scan.range_min = config.range_min;
  scan.range_max = config.range_max;
  scan.ranges.resize(config.beams);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, config.noise_std > 0 ? config.noise_std : 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < config.beams; ++i) {
    const double a = pose.theta + scan.angle_min + i * scan.angle_increment;
    double r = castRay(world, pose.x, pose.y, a, config.range_max);
    if (std::isfinite(r) && config.noise_std > 0) r += noise(rng);
    if (!(r >= config.range_min && r <= config.range_max)) r = inf;
    scan.ranges[i] = r;
  }
  return scan;
}

}  // namespace appld
