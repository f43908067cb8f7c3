#include "appld/dwa/obstacle_critic.hpp"

#include <algorithm>
#include <cmath>

namespace appld::dwa {

ObstacleCritic::ObstacleCritic(const Footprint& footprint, const InflationModel& inflation)
    : footprint_(footprint), inflation_(inflation) {}

double ObstacleCritic::footprintCost(const Costmap& map, const Pose2D& pose) const {
  int cx, cy;
  if (!map.worldToCell(pose.x, pose.y, cx, cy)) return -1.0;
  const double res = map.resolution();
  const double d_center = map.distanceAt(cx, cy);
  const double reach = footprint_.circumscribedRadius() + 1.5 * M_SQRT2 * res;
  // Every outline cell is within `reach` of the centre cell's centre, so its
  // distance to an obstacle is at least d_center - reach (the field is 1-Lipschitz).
  const Point2 c = map.cellCenter(cx, cy);
  const bool window_margin = c.x - map.origin().x > reach && c.y - map.origin().y > reach &&
                             map.origin().x + map.width() * res - c.x > reach &&
                             map.origin().y + map.height() * res - c.y > reach;
  const double center_cost = inflation_.cost(d_center);
  if (window_margin && d_center - reach > inflation_.cutoff()) return center_cost;
  const double outline = outlineCost(map, pose);
  if (outline < 0) return -1.0;
  return std::max(outline, center_cost);
}

double ObstacleCritic::outlineCost(const Costmap& map, const Pose2D& pose) const {
  const std::vector<Point2>& poly = footprint_.polygon();
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  int vx[16], vy[16];
  const std::size_t n = std::min<std::size_t>(poly.size(), 16);
  for (std::size_t i = 0; i < n; ++i) {
    const double wx = pose.x + c * poly[i].x - s * poly[i].y;
    const double wy = pose.y + s * poly[i].x + c * poly[i].y;
    if (!map.worldToCell(wx, wy, vx[i], vy[i])) return -1.0;
  }
  double worst = 0.0;
  for (std::size_t e = 0; e < n; ++e) {
    int x = vx[e], y = vy[e];
    const int x1 = vx[(e + 1) % n], y1 = vy[(e + 1) % n];
    const int dx = std::abs(x1 - x), dy = -std::abs(y1 - y);
    const int sx = x < x1 ? 1 : -1, sy = y < y1 ? 1 : -1;
    int err = dx + dy;
    while (true) {
      const float d = map.distanceAt(x, y);
      if (d <= 0.0f) return -1.0;
      worst = std::max(worst, static_cast<double>(inflation_.cost(d)));
      if (x == x1 && y == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        x += sx;
      }
      if (e2 <= dx) {
        err += dx;
        y += sy;
      }
    }
  }
  return worst;
}

}  // namespace appld::dwa
