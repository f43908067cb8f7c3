#include "appld/global_planner.hpp"

#include <cmath>
#include <limits>
#include <queue>

namespace appld {

namespace {

// Nearest cell (by BFS over the grid) that is not blocked, within max_cells steps.
bool snapToFree(const Costmap& map, const std::vector<std::uint8_t>& blocked, int& cx, int& cy,
                int max_cells) {
  if (!blocked[map.index(cx, cy)]) return true;
  std::vector<int> seen(blocked.size(), -1);
  std::queue<std::pair<int, int>> q;
  q.push({cx, cy});
  seen[map.index(cx, cy)] = 0;
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  while (!q.empty()) {
    auto [x, y] = q.front();
    q.pop();
    const int d = seen[map.index(x, y)];
    if (!blocked[map.index(x, y)]) {
      cx = x;
      cy = y;
      return true;
    }
    if (d >= max_cells) continue;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (!map.inBounds(nx, ny) || seen[map.index(nx, ny)] >= 0) continue;
      seen[map.index(nx, ny)] = d + 1;
      q.push({nx, ny});
    }
  }
  return false;
}

}  // namespace

NavigationFunction::NavigationFunction(const Costmap& map, const Point2& goal,
                                       const GlobalPlannerConfig& config)
    : map_(&map), config_(config), goal_(goal) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y))
    throw Error("global planner: goal is not finite");
  int gx, gy;
  if (!map.worldToCell(goal.x, goal.y, gx, gy))
    throw Error("global planner: goal lies outside the map");

  const InflationModel inflation(config.inflation, map.resolution());
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  blocked_.resize(n);
  std::vector<float> cell_cost(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = map.distance()[i];
    blocked_[i] = d <= config.inflation.inscribed_radius + kDistanceTolerance;
    cell_cost[i] = static_cast<float>(config.neutral_cost + config.cost_factor * inflation.cost(d));
  }
  const int snap = static_cast<int>(std::ceil(config.snap_radius / map.resolution()));
  if (!snapToFree(map, blocked_, gx, gy, snap))
    throw Error("global planner: the goal is inside an obstacle");

  const float inf = std::numeric_limits<float>::infinity();
  potential_.assign(n, inf);
  next_.assign(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  goal_index_ = static_cast<int>(map.index(gx, gy));
  potential_[goal_index_] = 0.0f;
  open.push({0.0f, goal_index_});
  const int w = map.width();
  const int ddx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int ddy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float diag = static_cast<float>(M_SQRT2);
  const float step[8] = {1, 1, 1, 1, diag, diag, diag, diag};
  while (!open.empty()) {
    auto [d, i] = open.top();
    open.pop();
    if (d > potential_[i]) continue;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + ddx[k], ny = y + ddy[k];
      if (!map.inBounds(nx, ny)) continue;
      const int j = static_cast<int>(map.index(nx, ny));
      if (blocked_[j]) continue;
      // Diagonal moves may not cut the corner of a blocked cell.
      if (k >= 4 && (blocked_[map.index(nx, y)] || blocked_[map.index(x, ny)])) continue;
      const float nd = d + step[k] * 0.5f * (cell_cost[i] + cell_cost[j]);
      if (nd < potential_[j]) {
        potential_[j] = nd;
        next_[j] = i;
        open.push({nd, j});
      }
    }
  }
}

std::vector<Point2> NavigationFunction::pathFrom(const Point2& start) const {
  if (!std::isfinite(start.x) || !std::isfinite(start.y))
    throw Error("global planner: start is not finite");
  const Costmap& map = *map_;
  int sx, sy;
  if (!map.worldToCell(start.x, start.y, sx, sy))
    throw Error("global planner: start lies outside the map");
  const int snap = static_cast<int>(std::ceil(config_.snap_radius / map.resolution()));
  if (!snapToFree(map, blocked_, sx, sy, snap))
    throw Error("global planner: the robot is inside an obstacle");
  int i = static_cast<int>(map.index(sx, sy));
  if (!std::isfinite(potential_[i])) throw Error("global planner: the goal is unreachable");
  std::vector<Point2> path{start};
  const int w = map.width();
  for (; i != goal_index_; i = next_[i]) path.push_back(map.cellCenter(i % w, i / w));
  path.push_back(goal_);
  return path;
}

GlobalPlannerConfig globalPlannerFor(double inscribed_radius) {
  constexpr double kClearance = 0.25;
  GlobalPlannerConfig c;
  c.inflation.inscribed_radius = inscribed_radius;
  c.inflation.inflation_radius = inscribed_radius + kClearance;
  return c;
}

bool prunePlan(const Pose2D& robot, std::vector<Point2>& plan) {
  std::size_t keep = 0;
  while (keep < plan.size()) {
    const double dx = robot.x - plan[keep].x, dy = robot.y - plan[keep].y;
    if (dx * dx + dy * dy < 1.0) break;
    ++keep;
  }
  plan.erase(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(keep));
  return keep > 0;
}

std::vector<Point2> planGlobalPath(const Costmap& map, const Point2& start, const Point2& goal,
                                   const GlobalPlannerConfig& config) {
  return NavigationFunction(map, goal, config).pathFrom(start);
}

}  // namespace appld
