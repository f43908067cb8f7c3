#include "appld/dwa/rollout_screen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace appld::dwa {

RolloutScreener::RolloutScreener(const TrajectoryGenerator& generator, const ObstacleCritic& critic,
                                 const Costmap& map, const DistanceGrid& path,
                                 const DistanceGrid& goal, const MapGridBlocking& blocking,
                                 double unit, const Pose2D& start, const Velocity& current)
    : generator_(generator),
      critic_(critic),
      map_(map),
      path_(path),
      goal_(goal),
      unit_(unit),
      start_(start),
      start_cos_(std::cos(start.theta)),
      start_sin_(std::sin(start.theta)),
      current_(current),
      zone_(critic.clearZone(map)),
      memo_(map, critic) {
  const double res = map.resolution();
  // A cell is blocked only at d <= res * sqrt(key + 0.5): beyond, the squared cell
  // distance rounds above key.
  const double blocked = res * std::sqrt(blocking.key() + 0.5) * (1.0 + 1e-9);
  // A pose and its cell's centre are at most half a diagonal apart, at both ends of the
  // move; the rest covers the float field.
  free_margin_ = std::max(zone_.reach, blocked) + M_SQRT2 * res + 1e-6;
}

RolloutScreen RolloutScreener::screen(double vx, double vtheta) const {
  const Pose2D& start = start_;
  const Velocity& current = current_;
  RolloutScreen r;
  r.end = start;
  r.closest = start;
  bool legal = true;
  float probed = std::numeric_limits<float>::infinity();
  float closest = probed;
  std::size_t last = 0;
  const float* field = map_.distance().data();
  const double res = map_.resolution();
  const int n = generator_.stepCount(vx, vtheta);
  // The speed ramps between the current one and the sample's, so no step moves the
  // centre farther than this (the heading's cosine and sine keep unit length).
  const double step_length = std::max(std::fabs(current.v), std::fabs(vx)) *
                             (generator_.config().sim_time / n) * (1.0 + 1e-9);
  const double inv_step = step_length > 0.0 ? 1.0 / step_length : 0.0;
  int step = 0;
  int unchecked = 0;
  ObstacleCritic::ClearOutline last_clear;
  const CellLocator locate(map_, zone_.inv_resolution);
  // How far any checked pose's centre can move and stay in the clear zone: a cell shift
  // along an axis is at most the move in cells plus one, and no pose of the rollout is
  // farther than n * step_length from the start (whose cell the first step checks).
  double zone_room = 0.0;
  int sx, sy;
  if (locate.toCell(start.x, start.y, sx, sy)) {
    const int zone_cells =
        std::min({sx - zone_.lo, sy - zone_.lo, zone_.hi_x - sx, zone_.hi_y - sy});
    zone_room = (zone_cells - 2) * res - n * step_length;
  }
  r.steps = generator_.rollout(
      start, start_cos_, start_sin_, current, vx, vtheta, [&](const Pose2D& p, double c, double s) {
        ++step;
        if (unchecked > 0) {
          --unchecked;
          return true;
        }
        r.end = p;
        int cx, cy;
        if (!locate.toCell(p.x, p.y, cx, cy)) return legal = false;
        const std::size_t cell = map_.index(cx, cy);
        const float d = field[cell];
        if (d <= 0.0f || path_.at(cell) == DistanceGrid::kUnreachable ||
            goal_.at(cell) == DistanceGrid::kUnreachable) {
          return legal = false;
        }
        if (!critic_.legal(map_, zone_, locate, p, c, s, cx, cy, d, probed, last_clear, &memo_))
          return legal = false;
        // The first step is always checked; a map without obstacles has infinite distances.
        if (d < closest || step == 1) {
          closest = d;
          r.closest = p;
          r.closest_c = c;
          r.closest_s = s;
        }
        last = cell;
        const double free = std::min(d - free_margin_, zone_room);
        // The last step is always checked: its cell gives the grid distances.
        if (free > 0.0) {
          const double room = step_length > 0.0 ? free * inv_step : n;
          unchecked = static_cast<int>(std::min(room, static_cast<double>(n - 1 - step)));
        }
        return true;
      });
  r.legal = legal;
  if (legal) {
    r.last = mapGridScore(path_, goal_, last, unit_);
    r.probed = std::min(probed, closest);
  }
  return r;
}

}  // namespace appld::dwa
