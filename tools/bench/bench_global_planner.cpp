// The global planner's navigation function on a BARN-sized map (300 x 111 cells at
// 0.05 m, posts of radius 0.075 m on a jittered 0.45 m lattice, a free lane at the
// start and goal), as the closed loop rebuilds it whenever the sensed global costmap
// changes (up to planner_frequency, 20 Hz, in the BARN configuration). Prints
// microseconds per construction (against the straightforward search of the tests'
// reference, in the same run) and per traced path; and a sensed map's replans: a
// robot half-way, each new snapshot flipping a few cells at the edges of posts within
// 1.5 m of it as scan noise does, planned by a fresh search from the robot (what the
// closed loop did) and by NavigationFunction::update, whose paths must be the same.
#include <algorithm>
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

  const appld::Point2 robot{2.75, 7.0};
  std::vector<std::size_t> edges;  // free cells beside a post, within 1.5 m of the robot
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const double dx = (x + 0.5) * res - robot.x, dy = (y + 0.5) * res - robot.y;
      if (cells[i] || std::hypot(dx, dy) > 1.5) continue;
      if (cells[i - 1] || cells[i + 1] || cells[i - w] || cells[i + w]) edges.push_back(i);
    }
  }
  std::vector<appld::Costmap> snapshots;
  std::vector<std::uint8_t> noisy = cells;
  for (int k = 0; k < 40; ++k) {
    for (int f = 0; f < 3; ++f) noisy[edges[rng() % edges.size()]] ^= 1;
    snapshots.emplace_back(noisy, w, h, res, appld::Point2{0.0, 0.0});
  }
  std::size_t fresh_length = 0;
  const double fresh_us = bench::microsPerCall(
      [&] {
        for (const appld::Costmap& m : snapshots)
          fresh_length += appld::NavigationFunction(m, goal, config).pathFrom(robot).size();
      },
      5);
  bool same = true;
  {
    appld::NavigationFunction moving(map, goal, config);
    moving.pathFrom(robot);
    for (const appld::Costmap& m : snapshots) {
      moving.update(m);
      const std::vector<appld::Point2> path = moving.pathFrom(robot);
      const std::vector<appld::Point2> check =
          appld::NavigationFunction(m, goal, config).pathFrom(robot);
      same = same && std::equal(path.begin(), path.end(), check.begin(), check.end(),
                                [](const appld::Point2& a, const appld::Point2& b) {
                                  return a.x == b.x && a.y == b.y;
                                });
    }
  }
  std::size_t updated_length = 0;
  const double update_us = bench::microsPerCall(
      [&] {
        appld::NavigationFunction moving(map, goal, config);
        moving.pathFrom(robot);
        for (const appld::Costmap& m : snapshots) {
          moving.update(m);
          updated_length += moving.pathFrom(robot).size();
        }
      },
      5);
  const double per_fresh = fresh_us / snapshots.size();
  const double per_update = update_us / snapshots.size();
  std::printf(
      "sensed-map replans (%zu snapshots, 3 cells flipped each): fresh search %8.1f us, "
      "update %8.1f us (with the first search): %.2fx; paths %s\n",
      snapshots.size(), per_fresh, per_update, per_fresh / per_update,
      same ? "identical" : "DIFFER");
  return same ? 0 : 1;
}
