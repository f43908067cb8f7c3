#include "appld/dwb/goal_checker.hpp"

#include <cmath>

#include "appld/dwb/rotate_to_goal_critic.hpp"

namespace appld::dwb {

bool SimpleGoalChecker::reached(const Pose2D& pose, const Pose2D& goal,
                                const std::vector<Point2>& segment) {
  if (pathLength(segment) > path_length_) return false;
  if (check_xy_) {
    const double dx = pose.x - goal.x, dy = pose.y - goal.y;
    if (dx * dx + dy * dy > xy_ * xy_) return false;
    if (stateful_) check_xy_ = false;
  }
  return std::fabs(normalizeAngle(goal.theta - pose.theta)) <= yaw_;
}

namespace {

// geometry_utils::first_after_integrated_distance: the first index whose path length
// from `begin` exceeds `distance`, or `end`.
std::size_t firstAfter(const std::vector<Point2>& path, std::size_t begin, std::size_t end,
                       double distance) {
  double d = 0.0;
  for (std::size_t i = begin; i + 1 < end; ++i) {
    d += std::hypot(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y);
    if (d > distance) return i + 1;
  }
  return end;
}

}  // namespace

std::vector<Point2> planSegment(const std::vector<Point2>& path, const Pose2D& pose,
                                double search_distance, double prune_distance) {
  if (path.empty()) return {};
  const std::size_t bound = firstAfter(path, 0, path.size(), search_distance);
  std::size_t closest = 0;
  double best = std::hypot(path[0].x - pose.x, path[0].y - pose.y);
  for (std::size_t i = 1; i < bound; ++i) {
    const double d = std::hypot(path[i].x - pose.x, path[i].y - pose.y);
    if (d <= best) {
      best = d;
      closest = i;
    }
  }
  // Two points at least, so that the end of the path keeps a direction.
  if (path.size() > 1 && closest == path.size() - 1) --closest;
  const std::size_t end = firstAfter(path, closest, path.size(), prune_distance);
  return {path.begin() + static_cast<std::ptrdiff_t>(closest),
          path.begin() + static_cast<std::ptrdiff_t>(end)};
}

}  // namespace appld::dwb
