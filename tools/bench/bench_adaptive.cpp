// The adaptive planner's per-cycle overhead over the plain planner: what
// AdaptivePlanner::update adds to a cycle (scan features -> MLP forward pass -> mode
// filter -> setParams on a switch), with its parts timed separately, next to the plain
// planner's whole cycle (planFromScan) for scale. Target: <= 20 us per cycle.
//
//   bench_adaptive [model.json]
// Without a model file the synthetic one of adaptive_model.hpp is used.
#include <cstdio>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "adaptive_model.hpp"
#include "appld/cycle.hpp"
#include "appld/deploy/adaptive_planner.hpp"
#include "appld/ray_caster.hpp"
#include "timing.hpp"

namespace {

using bench::microsPerCall;
using bench::posts;
using bench::syntheticModel;

}  // namespace

int main(int argc, char** argv) {
  try {
    const bool synthetic = argc < 2;
    const appld::Model model =
        synthetic ? appld::parseModel(syntheticModel(), "synthetic") : appld::loadModel(argv[1]);
    std::printf("model: %s, planner %s, %zu contexts, window %d, %d beams, %d bins\n",
                synthetic ? "synthetic" : argv[1], model.planner.c_str(), model.contexts.size(),
                model.window, model.scan.beams, model.feature_spec.bins);

    appld::LidarConfig lidar;
    lidar.beams = model.scan.beams;
    lidar.fov = model.scan.angle_increment * (model.scan.beams - 1);
    lidar.range_min = model.scan.range_min;
    lidar.range_max = model.scan.range_max;
    const appld::World world = posts();
    std::vector<appld::LaserScan> scans;
    std::vector<appld::Pose2D> poses;
    for (int i = 0; i < 64; ++i) {
      poses.push_back({1.0 + 0.1 * i, 3.0 + 0.03 * i, 0.2});
      scans.push_back(appld::castScan(world, poses.back(), lidar, static_cast<std::uint64_t>(i)));
    }

    appld::AdaptivePlanner adaptive(model);
    std::size_t i = 0;
    const int reps = 20000;
    const double update_us =
        microsPerCall([&] { adaptive.update(scans[i++ % scans.size()]); }, reps);
    const long switches = adaptive.switches();

    std::vector<double> feats(static_cast<std::size_t>(model.feature_spec.bins));
    const double features_us = microsPerCall(
        [&] {
          const appld::LaserScan& s = scans[i++ % scans.size()];
          appld::scanFeatures(s.ranges.data(), static_cast<int>(s.ranges.size()),
                              model.scan.range_min, model.scan.range_max, model.feature_spec,
                              feats.data());
        },
        reps);
    volatile int sink = 0;
    double mlp_us = 0.0;
    if (model.classifier)
      mlp_us = microsPerCall([&] { sink = sink + model.classifier->predict(feats.data()); }, reps);
    appld::ModeFilter filter(model.window);
    std::mt19937 rng(1);
    const int k = static_cast<int>(model.contexts.size());
    const double filter_us = microsPerCall(
        [&] { sink = sink + filter.update(static_cast<int>(rng() % static_cast<unsigned>(k))); },
        reps);
    auto plain = appld::makePlanner(model.planner);
    plain->setParams(model.contexts[0].params);
    const double set_us = microsPerCall(
        [&] { plain->setParams(model.contexts[i++ % model.contexts.size()].params); }, reps);

    const appld::Pose2D goal{9.0, 5.0, 0.0};
    const int cycles = 60;
    const double plain_us = microsPerCall(
        [&] {
          const std::size_t j = i++ % scans.size();
          appld::planFromScan(*plain, scans[j], poses[j], {0.3, 0.0}, goal);
        },
        cycles);
    const double adaptive_cycle_us = microsPerCall(
        [&] {
          const std::size_t j = i++ % scans.size();
          adaptive.planScan(scans[j], poses[j], {0.3, 0.0}, goal);
        },
        cycles);

    std::printf(
        "update (features + MLP + filter + switch): %8.2f us per cycle  (target <= 20 us; %ld "
        "switches in %d cycles)\n",
        update_us, switches, reps + 1);
    std::printf("  scan features                           %8.2f us\n", features_us);
    std::printf("  MLP forward pass                        %8.2f us\n", mlp_us);
    std::printf("  mode filter                             %8.2f us\n", filter_us);
    std::printf("  setParams (on a switch)                 %8.2f us\n", set_us);
    std::printf("plain planner, whole cycle (planFromScan) %8.1f us\n", plain_us);
    std::printf("adaptive planner, whole cycle (planScan)  %8.1f us\n", adaptive_cycle_us);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
