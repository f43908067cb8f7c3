#include "appld/path_distance_map.hpp"

#include <cmath>

#include "appld/inflation.hpp"

namespace appld {

namespace {

// 4-connected breadth-first distances from the seeded cells; blocked cells stay
// unreachable.
void bfs(const Costmap& map, const std::vector<std::uint8_t>& blocked, std::vector<int>& queue,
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
      if (j < 0 || blocked[j] || dist[j] != PathDistanceMaps::kUnreachable) continue;
      dist[j] = nd;
      queue.push_back(j);
    }
  }
}

}  // namespace

PathDistanceMaps computePathDistanceMaps(const Costmap& map, const std::vector<Point2>& path,
                                         double inscribed_radius) {
  PathDistanceMaps out;
  out.width = map.width();
  out.height = map.height();
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  out.path_dist.assign(n, PathDistanceMaps::kUnreachable);
  out.goal_dist.assign(n, PathDistanceMaps::kUnreachable);
  std::vector<std::uint8_t> blocked(n);
  for (std::size_t i = 0; i < n; ++i) blocked[i] = pathMapBlocked(map, i, inscribed_radius);

  // Walk the path at sub-cell spacing (MapGrid adjusts the plan's resolution the same
  // way) and seed the unblocked cells of its first stretch inside the window; the
  // local goal is the last of them.
  std::vector<int> seeds;
  int last_cell = -1;
  int goal_cell = -1;  // the last seeded (unblocked) path cell
  bool started = false;
  const double spacing = 0.5 * map.resolution();
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Point2 a = path[k];
    const Point2 b = k + 1 < path.size() ? path[k + 1] : path[k];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    const int upto = k + 1 < path.size() ? pieces : 1;
    bool left_window = false;
    for (int s = 0; s < upto; ++s) {
      const double t = static_cast<double>(s) / pieces;
      const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
      int cx, cy;
      if (!map.worldToCell(x, y, cx, cy)) {
        if (started) {
          left_window = true;
          break;
        }
        continue;
      }
      started = true;
      const int i = static_cast<int>(map.index(cx, cy));
      if (i == last_cell) continue;
      last_cell = i;
      if (blocked[i] || out.path_dist[i] == 0) continue;
      out.path_dist[i] = 0;
      out.local_goal = {x, y};
      goal_cell = i;
      seeds.push_back(i);
    }
    if (left_window) break;
  }
  if (goal_cell < 0) return out;
  out.has_path = true;
  bfs(map, blocked, seeds, out.path_dist);
  std::vector<int> goal_queue{goal_cell};
  out.goal_dist[goal_cell] = 0;
  bfs(map, blocked, goal_queue, out.goal_dist);
  return out;
}

}  // namespace appld
