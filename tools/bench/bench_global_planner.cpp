// The global planner's navigation function on a BARN-sized map (300 x 111 cells at
// 0.05 m, posts of radius 0.075 m on a jittered 0.45 m lattice, a free lane at the
// start and goal), as the closed loop rebuilds it whenever the sensed global costmap
// changes (up to planner_frequency, 20 Hz, in the BARN configuration). Prints
// microseconds per construction (against the straightforward search of the tests'
// reference, in the same run) and per traced path.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "appld/global_planner.hpp"
#include "reference_navigation.hpp"
#include "timing.hpp"

int main() {
  const int w = 111, h = 300;
  const double res = 0.05;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.12, 0.12);
  for (double py = 2.0; py < 13.0; py += 0.45) {
    for (double px = 0.4; px < 5.3; px += 0.45) {
      const double cx = px + jitter(rng), cy = py + jitter(rng);
      if (std::fabs(cx - 2.75) < 0.3) continue;  // keep one lane open
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          if (std::hypot((x + 0.5) * res - cx, (y + 0.5) * res - cy) < 0.075)
            cells[static_cast<std::size_t>(y) * w + x] = 1;
    }
  }
  const appld::Costmap map(cells, w, h, res, {0.0, 0.0});
  const appld::GlobalPlannerConfig config = appld::globalPlannerFor(0.265);
  const appld::Point2 goal{2.75, 14.5}, start{2.75, 0.5};
  std::size_t length = 0;
  const double build_us = bench::microsPerCall(
      [&] {
        appld::NavigationFunction nav(map, goal, config);
        length = nav.pathFrom(start).size();
      },
      200);
  int gx, gy;
  map.worldToCell(goal.x, goal.y, gx, gy);
  const int goal_cell = static_cast<int>(map.index(gx, gy));
  const double reference_us = bench::microsPerCall(
      [&] { length += appld_reference::navigation(map, goal_cell, config).next.size() > 0; }, 200);
  appld::NavigationFunction nav(map, goal, config);
  const double trace_us = bench::microsPerCall([&] { length = nav.pathFrom(start).size(); }, 2000);
  std::printf(
      "navigation function on %d x %d cells: %8.1f us per build (with one path), the "
      "straightforward search %8.1f us: %.2fx\n",
      w, h, build_us, reference_us, reference_us / build_us);
  std::printf("path of %zu points traced in %8.1f us\n", length, trace_us);
  return 0;
}
