// Times one e-band cycle (band update, optimisation, control) at the default parameters
// in a hallway-like 10 m x 10 m local costmap at 0.05 m: a 1.6 m wide corridor with two
// posts near the path. Two modes: the same global path every cycle (the band persists,
// as in move_base with planner_frequency 0) and a fresh path copy every cycle that
// differs in its last point (setPlan each cycle, as when replanning every cycle).
// Usage: bench_eband [cycles]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "appld/eband/eband_planner.hpp"

namespace {

appld::Costmap hallway() {
  const int n = 200;
  const double res = 0.05;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(n * n), 0);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double wx = -5.0 + (x + 0.5) * res, wy = -5.0 + (y + 0.5) * res;
      const bool wall = std::fabs(wy) > 0.8;
      const bool post1 = std::hypot(wx - 1.0, wy - 0.55) < 0.1;
      const bool post2 = std::hypot(wx - 2.5, wy + 0.5) < 0.08;
      cells[static_cast<std::size_t>(y * n + x)] = (wall || post1 || post2) ? 1 : 0;
    }
  }
  return appld::Costmap(cells, n, n, res, {-5.0, -5.0});
}

double run(appld::eband::EbandPlanner& planner, const appld::Costmap& map, bool new_path_each_cycle,
           int cycles, appld::PlannerWork& total, int& invalid) {
  std::vector<appld::Point2> path;
  for (int k = 0; k <= 180; ++k) path.push_back({-4.0 + 0.05 * k, 0.0});  // 9 m, leaves the window
  appld::PlanningFrame frame;
  frame.costmap = &map;
  frame.goal = {5.0, 0.0, 0.0};
  planner.reset();
  std::vector<appld::Point2> fresh = path;
  const auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < cycles; ++c) {
    // The robot shuttles along the first metre of the hallway.
    const double s = 0.01 * (c % 100);
    const appld::Pose2D pose{-4.0 + s, 0.0, 0.0};
    if (new_path_each_cycle) {
      fresh.back().x = path.back().x + 1e-6 * (c % 2);
      frame.path = &fresh;
    } else {
      if (c % 100 == 0) planner.reset();
      frame.path = &path;
    }
    const auto r = planner.plan(frame, pose, {0.5, 0.0});
    if (!r.valid) ++invalid;
    total.band_iterations += r.work.band_iterations;
    total.bubbles += r.work.bubbles;
    total.steps += r.work.steps;
    total.footprint_checks += r.work.footprint_checks;
  }
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count() / cycles;
}

}  // namespace

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 5000;
  const appld::Costmap map = hallway();
  appld::eband::EbandPlanner planner;
  for (const bool fresh : {false, true}) {
    appld::PlannerWork w;
    int invalid = 0;
    run(planner, map, fresh, cycles / 10 + 1, w, invalid);  // warm-up
    w = {};
    invalid = 0;
    const double us = run(planner, map, fresh, cycles, w, invalid);
    std::printf(
        "%-28s %8.1f us/cycle  (bubbles %.1f, passes %.1f, moves %.1f, lookups %.1f, invalid "
        "%d/%d)\n",
        fresh ? "new path every cycle:" : "persistent band:", us,
        static_cast<double>(w.bubbles) / cycles, static_cast<double>(w.band_iterations) / cycles,
        static_cast<double>(w.steps) / cycles, static_cast<double>(w.footprint_checks) / cycles,
        invalid, cycles);
  }
  return 0;
}
