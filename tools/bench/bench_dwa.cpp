// One DWA cycle in a cluttered scene: the whole cycle (scan -> rolling costmap update
// -> distance field -> path/goal maps -> DWA) and the planning part alone (costmap
// precomputed), at the Jackal defaults and at vx_samples 20 x vtheta_samples 60.
// The planning part is timed with both bias scalings (meter_scoring's quirk, see
// DwaBiasScaling), and against the exhaustive search (DwaFixedConfig::exhaustive_search)
// in the same run, whose commands and work counts must be the same. Prints microseconds
// per cycle; the targets are <= 40 us (planning, defaults) and <= 300 us (whole cycle, issue 14).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "appld/dwa/dwa_planner.hpp"
#include "appld/ray_caster.hpp"
#include "appld/rolling_costmap.hpp"
#include "clutter.hpp"
#include "timing.hpp"

using bench::microsPerCall;

int main() {
  const appld::World world = bench::clutter();
  const appld::Pose2D pose{10.0, 10.0, 0.3};
  const appld::Velocity vel{0.4, 0.1};
  const appld::LaserScan scan = appld::castScan(world, pose, appld::LidarConfig(), 1);
  const std::vector<appld::Point2> path = {{10.0, 10.0}, {16.0, 12.0}};
  const appld::Pose2D goal{16.0, 12.0, 0.0};

  appld::dwa::DwaFixedConfig unscaled_config;
  unscaled_config.bias_scaling = appld::dwa::DwaBiasScaling::kNone;
  appld::dwa::DwaFixedConfig exhaustive_config;
  exhaustive_config.exhaustive_search = true;
  appld::dwa::DwaPlanner dwa;
  appld::dwa::DwaPlanner unscaled(unscaled_config);
  appld::dwa::DwaPlanner exhaustive(exhaustive_config);
  appld::RollingCostmap rolling;
  rolling.update(scan, pose);
  const appld::Costmap map = rolling.snapshot();
  // The planning figure reuses the grids (as replay does); the whole cycle builds them.
  const appld::MapGridCache grids;
  appld::PlanningFrame frame;
  frame.costmap = &map;
  frame.map_grids = &grids;
  frame.path = &path;
  frame.goal = goal;

  struct Case {
    const char* name;
    int vx, vt;
    double max_v;
  };
  const Case cases[] = {{"defaults (6 x 20, 0.5 m/s)", 6, 20, 0.5},
                        {"dense (20 x 60, 2.0 m/s)", 20, 60, 2.0}};
  double plan_defaults = 0.0;
  int status = 0;
  for (const Case& c : cases) {
    appld::dwa::DwaParams p;
    p.vx_samples = c.vx;
    p.vtheta_samples = c.vt;
    p.max_vel_x = c.max_v;
    dwa.setParams(p.toVector());
    const appld::Velocity v{std::min(c.max_v, 1.5) * 0.8, 0.1};
    appld::PlanResult last;
    const double plan_us = microsPerCall([&] { last = dwa.plan(frame, pose, v); }, 2000);
    const double cycle_us = microsPerCall(
        [&] {
          rolling.update(scan, pose);
          const appld::Costmap m = rolling.snapshot();
          appld::PlanningFrame f = frame;
          f.costmap = &m;
          f.map_grids = nullptr;
          last = dwa.plan(f, pose, v);
        },
        300);
    // The whole cycle's parts: the scan into the rolling costmap, the snapshot (the
    // distance field), and the planner on it building its own (lazy) grids.
    const double update_us = microsPerCall([&] { rolling.update(scan, pose); }, 300);
    const double snapshot_us = microsPerCall([&] { (void)rolling.snapshot(); }, 300);
    appld::PlanningFrame uncached = frame;
    uncached.map_grids = nullptr;
    const double own_grids_us = microsPerCall([&] { last = dwa.plan(uncached, pose, v); }, 300);
    std::printf(
        "%-28s whole cycle: costmap update %7.1f us, snapshot %7.1f us, planning with its own "
        "grids %7.1f us\n",
        c.name, update_us, snapshot_us, own_grids_us);
    unscaled.setParams(p.toVector());
    appld::PlanResult other;
    const double unscaled_us = microsPerCall([&] { other = unscaled.plan(frame, pose, v); }, 2000);
    std::printf("%-28s planning %8.1f us   with bias_scaling none   cmd (%.2f, %.2f)\n", c.name,
                unscaled_us, other.cmd.v, other.cmd.omega);
    if (c.vx == 6) plan_defaults = plan_us;
    std::printf(
        "%-28s planning %8.1f us   whole cycle %8.1f us   rollouts %lld steps %lld  cmd (%.2f, "
        "%.2f)\n",
        c.name, plan_us, cycle_us, static_cast<long long>(last.work.rollouts),
        static_cast<long long>(last.work.steps), last.cmd.v, last.cmd.omega);
    exhaustive.setParams(p.toVector());
    appld::PlanResult ref;
    // The pruned and the exhaustive search in alternating rounds, each at its best
    // round: on a shared machine the ratio then compares like with like.
    double ref_us = 1e300, again_us = 1e300;
    for (int round = 0; round < 15; ++round) {
      ref_us = std::min(ref_us, microsPerCall([&] { ref = exhaustive.plan(frame, pose, v); }, 20));
      again_us = std::min(again_us, microsPerCall([&] { last = dwa.plan(frame, pose, v); }, 60));
    }
    const bool same = ref.cmd.v == last.cmd.v && ref.cmd.omega == last.cmd.omega &&
                      ref.work.rollouts == last.work.rollouts &&
                      ref.work.steps == last.work.steps &&
                      ref.work.footprint_checks == last.work.footprint_checks;
    std::printf(
        "%-28s planning %8.1f us   exhaustive %8.1f us   ratio %5.1fx (best of 15 rounds each)  "
        "rollouts %lld steps %lld  "
        "cmd (%.2f, %.2f)  %s\n",
        c.name, again_us, ref_us, ref_us / again_us, static_cast<long long>(ref.work.rollouts),
        static_cast<long long>(ref.work.steps), ref.cmd.v, ref.cmd.omega,
        same ? "same" : "DIFFERENT");
    if (!same) status = 1;
  }
  std::printf("targets: planning <= 40 us at defaults (%.2fx of target), whole cycle <= 300 us\n",
              plan_defaults / 40.0);
  return status;
}
