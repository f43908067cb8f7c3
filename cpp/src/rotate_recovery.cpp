#include "appld/rotate_recovery.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "appld/dwa/footprint_cells.hpp"

namespace appld {

bool footprintBlocked(const Costmap& map, const Footprint& footprint, const Pose2D& pose) {
  const std::vector<Point2> v = footprint.at(pose);
  std::vector<dwa::GridCell> cells;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2& a = v[i];
    const Point2& b = v[(i + 1) % v.size()];
    int x0, y0, x1, y1;
    if (!map.worldToCell(a.x, a.y, x0, y0) || !map.worldToCell(b.x, b.y, x1, y1)) return true;
    cells.clear();
    dwa::lineCells(x0, x1, y0, y1, cells);
    for (const dwa::GridCell& c : cells)
      if (map.lethalAt(map.index(c.x, c.y))) return true;
  }
  return false;
}

RotateRecovery::RotateRecovery(const RotateRecoveryConfig& config, double start_heading)
    : config_(config), start_(start_heading), current_(start_heading) {}

RotateRecovery::Step RotateRecovery::step(const Pose2D& pose, const Costmap& local,
                                          const Footprint& footprint, Velocity& cmd) {
  cmd = {};
  // runBehavior tests its loop condition on the heading it read one iteration earlier.
  if (got_180_ && std::fabs(normalizeAngle(current_ - start_)) <= config_.tolerance)
    return Step::Done;
  current_ = pose.theta;
  double left;
  if (!got_180_) {
    const double to_180 = std::fabs(normalizeAngle(current_ - (start_ + M_PI)));
    left = M_PI + to_180;
    if (to_180 < config_.tolerance) got_180_ = true;
  } else {
    left = std::fabs(normalizeAngle(current_ - start_));
  }
  for (double a = 0.0; a < left; a += config_.sim_granularity) {
    if (footprintBlocked(local, footprint, {pose.x, pose.y, current_ + a})) return Step::Blocked;
  }
  const double vel =
      std::min(std::max(std::sqrt(2.0 * config_.acc_lim_th * left), config_.min_rotational_vel),
               config_.max_rotational_vel);
  cmd = {0.0, vel};
  return Step::Turning;
}

}  // namespace appld
