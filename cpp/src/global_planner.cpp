#include "appld/global_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <queue>

namespace appld {

namespace {

// Nearest cell (by BFS over the grid) that is not blocked, within max_cells steps;
// every cell whose flag it reads gets -1 in `read_at` when given.
bool snapToFree(const Costmap& map, const std::vector<std::uint8_t>& blocked, int& cx, int& cy,
                int max_cells, std::vector<int>* read_at = nullptr) {
  if (read_at != nullptr) (*read_at)[map.index(cx, cy)] = -1;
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
    if (read_at != nullptr) (*read_at)[map.index(x, y)] = -1;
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

// The 8 moves: straight ones first, then diagonals, which may not cut the corner of a
// blocked cell.
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
const float kStep[8] = {1,
                        1,
                        1,
                        1,
                        static_cast<float>(M_SQRT2),
                        static_cast<float>(M_SQRT2),
                        static_cast<float>(M_SQRT2),
                        static_cast<float>(M_SQRT2)};

// The potential a move k from cell i (at potential d) gives cell j, or +inf when the
// move is not allowed (j blocked, or a diagonal cutting a blocked corner); (x, y) is
// i's cell and j = i moved by k. Settling and rolling back relax through this one
// expression, so both compute the same floats.
inline float relaxed(const Costmap& map, const std::vector<std::uint8_t>& blocked,
                     const std::vector<float>& cost, float d, int i, int x, int y, int j, int k) {
  if (blocked[j]) return std::numeric_limits<float>::infinity();
  if (k >= 4 && (blocked[map.index(x + kDx[k], y)] || blocked[map.index(x, y + kDy[k])]))
    return std::numeric_limits<float>::infinity();
  return d + kStep[k] * 0.5f * (cost[i] + cost[j]);
}

// navfn's view of a cell at distance d from the nearest obstacle.
void price(const GlobalPlannerConfig& config, const InflationModel& inflation, double d,
           std::uint8_t& blocked, float& cost) {
  blocked = d <= config.inflation.inscribed_radius + kDistanceTolerance;
  cost = static_cast<float>(config.neutral_cost + config.cost_factor * inflation.cost(d));
}

// A queue entry: (potential, cell) as one integer that orders like the pair, since the
// bit patterns of non-negative floats order like their values.
std::uint64_t queued(float potential, int cell) {
  std::uint32_t bits;
  std::memcpy(&bits, &potential, sizeof bits);
  return static_cast<std::uint64_t>(bits) << 32 | static_cast<std::uint32_t>(cell);
}
float queuedPotential(std::uint64_t e) {
  const auto bits = static_cast<std::uint32_t>(e >> 32);
  float potential;
  std::memcpy(&potential, &bits, sizeof potential);
  return potential;
}
int queuedCell(std::uint64_t e) { return static_cast<int>(e & 0xFFFFFFFFu); }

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
  const InflationModel inflation(config_.inflation, map.resolution());
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  blocked_.resize(n);
  cell_cost_.resize(n);
  const float* distance = map.distance().data();
  for (std::size_t i = 0; i < n; ++i)
    price(config_, inflation, distance[i], blocked_[i], cell_cost_[i]);
  start();
}

void NavigationFunction::start() {
  const Costmap& map = *map_;
  // Cleared first: when the goal cannot be placed, nothing is reachable.
  const std::size_t n = blocked_.size();
  popped_at_.assign(n, kNever);
  read_at_.assign(n, kNever);
  order_.clear();
  potential_.assign(n, std::numeric_limits<float>::infinity());
  next_.assign(n, -1);
  open_.clear();
  int gx, gy;
  if (!map.worldToCell(goal_.x, goal_.y, gx, gy))
    throw Error("global planner: goal lies outside the map");
  const int snap = static_cast<int>(std::ceil(config_.snap_radius / map.resolution()));
  if (!snapToFree(map, blocked_, gx, gy, snap, &read_at_))
    throw Error("global planner: the goal is inside an obstacle");
  goal_index_ = static_cast<int>(map.index(gx, gy));
  potential_[goal_index_] = 0.0f;
  open_.push_back(queued(0.0f, goal_index_));
}

void NavigationFunction::settle(int cell) {
  const Costmap& map = *map_;
  const int w = map.width();
  const std::greater<std::uint64_t> later;
  while (popped_at_[cell] == kNever && !open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), later);
    const float d = queuedPotential(open_.back());
    const int i = queuedCell(open_.back());
    open_.pop_back();
    if (d > potential_[i]) continue;
    const int pop = static_cast<int>(order_.size());
    order_.push_back(i);
    popped_at_[i] = pop;
    read_at_[i] = std::min(read_at_[i], pop);
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!map.inBounds(nx, ny)) continue;
      const int j = static_cast<int>(map.index(nx, ny));
      // The corner cells of a diagonal move are this cell's straight neighbours, so
      // marking every neighbour covers all the search reads.
      read_at_[j] = std::min(read_at_[j], pop);
      const float nd = relaxed(map, blocked_, cell_cost_, d, i, x, y, j, k);
      if (nd < potential_[j]) {
        potential_[j] = nd;
        next_[j] = i;
        open_.push_back(queued(nd, j));
        std::push_heap(open_.begin(), open_.end(), later);
      }
    }
  }
}

void NavigationFunction::rollBack(int keep) {
  const Costmap& map = *map_;
  const int w = map.width();
  if (stamp_.size() != potential_.size()) stamp_.assign(potential_.size(), 0);
  if (++stamp_value_ == std::numeric_limits<int>::max()) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
  const int mark = stamp_value_;
  // Cells the undone pops settled or relaxed (each once): forgotten, then re-relaxed
  // from their kept neighbours in pop order (each kept pop relaxed them with the values
  // it read, which are unchanged), which leaves potentials and parents as after pop
  // keep - 1.
  std::vector<int> touched;
  for (std::size_t p = static_cast<std::size_t>(keep); p < order_.size(); ++p) {
    const int i = order_[p];
    popped_at_[i] = kNever;
    const int x = i % w, y = i / w;
    if (stamp_[i] != mark) {
      stamp_[i] = mark;
      touched.push_back(i);
    }
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!map.inBounds(nx, ny)) continue;
      const int j = static_cast<int>(map.index(nx, ny));
      if (stamp_[j] != mark) {
        stamp_[j] = mark;
        touched.push_back(j);
      }
    }
  }
  order_.resize(static_cast<std::size_t>(keep));
  for (const int j : touched) {
    if (read_at_[j] >= keep) read_at_[j] = kNever;
    if (popped_at_[j] != kNever) continue;
    potential_[j] = std::numeric_limits<float>::infinity();
    next_[j] = -1;
  }
  std::pair<int, int> from[8];  // (pop, move) of j's kept neighbours
  for (const int j : touched) {
    if (popped_at_[j] != kNever) continue;
    const int jx = j % w, jy = j / w;
    int count = 0;
    for (int k = 0; k < 8; ++k) {
      const int ix = jx - kDx[k], iy = jy - kDy[k];
      if (!map.inBounds(ix, iy)) continue;
      const int i = static_cast<int>(map.index(ix, iy));
      if (popped_at_[i] != kNever) from[count++] = {popped_at_[i], k};
    }
    std::sort(from, from + count);
    for (int c = 0; c < count; ++c) {
      const int k = from[c].second;
      const int ix = jx - kDx[k], iy = jy - kDy[k];
      const int i = static_cast<int>(map.index(ix, iy));
      const float nd = relaxed(map, blocked_, cell_cost_, potential_[i], i, ix, iy, j, k);
      if (nd < potential_[j]) {
        potential_[j] = nd;
        next_[j] = i;
      }
    }
  }
  // One live entry per reached, unsettled cell, as the undone search's queue held
  // besides stale ones: the untouched cells' own, and the touched cells' anew.
  std::size_t live = 0;
  for (const std::uint64_t e : open_) {
    const int j = queuedCell(e);
    if (stamp_[j] != mark && popped_at_[j] == kNever && queuedPotential(e) == potential_[j])
      open_[live++] = e;
  }
  open_.resize(live);
  for (const int j : touched) {
    if (popped_at_[j] == kNever && std::isfinite(potential_[j]))
      open_.push_back(queued(potential_[j], j));
  }
  std::make_heap(open_.begin(), open_.end(), std::greater<std::uint64_t>());
}

std::size_t NavigationFunction::update(const Costmap& map) {
  if (!sameGeometry(map, *map_))
    throw Error("global planner: update() needs a costmap of the same geometry");
  // A cell keeps its flag and cost where its distance is the same: only the others
  // are priced again.
  const InflationModel inflation(config_.inflation, map.resolution());
  const float* now = map.distance().data();
  const float* before = map_->distance().data();
  int first = kNever;  // the first pop that read a changed cell
  for (std::size_t i = 0; i < blocked_.size(); ++i) {
    if (now[i] == before[i]) continue;
    std::uint8_t blocked;
    float cost;
    price(config_, inflation, now[i], blocked, cost);
    if (read_at_[i] < first && (blocked != blocked_[i] || (!blocked && cost != cell_cost_[i])))
      first = read_at_[i];
    blocked_[i] = blocked;
    cell_cost_[i] = cost;
  }
  map_ = &map;
  if (first <= 0) {
    start();
    return 0;
  }
  if (first < static_cast<int>(order_.size())) rollBack(first);
  return order_.size();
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
  if (popped_at_[i] == kNever) throw Error("global planner: the goal is unreachable");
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
