// The global planner's Dijkstra written the straightforward way (a queue of
// (potential, cell) pairs, a neighbour table, every cell priced through
// InflationModel::cost), as NavigationFunction first computed it: the reference its
// faster search must match exactly. Used by the tests and bench_global_planner only.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/global_planner.hpp"
#include "appld/inflation.hpp"

namespace appld_reference {

struct Navigation {
  std::vector<int> next;  // toward the goal; -1 at the goal and where unreachable
  std::vector<float> potential;
};

// The goal cell must be free (the caller snaps it as NavigationFunction does).
inline Navigation navigation(const appld::Costmap& map, int goal_index,
                             const appld::GlobalPlannerConfig& config) {
  const appld::InflationModel inflation(config.inflation, map.resolution());
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  std::vector<std::uint8_t> blocked(n);
  std::vector<float> cell_cost(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = map.distance()[i];
    blocked[i] = d <= config.inflation.inscribed_radius + appld::kDistanceTolerance;
    cell_cost[i] = static_cast<float>(config.neutral_cost + config.cost_factor * inflation.cost(d));
  }
  Navigation out;
  out.potential.assign(n, std::numeric_limits<float>::infinity());
  out.next.assign(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  out.potential[goal_index] = 0.0f;
  open.push({0.0f, goal_index});
  const int w = map.width();
  const int ddx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int ddy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float diag = static_cast<float>(M_SQRT2);
  const float step[8] = {1, 1, 1, 1, diag, diag, diag, diag};
  while (!open.empty()) {
    auto [d, i] = open.top();
    open.pop();
    if (d > out.potential[i]) continue;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + ddx[k], ny = y + ddy[k];
      if (!map.inBounds(nx, ny)) continue;
      const int j = static_cast<int>(map.index(nx, ny));
      if (blocked[j]) continue;
      if (k >= 4 && (blocked[map.index(nx, y)] || blocked[map.index(x, ny)])) continue;
      const float nd = d + step[k] * 0.5f * (cell_cost[i] + cell_cost[j]);
      if (nd < out.potential[j]) {
        out.potential[j] = nd;
        out.next[j] = i;
        open.push({nd, j});
      }
    }
  }
  return out;
}

}  // namespace appld_reference
