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

std::vector<Point2> planGlobalPath(const Costmap& map, const Point2& start, const Point2& goal,
                                   const GlobalPlannerConfig& config) {
  if (!std::isfinite(start.x) || !std::isfinite(start.y)) throw Error("global planner: start is not finite");
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y)) throw Error("global planner: goal is not finite");
  int sx, sy, gx, gy;
  if (!map.worldToCell(start.x, start.y, sx, sy)) throw Error("global planner: start lies outside the map");
  if (!map.worldToCell(goal.x, goal.y, gx, gy)) throw Error("global planner: goal lies outside the map");

  const InflationModel inflation(config.inflation, map.resolution());
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  std::vector<std::uint8_t> blocked(n);
  std::vector<float> cell_cost(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t c = inflation.cost(map.distance()[i]);
    blocked[i] = c >= kInscribedCost;
    cell_cost[i] = static_cast<float>(config.neutral_cost + config.cost_factor * c);
  }
  const int snap = static_cast<int>(std::ceil(config.snap_radius / map.resolution()));
  if (!snapToFree(map, blocked, sx, sy, snap)) throw Error("global planner: the robot is inside an obstacle");
  if (!snapToFree(map, blocked, gx, gy, snap)) throw Error("global planner: the goal is inside an obstacle");

  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> dist(n, inf);
  std::vector<int> parent(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int start_i = static_cast<int>(map.index(sx, sy));
  const int goal_i = static_cast<int>(map.index(gx, gy));
  dist[start_i] = 0.0f;
  open.push({0.0f, start_i});
  const int w = map.width();
  const int ddx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int ddy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float step[8] = {1, 1, 1, 1, static_cast<float>(M_SQRT2), static_cast<float>(M_SQRT2),
                         static_cast<float>(M_SQRT2), static_cast<float>(M_SQRT2)};
  while (!open.empty()) {
    auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    if (i == goal_i) break;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + ddx[k], ny = y + ddy[k];
      if (!map.inBounds(nx, ny)) continue;
      const int j = static_cast<int>(map.index(nx, ny));
      if (blocked[j]) continue;
      // Diagonal moves may not cut the corner of a blocked cell.
      if (k >= 4 && (blocked[map.index(nx, y)] || blocked[map.index(x, ny)])) continue;
      const float nd = d + step[k] * 0.5f * (cell_cost[i] + cell_cost[j]);
      if (nd < dist[j]) {
        dist[j] = nd;
        parent[j] = i;
        open.push({nd, j});
      }
    }
  }
  if (!std::isfinite(dist[goal_i])) throw Error("global planner: the goal is unreachable");

  std::vector<Point2> path;
  for (int i = goal_i; i >= 0; i = parent[i]) path.push_back(map.cellCenter(i % w, i / w));
  std::vector<Point2> forward(path.rbegin(), path.rend());
  forward.front() = start;
  forward.push_back(goal);
  return forward;
}

}  // namespace appld
