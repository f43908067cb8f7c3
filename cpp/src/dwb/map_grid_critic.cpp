#include "appld/dwb/map_grid_critic.hpp"

#include <cmath>
#include <cstddef>

namespace appld::dwb {

std::vector<Point2> adjustPlanResolution(const std::vector<Point2>& plan, double resolution) {
  std::vector<Point2> out;
  if (plan.empty()) return out;
  out.push_back(plan[0]);
  const double min_sq = resolution * resolution * 4.0;
  Point2 last = plan[0];
  for (std::size_t i = 1; i < plan.size(); ++i) {
    const Point2& p = plan[i];
    const double sq = (p.x - last.x) * (p.x - last.x) + (p.y - last.y) * (p.y - last.y);
    if (sq > min_sq) {
      // DWB's count: (gap - two cells) / resolution - 1 intervals, of which all but the
      // last get a point; a gap just over two cells gets none.
      const int steps = static_cast<int>((std::sqrt(sq) - std::sqrt(min_sq)) / resolution) - 1;
      for (int j = 1; j < steps; ++j) {
        out.push_back({last.x + j * (p.x - last.x) / steps, last.y + j * (p.y - last.y) / steps});
      }
    }
    out.push_back(p);
    last = p;
  }
  return out;
}

void MapGridCritic::clear(const Costmap& map) {
  map_ = &map;
  resolution_ = map.resolution();
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  unreachable_ = static_cast<std::int32_t>(n) + 1;
  values_.assign(n, unreachable_);
}

void MapGridCritic::addSeed(int cx, int cy) { values_[map_->index(cx, cy)] = 0; }

void MapGridCritic::propagate() {
  // The smallest Manhattan distance to a seed on an open rectangle is what a forward and
  // a backward sweep of the two-neighbour chamfer give (exact for the L1 metric); it
  // equals DWB's queue order without a queue. Every real distance is below the
  // unreachable value, so unseeded maps keep it.
  const int w = map_->width(), h = map_->height();
  std::int32_t* d = values_.data();
  for (int y = 0; y < h; ++y) {
    std::int32_t* row = d + static_cast<std::ptrdiff_t>(y) * w;
    const std::int32_t* up = y > 0 ? row - w : nullptr;
    for (int x = 0; x < w; ++x) {
      std::int32_t v = row[x];
      if (x > 0 && row[x - 1] + 1 < v) v = row[x - 1] + 1;
      if (up != nullptr && up[x] + 1 < v) v = up[x] + 1;
      row[x] = v;
    }
  }
  for (int y = h - 1; y >= 0; --y) {
    std::int32_t* row = d + static_cast<std::ptrdiff_t>(y) * w;
    const std::int32_t* down = y + 1 < h ? row + w : nullptr;
    for (int x = w - 1; x >= 0; --x) {
      std::int32_t v = row[x];
      if (x + 1 < w && row[x + 1] + 1 < v) v = row[x + 1] + 1;
      if (down != nullptr && down[x] + 1 < v) v = down[x] + 1;
      row[x] = v;
    }
  }
}

bool MapGridCritic::score(const Trajectory& traj, double& out) const {
  if (traj.poses.empty()) return false;
  // Without stop_on_failure, aggregation "last" looks at the last pose only.
  const std::size_t first = stop_on_failure_ ? 0 : traj.poses.size() - 1;
  double value = 0.0;
  for (std::size_t k = first; k < traj.poses.size(); ++k) {
    const Pose2D p = scoredPose(traj.poses[k]);
    int cx, cy;
    if (!map_->worldToCell(p.x, p.y, cx, cy)) return false;
    value = values_[map_->index(cx, cy)];
    if (stop_on_failure_ && value == unreachable_) return false;
  }
  out = value;
  return true;
}

}  // namespace appld::dwb
