#include "appld/dwb/map_grid_critic.hpp"

#include <cmath>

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
  unreachable_ = static_cast<double>(n) + 1.0;
  values_.assign(n, unreachable_);
  queue_.clear();
}

void MapGridCritic::addSeed(int cx, int cy) {
  const std::size_t i = map_->index(cx, cy);
  // CostmapQueue enqueues a cell once; a repeated plan cell is no second seed.
  if (values_[i] == 0.0) return;
  values_[i] = 0.0;
  queue_.push_back(static_cast<int>(i));
}

void MapGridCritic::propagate() {
  const int w = map_->width(), h = map_->height();
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int i = queue_[head];
    const int x = i % w, y = i / w;
    const double next = values_[i] + 1.0;
    const int nb[4] = {x > 0 ? i - 1 : -1, y > 0 ? i - w : -1, x < w - 1 ? i + 1 : -1,
                       y < h - 1 ? i + w : -1};
    for (int j : nb) {
      if (j >= 0 && values_[j] == unreachable_) {
        values_[j] = next;
        queue_.push_back(j);
      }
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
