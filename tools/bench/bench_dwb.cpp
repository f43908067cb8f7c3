// One DWB cycle in the cluttered scene of bench_dwa: the planning part (costmap
// precomputed; DWB builds its four MapGrid grids itself every cycle, as Nav2 does) at
// nav2_params.yaml's defaults (20 x 20 samples, 0.26 m/s) and at the densest grid of its
// bounds (40 x 60) at 1 m/s. Prints microseconds per cycle and the work counted.
#include <cmath>
#include <cstdio>
#include <vector>

#include "appld/dwb/dwb_planner.hpp"
#include "appld/ray_caster.hpp"
#include "appld/rolling_costmap.hpp"
#include "clutter.hpp"
#include "timing.hpp"

int main() {
  const appld::World world = bench::clutter();
  const appld::Pose2D pose{10.0, 10.0, 0.3};
  const appld::LaserScan scan = appld::castScan(world, pose, appld::LidarConfig(), 1);
  // A global planner's path at the costmap's resolution (the path handler's segment is
  // the first 2 m of it).
  std::vector<appld::Point2> path;
  for (int i = 0; i <= 126; ++i) path.push_back({10.0 + 6.0 * i / 126, 10.0 + 2.0 * i / 126});
  appld::RollingCostmap rolling;
  rolling.update(scan, pose);
  const appld::Costmap map = rolling.snapshot();
  appld::PlanningFrame frame;
  frame.costmap = &map;
  frame.path = &path;
  frame.goal = {16.0, 12.0, 0.0};

  struct Case {
    const char* name;
    int vx, vt;
    double max_v;
  };
  const Case cases[] = {{"defaults (20 x 20, 0.26 m/s)", 20, 20, 0.26},
                        {"dense (40 x 60, 1.0 m/s)", 40, 60, 1.0}};
  for (const Case& c : cases) {
    appld::dwb::DwbParams p;
    p.vx_samples = c.vx;
    p.vtheta_samples = c.vt;
    p.max_vel_x = c.max_v;
    appld::dwb::DwbPlanner dwb;
    dwb.setParams(p.toVector());
    const appld::Velocity v{0.8 * c.max_v, 0.1};
    appld::PlanResult last;
    const double us = bench::microsPerCall([&] { last = dwb.plan(frame, pose, v); }, 200);
    std::printf(
        "%-30s planning %9.1f us   rollouts %lld steps %lld checks %lld  cmd (%.3f, %.3f)%s\n",
        c.name, us, static_cast<long long>(last.work.rollouts),
        static_cast<long long>(last.work.steps), static_cast<long long>(last.work.footprint_checks),
        last.cmd.v, last.cmd.omega, last.valid ? "" : "  (no legal trajectory)");
  }
  return 0;
}
