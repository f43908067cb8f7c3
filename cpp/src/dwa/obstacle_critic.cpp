#include "appld/dwa/obstacle_critic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace appld::dwa {

ObstacleCritic::ObstacleCritic(const Footprint& footprint, const InflationModel& inflation)
    : footprint_(footprint), inflation_(inflation) {
  const std::vector<Point2>& poly = footprint_.polygon();
  for (std::size_t i = 0; i < 4 && i < poly.size(); ++i) {
    quad_x_[i] = poly[i].x;
    quad_y_[i] = poly[i].y;
  }
  quad_ = poly.size() == 4;
}

namespace {

// The smallest distance on the cells strictly between the ends of costmap_2d's
// LineIterator from (x0, y0) to (x1, y1) (Bresenham with the error term starting at half
// the major extent), or `nearest` if that is smaller.
float interiorMin(const float* field, int width, int x0, int y0, int x1, int y1, float nearest) {
  const int adx = std::abs(x1 - x0), ady = std::abs(y1 - y0);
  const bool x_major = adx >= ady;
  const int den = x_major ? adx : ady;
  const int numadd = x_major ? ady : adx;
  // Steps in the flat array: along the major axis every cell, along the minor axis
  // when the error term overflows.
  const int step_x = x1 >= x0 ? 1 : -1, step_y = y1 >= y0 ? width : -width;
  const int major_step = x_major ? step_x : step_y;
  const int minor_step = x_major ? step_y : step_x;
  int index = y0 * width + x0;
  int num = den / 2;
  // Two running minima halve the dependency chain of the loop.
  float even = nearest, odd = nearest;
  for (int k = 1; k < den; ++k) {
    num += numadd;
    if (num >= den) {
      num -= den;
      index += minor_step;
    }
    index += major_step;
    if (k & 1) {
      odd = std::min(odd, field[index]);
    } else {
      even = std::min(even, field[index]);
    }
  }
  return std::min(even, odd);
}

// Smallest distance on the line of cells from (x0, y0) to (x1, y1), or `nearest` if
// that is smaller. Every cell lies within half the edge (plus a cell) of one of its
// ends, so no cell is nearer than (d0 + d1 - length) / 2 - res, with the Manhattan
// extent as an upper bound on the length (the distance field is 1-Lipschitz): an edge
// that cannot beat `nearest` or the cost cutoff is not walked.
float edgeDistance(const Costmap& map, int x0, int y0, float d0, int x1, int y1, float d1,
                   float nearest, float res, float cutoff) {
  nearest = std::min({nearest, d0, d1});
  const int adx = std::abs(x1 - x0), ady = std::abs(y1 - y0);
  // The edge is at most this long: the chord of a Chebyshev extent never exceeds the
  // extent's major axis times sqrt(2), and is at least the major axis.
  const float length = res * static_cast<float>(adx + ady);
  const float bound = 0.5f * (d0 + d1 - length) - res;
  if (bound >= nearest || bound > cutoff) return nearest;
  return interiorMin(map.distance().data(), map.width(), x0, y0, x1, y1, nearest);
}

}  // namespace

bool ObstacleCritic::visit(const Costmap& map, const Pose2D& pose, double cos_theta,
                           double sin_theta, RolloutObstacleState& state, std::size_t& cell,
                           const OutlineMemo* memo) const {
  int cx, cy;
  const bool on_map = memo != nullptr ? memo->locator().toCell(pose.x, pose.y, cx, cy)
                                      : map.worldToCell(pose.x, pose.y, cx, cy);
  if (!on_map) return false;
  cell = map.index(cx, cy);
  const double res = map.resolution();
  const float d_center = map.distanceAt(cx, cy);
  if (d_center <= 0.0f) return false;
  state.min_dist = std::min(state.min_dist, d_center);
  // Every outline cell is within `reach` of the centre cell's centre.
  const double reach = this->reach(res);
  const Point2 c = map.cellCenter(cx, cy);
  const bool inside = c.x - map.origin().x > reach && c.y - map.origin().y > reach &&
                      map.origin().x + map.width() * res - c.x > reach &&
                      map.origin().y + map.height() * res - c.y > reach;
  const double lower = d_center - reach;
  if (inside && (lower >= state.min_dist || lower > inflation_.cutoff())) return true;
  int v[8];
  std::uint64_t key;
  float d;
  if (memo != nullptr && quad_ && memo->enabled() &&
      memo->locator().fourCells(pose.x, pose.y, cos_theta, sin_theta, quad_x_, quad_y_, v, &key)) {
    OutlineMemo::Slot& slot = memo->distanceSlot(key);
    if (slot.epoch != memo->epoch() || slot.key != key) {
      const float inf = std::numeric_limits<float>::infinity();
      slot = {key, memo->epoch(), cellsDistance(map, v, 4, inf, inf)};
    }
    d = std::min(state.min_dist, slot.probed);
  } else {
    d = outlineDistance(map, pose, cos_theta, sin_theta, state.min_dist);
  }
  if (d <= 0.0f) return false;
  state.min_dist = d;
  return true;
}

ObstacleCritic::ClearZone ObstacleCritic::clearZone(const Costmap& map) const {
  const double reach = this->reach(map.resolution());
  // A vertex lies within reach of its centre cell's centre, so one cell more than reach
  // from the edges keeps every vertex on the map.
  const int margin = static_cast<int>(std::ceil(reach / map.resolution())) + 1;
  return {reach, margin, map.width() - 1 - margin, map.height() - 1 - margin,
          1.0 / map.resolution()};
}

namespace {

constexpr int kMemoBits = ObstacleCritic::OutlineMemo::kBits;

struct MemoTable {
  std::vector<ObstacleCritic::OutlineMemo::Slot> slots, distances;
  std::uint32_t epoch = 0;
  // The map and the footprint the epoch's slots describe (a key holds cell indices
  // only). Holding a copy keeps the map's field alive, so a new map can never share its
  // address.
  Costmap map;
  std::vector<Point2> footprint;
};

MemoTable& memoTable() {
  thread_local MemoTable table;
  return table;
}

}  // namespace

ObstacleCritic::OutlineMemo::OutlineMemo(const Costmap& map, const ObstacleCritic& critic)
    : locate_(map, 1.0 / map.resolution()) {
  MemoTable& t = memoTable();
  const std::vector<Point2>& footprint = critic.footprint_.polygon();
  const bool same =
      !t.slots.empty() && t.map.sharesField(map) && t.map.width() == map.width() &&
      t.map.height() == map.height() && t.map.resolution() == map.resolution() &&
      t.map.origin().x == map.origin().x && t.map.origin().y == map.origin().y &&
      t.footprint.size() == footprint.size() &&
      std::equal(footprint.begin(), footprint.end(), t.footprint.begin(),
                 [](const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; });
  if (!same) {
    if (t.slots.empty() || ++t.epoch == 0) {
      // First use, or the epoch wrapped: no slot may match a new epoch by accident.
      t.slots.assign(std::size_t{1} << kMemoBits, Slot{0, 0, 0.0f});
      t.distances.assign(std::size_t{1} << ObstacleCritic::OutlineMemo::kDistanceBits,
                         Slot{0, 0, 0.0f});
      t.epoch = 1;
    }
    t.map = map;
    t.footprint = footprint;
  }
  epoch_ = t.epoch;
  slots_ = t.slots.data();
  distances_ = t.distances.data();
  enabled_ = footprint.size() <= 4 && CellLocator::smallIndices(map.width(), map.height());
}

bool ObstacleCritic::outlineClear(const Costmap& map, const ClearZone& zone,
                                  const CellLocator& locate, const Pose2D& pose, double c, double s,
                                  float& probed, ClearOutline& last_clear,
                                  const OutlineMemo* memo) const {
  const std::vector<Point2>& poly = footprint_.polygon();
  constexpr std::size_t kMax = ClearOutline::kMaxVertices;
  int v[2 * kMax];
  const std::size_t n = std::min(poly.size(), kMax);
  if (n != 4 || !locate.fourCells(pose.x, pose.y, c, s, quad_x_, quad_y_, v)) {
    for (std::size_t i = 0; i < n; ++i) {
      const double wx = pose.x + c * poly[i].x - s * poly[i].y;
      const double wy = pose.y + s * poly[i].x + c * poly[i].y;
      if (!locate.toCell(wx, wy, v[2 * i], v[2 * i + 1])) return false;
    }
  }
  // The outline of the last clear pose again (consecutive steps often keep their cells);
  // `probed` already holds its vertices' distances.
  if (sameCells(last_clear, v, n)) return true;
  OutlineMemo::Slot* slot = nullptr;
  std::uint64_t key = 0;
  if (memo != nullptr && memo->enabled()) {
    key = memoKey(map, v, n);
    slot = &memo->slot(key);
    if (slot->epoch == memo->epoch() && slot->key == key) {
      if (slot->probed < 0.0f) return false;
      probed = std::min(probed, slot->probed);
      rememberCells(last_clear, v, n);
      return true;
    }
  }
  return outlineMiss(map, zone, v, n, probed, last_clear, memo, slot, key);
}

bool ObstacleCritic::outlineMiss(const Costmap& map, const ClearZone& zone, const int* v,
                                 std::size_t n, float& probed, ClearOutline& last_clear,
                                 const OutlineMemo* memo, OutlineMemo::Slot* slot,
                                 std::uint64_t key) const {
  float vd[ClearOutline::kMaxVertices];
  float read = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    vd[i] = map.distanceAt(v[2 * i], v[2 * i + 1]);
    read = std::min(read, vd[i]);
  }
  bool clear = read > 0.0f;
  if (clear) clear = edgesClear(map, zone, v, vd, n, read, last_clear);
  probed = std::min(probed, read);
  if (slot != nullptr) *slot = {key, memo->epoch(), clear ? read : -1.0f};
  return clear;
}

bool ObstacleCritic::edgesClear(const Costmap& map, const ClearZone& zone, const int* v,
                                const float* vd, std::size_t n, float& probed,
                                ClearOutline& last_clear) const {
  const float* field = map.distance().data();
  const double unit = map.resolution() * (1.0 + 1e-6);
  const double inv_unit = zone.inv_resolution * (1.0 - 1e-6);
  const int* known = last_clear.count == n ? last_clear.cells : nullptr;
  for (std::size_t e = 0; e < n; ++e) {
    const std::size_t f = e + 1 == n ? 0 : e + 1;
    if (known != nullptr && known[2 * e] == v[2 * e] && known[2 * e + 1] == v[2 * e + 1] &&
        known[2 * f] == v[2 * f] && known[2 * f + 1] == v[2 * f + 1]) {
      continue;
    }
    const int adx = std::abs(v[2 * f] - v[2 * e]), ady = std::abs(v[2 * f + 1] - v[2 * e + 1]);
    const int den = std::max(adx, ady), numadd = std::min(adx, ady);
    // Both ends lie at positive distances, so this also passes a one-cell line. A lethal
    // cell p of the line lies in the ends' bounding box, where |p - a| + |p - b| is at
    // most the Manhattan extent, and is at least d_a from a and d_b from b (the field is
    // 1-Lipschitz over cell centres): ends farther apart than that leave no room for one.
    const double sum = static_cast<double>(vd[e]) + vd[f];
    if (sum > unit * (den + numadd)) continue;
    // A whole line's cells stay within 1/2 + 1/(2 den) cells (along the minor axis) of
    // the straight line between its end cells, so |p - a| + |p - b| is at most the
    // length plus twice that (the sum is convex: its maximum over that band is at a
    // corner); tighter than the Manhattan extent for slanted edges.
    // sum > unit * (sqrt(den^2 + numadd^2) + 1 + 1 / den), multiplied by den and squared
    // (no square root or division; the rounding is far inside unit's margin).
    const double t = den * (sum * inv_unit - 1.0) - 1.0;
    if (t > 0.0 &&
        t * t > static_cast<double>(den) * den *
                    (static_cast<double>(den) * den + static_cast<double>(numadd) * numadd))
      continue;
    // Else every cell is read: a footprint edge is a few cells long, and the walk is
    // cheaper than splitting it (a division per split) and has no branch per cell.
    const float nearest =
        interiorMin(field, map.width(), v[2 * e], v[2 * e + 1], v[2 * f], v[2 * f + 1], probed);
    probed = nearest;
    if (nearest <= 0.0f) return false;
  }
  rememberCells(last_clear, v, n);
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
  constexpr std::size_t kMax = ClearOutline::kMaxVertices;
  int v[2 * kMax];
  const std::size_t n = std::min(poly.size(), kMax);
  for (std::size_t i = 0; i < n; ++i) {
    const double wx = pose.x + c * poly[i].x - s * poly[i].y;
    const double wy = pose.y + s * poly[i].x + c * poly[i].y;
    if (!map.worldToCell(wx, wy, v[2 * i], v[2 * i + 1])) return -1.0f;
  }
  return cellsDistance(map, v, n, bound, static_cast<float>(inflation_.cutoff()));
}

float ObstacleCritic::cellsDistance(const Costmap& map, const int* v, std::size_t n, float bound,
                                    float cutoff) const {
  float vd[ClearOutline::kMaxVertices];
  float nearest = bound;
  for (std::size_t i = 0; i < n; ++i) {
    vd[i] = map.distanceAt(v[2 * i], v[2 * i + 1]);
    nearest = std::min(nearest, vd[i]);
  }
  const float res = static_cast<float>(map.resolution());
  for (std::size_t e = 0; e < n && nearest > 0.0f; ++e) {
    const std::size_t f = (e + 1) % n;
    nearest = edgeDistance(map, v[2 * e], v[2 * e + 1], vd[e], v[2 * f], v[2 * f + 1], vd[f],
                           nearest, res, cutoff);
  }
  return nearest;
}

}  // namespace appld::dwa
