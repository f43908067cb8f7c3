#include "appld/global_planner.hpp"

#include <cmath>
#include <limits>
#include <queue>

namespace appld {

namespace {

// Nearest cell (by BFS over the grid) that is not blocked, within max_cells steps;
// every cell whose flag it reads is marked in `read` when given.
bool snapToFree(const Costmap& map, const std::vector<std::uint8_t>& blocked, int& cx, int& cy,
                int max_cells, std::vector<std::uint8_t>* read = nullptr) {
  if (read != nullptr) (*read)[map.index(cx, cy)] = 1;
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
    if (read != nullptr) (*read)[map.index(x, y)] = 1;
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

bool sameGeometry(const Costmap& a, const Costmap& b) {
  return a.width() == b.width() && a.height() == b.height() && a.resolution() == b.resolution() &&
         a.origin().x == b.origin().x && a.origin().y == b.origin().y;
}

}  // namespace

NavigationFunction::NavigationFunction(const Costmap& map, const Point2& goal,
                                       const GlobalPlannerConfig& config)
    : map_(&map), config_(config), goal_(goal) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y))
    throw Error("global planner: goal is not finite");
  price(map, blocked_, cell_cost_);
  start();
}

void NavigationFunction::price(const Costmap& map, std::vector<std::uint8_t>& blocked,
                               std::vector<float>& cell_cost) const {
  const InflationModel inflation(config_.inflation, map.resolution());
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  blocked.resize(n);
  cell_cost.resize(n);
  const float* distance = map.distance().data();
  for (std::size_t i = 0; i < n; ++i) {
    const double d = distance[i];
    blocked[i] = d <= config_.inflation.inscribed_radius + kDistanceTolerance;
    cell_cost[i] =
        static_cast<float>(config_.neutral_cost + config_.cost_factor * inflation.cost(d));
  }
}

void NavigationFunction::start() {
  const Costmap& map = *map_;
  // Cleared first: when the goal cannot be placed, nothing is reachable.
  const std::size_t n = blocked_.size();
  read_.assign(n, 0);
  settled_.assign(n, 0);
  potential_.assign(n, std::numeric_limits<float>::infinity());
  next_.assign(n, -1);
  open_ = {};
  int gx, gy;
  if (!map.worldToCell(goal_.x, goal_.y, gx, gy))
    throw Error("global planner: goal lies outside the map");
  const int snap = static_cast<int>(std::ceil(config_.snap_radius / map.resolution()));
  if (!snapToFree(map, blocked_, gx, gy, snap, &read_))
    throw Error("global planner: the goal is inside an obstacle");
  goal_index_ = static_cast<int>(map.index(gx, gy));
  potential_[goal_index_] = 0.0f;
  open_.push({0.0f, goal_index_});
}

void NavigationFunction::settle(int cell) {
  const Costmap& map = *map_;
  const int w = map.width();
  const int ddx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int ddy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float diag = static_cast<float>(M_SQRT2);
  const float step[8] = {1, 1, 1, 1, diag, diag, diag, diag};
  while (!settled_[cell] && !open_.empty()) {
    auto [d, i] = open_.top();
    open_.pop();
    if (d > potential_[i]) continue;
    settled_[i] = 1;
    read_[i] = 1;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + ddx[k], ny = y + ddy[k];
      if (!map.inBounds(nx, ny)) continue;
      const int j = static_cast<int>(map.index(nx, ny));
      // The corner cells of a diagonal move are this cell's straight neighbours, so
      // marking every neighbour covers all the search reads.
      read_[j] = 1;
      if (blocked_[j]) continue;
      // Diagonal moves may not cut the corner of a blocked cell.
      if (k >= 4 && (blocked_[map.index(nx, y)] || blocked_[map.index(x, ny)])) continue;
      const float nd = d + step[k] * 0.5f * (cell_cost_[i] + cell_cost_[j]);
      if (nd < potential_[j]) {
        potential_[j] = nd;
        next_[j] = i;
        open_.push({nd, j});
      }
    }
  }
}

bool NavigationFunction::update(const Costmap& map) {
  if (!sameGeometry(map, *map_))
    throw Error("global planner: update() needs a costmap of the same geometry");
  std::vector<std::uint8_t> blocked;
  std::vector<float> cell_cost;
  price(map, blocked, cell_cost);
  bool same = true;
  for (std::size_t i = 0; i < blocked.size() && same; ++i) {
    if (read_[i] && (blocked[i] != blocked_[i] || (!blocked[i] && cell_cost[i] != cell_cost_[i])))
      same = false;
  }
  map_ = &map;
  blocked_.swap(blocked);
  cell_cost_.swap(cell_cost);
  if (!same) start();
  return same;
}

std::vector<Point2> NavigationFunction::pathFrom(const Point2& start) {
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
  settle(i);
  if (!settled_[i]) throw Error("global planner: the goal is unreachable");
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
