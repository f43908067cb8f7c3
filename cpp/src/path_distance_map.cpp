#include "appld/path_distance_map.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace appld {

MapGridBlocking::MapGridBlocking(const InflationModel& inflation)
    : inv_resolution_(1.0 / inflation.resolution()), max_squared_cells_(0.0) {
  // InflationModel prices a cell by its squared cell distance n; the blocked ones form a
  // prefix of n = 1, 2, ... (cost falls with distance), ending at the first n below 253.
  const double limit = static_cast<double>(inflation.cellRadius()) * inflation.cellRadius();
  for (double n = 1.0; n <= limit; n += 1.0) {
    if (inflation.cost(std::sqrt(n) * inflation.resolution()) < kInscribedCost) break;
    max_squared_cells_ = n;
  }
}

std::vector<Point2> adjustPlanResolution(const std::vector<Point2>& path, PlanSpan span,
                                         double resolution) {
  std::vector<Point2> out;
  if (path.empty() || span.first > span.last || span.last >= path.size()) return out;
  const double min_sq = resolution * resolution;
  Point2 last = path[span.first];
  out.push_back(last);
  for (std::size_t i = span.first + 1; i <= span.last; ++i) {
    const Point2 p = path[i];
    const double sq = (p.x - last.x) * (p.x - last.x) + (p.y - last.y) * (p.y - last.y);
    if (sq > min_sq) {
      const int steps = static_cast<int>(std::ceil(std::sqrt(sq) / resolution));
      const double dx = (p.x - last.x) / steps, dy = (p.y - last.y) / steps;
      for (int j = 1; j < steps; ++j) out.push_back({last.x + j * dx, last.y + j * dy});
    }
    out.push_back(p);
    last = p;
  }
  return out;
}

namespace {

// computeTargetDistance: 4-connected breadth-first distances from the queued cells; a
// blocked cell is never entered (unless flagged within_robot).
void bfs(const Costmap& map, const MapGridBlocking& blocking,
         const std::vector<std::uint8_t>* within_robot, std::vector<int>& queue,
         std::vector<std::uint16_t>& dist) {
  const int w = map.width(), h = map.height();
  std::size_t head = 0;
  while (head < queue.size()) {
    const int i = queue[head++];
    const int x = i % w, y = i / w;
    const std::uint16_t nd = static_cast<std::uint16_t>(dist[i] + 1);
    const int nb[4] = {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1, y > 0 ? i - w : -1,
                       y + 1 < h ? i + w : -1};
    for (int j : nb) {
      if (j < 0 || dist[j] != DistanceGrid::kUnreachable) continue;
      const auto cell = static_cast<std::size_t>(j);
      if ((within_robot == nullptr || !(*within_robot)[cell]) && blocking.blocked(map, cell))
        continue;
      dist[j] = nd;
      queue.push_back(j);
    }
  }
}

// The cells of the adjusted plan's first stretch inside the map, in plan order.
std::vector<int> planCells(const Costmap& map, const std::vector<Point2>& plan) {
  std::vector<int> cells;
  for (const Point2& p : plan) {
    int cx, cy;
    if (map.worldToCell(p.x, p.y, cx, cy)) {
      cells.push_back(static_cast<int>(map.index(cx, cy)));
    } else if (!cells.empty()) {
      break;
    }
  }
  return cells;
}

void resetGrid(const Costmap& map, DistanceGrid& out) {
  out.dist.assign(static_cast<std::size_t>(map.width()) * map.height(), DistanceGrid::kUnreachable);
  out.seeded = false;
  out.goal_cell = -1;
}

}  // namespace

void computePathGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                     const MapGridBlocking& blocking, const std::vector<std::uint8_t>* within_robot,
                     DistanceGrid& out) {
  resetGrid(map, out);
  std::vector<int> queue;
  for (int i : planCells(map, adjusted_plan)) {
    if (out.dist[i] == 0) continue;
    out.dist[i] = 0;
    queue.push_back(i);
  }
  if (queue.empty()) return;
  out.seeded = true;
  bfs(map, blocking, within_robot, queue, out.dist);
}

void openPathGrid(const Costmap& map, const MapGridBlocking& blocking,
                  const std::vector<std::uint8_t>& within_robot,
                  const std::vector<std::size_t>& opened, const DistanceGrid& base,
                  DistanceGrid& out) {
  out.dist = base.dist;
  out.seeded = base.seeded;
  out.goal_cell = base.goal_cell;
  if (!base.seeded) return;
  const int w = map.width(), h = map.height();
  auto passable = [&](int j) {
    const auto cell = static_cast<std::size_t>(j);
    return within_robot[cell] || !blocking.blocked(map, cell);
  };
  auto neighbours = [&](int i, int(&nb)[4]) {
    const int x = i % w, y = i / w;
    nb[0] = x > 0 ? i - 1 : -1;
    nb[1] = x + 1 < w ? i + 1 : -1;
    nb[2] = y > 0 ? i - w : -1;
    nb[3] = y + 1 < h ? i + w : -1;
  };
  // Each opened cell's distance through the cells the base search reached (opened cells
  // are mutually relaxed below), sorted; then a breadth-first pass that always takes the
  // smaller of the sorted list's and its own queue's heads, so cells leave in order of
  // distance and each keeps the first (smallest) value it gets.
  std::vector<std::pair<std::uint16_t, int>> starts;
  for (std::size_t c : opened) {
    const int i = static_cast<int>(c);
    if (out.dist[i] != DistanceGrid::kUnreachable) continue;
    int nb[4];
    neighbours(i, nb);
    std::uint32_t best = DistanceGrid::kUnreachable;
    for (int j : nb) {
      if (j >= 0 && base.dist[j] != DistanceGrid::kUnreachable)
        best = std::min<std::uint32_t>(best, base.dist[j] + 1u);
    }
    if (best != DistanceGrid::kUnreachable) starts.push_back({static_cast<std::uint16_t>(best), i});
  }
  std::sort(starts.begin(), starts.end());
  std::vector<int> queue;
  std::size_t head = 0, next_start = 0;
  while (head < queue.size() || next_start < starts.size()) {
    int i;
    if (next_start < starts.size() &&
        (head == queue.size() || starts[next_start].first <= out.dist[queue[head]])) {
      const auto [d, cell] = starts[next_start++];
      if (d >= out.dist[cell]) continue;
      out.dist[cell] = d;
      i = cell;
    } else {
      i = queue[head++];
    }
    int nb[4];
    neighbours(i, nb);
    const std::uint16_t nd = static_cast<std::uint16_t>(out.dist[i] + 1);
    for (int j : nb) {
      if (j < 0 || nd >= out.dist[j] || !passable(j)) continue;
      out.dist[j] = nd;
      queue.push_back(j);
    }
  }
}

void computeGoalGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                     const MapGridBlocking& blocking, DistanceGrid& out) {
  resetGrid(map, out);
  const std::vector<int> cells = planCells(map, adjusted_plan);
  if (cells.empty()) return;
  out.seeded = true;
  out.goal_cell = cells.back();
  out.dist[out.goal_cell] = 0;
  std::vector<int> queue{out.goal_cell};
  bfs(map, blocking, nullptr, queue, out.dist);
}

const MapGrids& MapGridCache::get(const Costmap& map, const std::vector<Point2>& path,
                                  const MapGridBlocking& blocking, PlanSpan span) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_) {
    if (e.key == blocking.key() && e.span == span) return *e.grids;
  }
  auto grids = std::make_unique<MapGrids>();
  const std::vector<Point2> plan = adjustPlanResolution(path, span, map.resolution());
  computePathGrid(map, plan, blocking, nullptr, grids->path);
  computeGoalGrid(map, plan, blocking, grids->goal);
  entries_.push_back({blocking.key(), span, std::move(grids)});
  return *entries_.back().grids;
}

std::size_t MapGridCache::memoryBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t bytes = 0;
  for (const Entry& e : entries_)
    bytes += (e.grids->path.dist.size() + e.grids->goal.dist.size()) * sizeof(std::uint16_t);
  return bytes;
}

}  // namespace appld
