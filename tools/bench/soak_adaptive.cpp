// Soak of the deployed adaptive planner: the synthetic model of adaptive_model.hpp driven
// for many control cycles with resident memory sampled from /proc/self/statm, so that a
// leak or a per-cycle growth shows as a rising figure. Each cycle is the deployment's
// per-scan step (update: features -> MLP -> mode filter -> theta switch); every
// `plan_every`-th cycle also plans (planScan: the costmap, the DWA's search), because a
// whole DWA cycle costs ~1 ms and 10^6 of them would take a quarter of an hour.
//
//   soak_adaptive [cycles = 1000000] [plan_every = 100]
// Prints the resident set at each tenth of the run and the growth from the first sample
// (taken after a warm-up, when the planner's buffers have their working size).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <vector>

#include "adaptive_model.hpp"
#include "appld/cycle.hpp"
#include "appld/deploy/adaptive_planner.hpp"
#include "appld/ray_caster.hpp"

namespace {

// Resident set size in KiB: statm's second field, in pages.
long residentKiB() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const long cycles = argc > 1 ? std::atol(argv[1]) : 1000000;
    const long plan_every = argc > 2 ? std::atol(argv[2]) : 100;
    if (cycles < 10 || plan_every < 1) {
      std::fprintf(stderr, "usage: soak_adaptive [cycles >= 10] [plan_every >= 1]\n");
      return 2;
    }
    const appld::Model model = appld::parseModel(bench::syntheticModel(), "synthetic");
    appld::LidarConfig lidar;
    lidar.beams = model.scan.beams;
    lidar.fov = model.scan.angle_increment * (model.scan.beams - 1);
    lidar.range_min = model.scan.range_min;
    lidar.range_max = model.scan.range_max;
    lidar.noise_std = 0.01;
    const appld::World world = bench::posts();
    std::vector<appld::LaserScan> scans;
    std::vector<appld::Pose2D> poses;
    for (int i = 0; i < 64; ++i) {
      poses.push_back({1.0 + 0.1 * i, 3.0 + 0.03 * i, 0.2});
      scans.push_back(appld::castScan(world, poses.back(), lidar, static_cast<std::uint64_t>(i)));
    }
    const appld::Pose2D goal{9.0, 5.0, 0.0};

    appld::AdaptivePlanner adaptive(model);
    auto cycle = [&](long c) {
      const std::size_t j = static_cast<std::size_t>(c) % scans.size();
      if (c % plan_every == 0)
        adaptive.planScan(scans[j], poses[j], {0.3, 0.0}, goal);
      else
        adaptive.update(scans[j]);
    };
    const long warm_up = cycles / 10;
    for (long c = 0; c < warm_up; ++c) cycle(c);
    const long first = residentKiB();
    long peak = first;
    std::printf(
        "soak_adaptive: %ld cycles (planScan every %ld), RSS after %ld warm-up cycles: %ld KiB\n",
        cycles, plan_every, warm_up, first);
    for (int tenth = 1; tenth <= 10; ++tenth) {
      for (long c = warm_up + (tenth - 1) * cycles / 10; c < warm_up + tenth * cycles / 10; ++c)
        cycle(c);
      const long rss = residentKiB();
      peak = std::max(peak, rss);
      std::printf("  %8ld cycles  RSS %7ld KiB  (%+ld KiB)\n", tenth * cycles / 10, rss,
                  rss - first);
    }
    std::printf("growth over %ld cycles: %+ld KiB (peak %+ld KiB); %ld theta switches\n", cycles,
                residentKiB() - first, peak - first, adaptive.switches());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
