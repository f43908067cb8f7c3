#include "appld/dwa/obstacle_critic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace appld::dwa {

ObstacleCritic::ObstacleCritic(const Footprint& footprint, const InflationModel& inflation)
    : footprint_(footprint), inflation_(inflation) {}

namespace {

// Smallest distance on the line of cells from (x0, y0) to (x1, y1), or `nearest` if
// that is smaller. The cells are costmap_2d's LineIterator (Bresenham with the error
// term starting at half the major extent), whose k-th cell has the closed form
// major = k, minor = floor((major_extent / 2 + k * minor_extent) / major_extent); so a
// range of cells can be judged from its two ends without walking it: cell k of a range
// [i, j] lies within (k - i) steps of length `step` (plus a cell) of cell i, so no
// cell in it is nearer than (d(i) + d(j) - (j - i) * step) / 2 - res (the distance
// field is 1-Lipschitz). Ranges that cannot beat `nearest` or the cost cutoff are
// dropped; the others are halved.
float edgeDistance(const Costmap& map, int x0, int y0, float d0, int x1, int y1, float d1,
                   float nearest, float res, float cutoff) {
  const int adx = std::abs(x1 - x0), ady = std::abs(y1 - y0);
  const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
  const bool x_major = adx >= ady;
  const int den = x_major ? adx : ady;
  const int numadd = x_major ? ady : adx;
  const int start = den / 2;
  const float* field = map.distance().data();
  const int width = map.width();
  auto at = [&](int k) {
    const int minor = (start + k * numadd) / den;
    const int x = x0 + sx * (x_major ? k : minor);
    const int y = y0 + sy * (x_major ? minor : k);
    return field[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x];
  };
  nearest = std::min({nearest, d0, d1});
  if (den <= 1) return nearest;
  const float ratio = static_cast<float>(numadd) / static_cast<float>(den);
  const float step = res * std::sqrt(1.0f + ratio * ratio);
  struct Range {
    int i, j;
    float di, dj;
  };
  Range stack[64];
  int top = 0;
  stack[top++] = {0, den, d0, d1};
  while (top > 0 && nearest > 0.0f) {
    const Range r = stack[--top];
    if (r.j - r.i <= 1) continue;
    const float bound = 0.5f * (r.di + r.dj - static_cast<float>(r.j - r.i) * step) - res;
    if (bound >= nearest || bound > cutoff) continue;
    if (r.j - r.i <= 3 || top >= 62) {
      for (int k = r.i + 1; k < r.j; ++k) nearest = std::min(nearest, at(k));
      continue;
    }
    const int m = (r.i + r.j) / 2;
    const float dm = at(m);
    nearest = std::min(nearest, dm);
    stack[top++] = {r.i, m, r.di, dm};
    stack[top++] = {m, r.j, dm, r.dj};
  }
  return nearest;
}

}  // namespace

bool ObstacleCritic::visit(const Costmap& map, const Pose2D& pose, double cos_theta,
                           double sin_theta, RolloutObstacleState& state,
                           std::size_t& cell) const {
  int cx, cy;
  if (!map.worldToCell(pose.x, pose.y, cx, cy)) return false;
  cell = map.index(cx, cy);
  const double res = map.resolution();
  const float d_center = map.distanceAt(cx, cy);
  if (d_center <= 0.0f) return false;
  state.min_dist = std::min(state.min_dist, d_center);
  // Every outline cell is within `reach` of the centre cell's centre.
  const double reach = footprint_.circumscribedRadius() + 1.5 * M_SQRT2 * res;
  const Point2 c = map.cellCenter(cx, cy);
  const bool inside = c.x - map.origin().x > reach && c.y - map.origin().y > reach &&
                      map.origin().x + map.width() * res - c.x > reach &&
                      map.origin().y + map.height() * res - c.y > reach;
  const double lower = d_center - reach;
  if (inside && (lower >= state.min_dist || lower > inflation_.cutoff())) return true;
  const float d = outlineDistance(map, pose, cos_theta, sin_theta, state.min_dist);
  if (d <= 0.0f) return false;
  state.min_dist = d;
  return true;
}

double ObstacleCritic::footprintCost(const Costmap& map, const Pose2D& pose) const {
  RolloutObstacleState state;
  std::size_t cell;
  if (!visit(map, pose, std::cos(pose.theta), std::sin(pose.theta), state, cell)) return -1.0;
  return cost(state);
}

float ObstacleCritic::outlineDistance(const Costmap& map, const Pose2D& pose, double c, double s,
                                      float bound) const {
  const std::vector<Point2>& poly = footprint_.polygon();
  constexpr std::size_t kMax = 32;
  int v[2 * kMax];
  const std::size_t n = std::min(poly.size(), kMax);
  for (std::size_t i = 0; i < n; ++i) {
    const double wx = pose.x + c * poly[i].x - s * poly[i].y;
    const double wy = pose.y + s * poly[i].x + c * poly[i].y;
    if (!map.worldToCell(wx, wy, v[2 * i], v[2 * i + 1])) return -1.0f;
  }
  float vd[kMax];
  float nearest = bound;
  for (std::size_t i = 0; i < n; ++i) {
    vd[i] = map.distanceAt(v[2 * i], v[2 * i + 1]);
    nearest = std::min(nearest, vd[i]);
  }
  const float res = static_cast<float>(map.resolution());
  const float cutoff = static_cast<float>(inflation_.cutoff());
  for (std::size_t e = 0; e < n && nearest > 0.0f; ++e) {
    const std::size_t f = (e + 1) % n;
    nearest = edgeDistance(map, v[2 * e], v[2 * e + 1], vd[e], v[2 * f], v[2 * f + 1], vd[f],
                           nearest, res, cutoff);
  }
  return nearest;
}

}  // namespace appld::dwa
