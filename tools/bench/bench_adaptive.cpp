// The adaptive planner's per-cycle overhead over the plain planner: what
// AdaptivePlanner::update adds to a cycle (scan features -> MLP forward pass -> mode
// filter -> setParams on a switch), with its parts timed separately, next to the plain
// planner's whole cycle (planFromScan) for scale. Target: <= 20 us per cycle.
//
//   bench_adaptive [model.json]
// Without a model file a synthetic one is built in code: DWA, 720 beams, 36 bins, the
// default (64, 64) hidden layers, three contexts (softmax), window 5, random weights, so
// the predictions (and theta switches) change often: the worst case for the filter.
#include <cstdio>
#include <exception>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "appld/cycle.hpp"
#include "appld/deploy/adaptive_planner.hpp"
#include "appld/ray_caster.hpp"
#include "timing.hpp"

namespace {

using bench::microsPerCall;

std::string syntheticModel() {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const int f = 36, h = 64, k = 3;
  std::ostringstream s;
  s.precision(17);
  auto matrix = [&](int rows, int cols, double scale) {
    s << "[";
    for (int r = 0; r < rows; ++r) {
      s << (r ? "," : "") << "[";
      for (int c = 0; c < cols; ++c) s << (c ? "," : "") << scale * g(rng);
      s << "]";
    }
    s << "]";
  };
  auto vec = [&](int n, double value) {
    s << "[";
    for (int i = 0; i < n; ++i) s << (i ? "," : "") << value;
    s << "]";
  };
  const char* theta[3] = {
      R"({"max_vel_x":0.5,"max_vel_theta":1.57,"vx_samples":6,"vtheta_samples":20,"occdist_scale":0.1,"pdist_scale":0.75,"gdist_scale":1.0,"inflation_radius":0.3})",
      R"({"max_vel_x":0.3,"max_vel_theta":1.0,"vx_samples":8,"vtheta_samples":16,"occdist_scale":0.2,"pdist_scale":0.6,"gdist_scale":0.8,"inflation_radius":0.25})",
      R"({"max_vel_x":1.0,"max_vel_theta":1.57,"vx_samples":4,"vtheta_samples":12,"occdist_scale":0.05,"pdist_scale":0.9,"gdist_scale":0.6,"inflation_radius":0.2})"};
  s << R"({"format":"appld.model","version":1,"planner":"dwa","param_names":["max_vel_x","max_vel_theta","vx_samples","vtheta_samples","occdist_scale","pdist_scale","gdist_scale","inflation_radius"],)";
  s << R"("default_params":)" << theta[0] << R"(,"no_context":{"params":)" << theta[0]
    << R"(,"loss":0.0},"contexts":[)";
  for (int c = 0; c < k; ++c) {
    s << (c ? "," : "") << R"({"name":"c)" << c << R"(","params":)" << theta[c]
      << R"(,"segments":[[)" << c << "," << c + 1
      << R"(]],"loss":0.0,"default_loss":0.0,"no_context_loss":0.0})";
  }
  s << R"(],"classifier":{"format":"appld.context_classifier","version":1,"feature_spec":{"bins":36,"clip":5.0},"n_features":36,"classes":[0,1,2],"activation":"relu","output_activation":"softmax","scaler_mean":)";
  vec(f, 0.5);
  s << R"(,"scaler_scale":)";
  vec(f, 0.02);  // small: the scan noise alone moves the prediction
  s << R"(,"coefs":[)";
  matrix(f, h, 0.2);
  s << ",";
  matrix(h, h, 0.2);
  s << ",";
  matrix(h, k, 0.2);
  s << R"(],"intercepts":[)";
  vec(h, 0.0);
  s << ",";
  vec(h, 0.0);
  s << ",";
  vec(k, 0.0);
  s << R"(]},"feature_spec":{"bins":36,"clip":5.0},"window":5,"scan":{"beams":720,"angle_min":-2.356194490192345,"angle_increment":0.006554087594415424,"range_min":0.1,"range_max":30.0}})";
  return s.str();
}

appld::World posts() {
  // 10 m x 10 m with a few 0.2 m posts and a wall.
  const int n = 200;
  std::vector<std::uint8_t> cells(n * n, 0);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double px = (x + 0.5) * 0.05, py = (y + 0.5) * 0.05;
      bool occ = py > 8.0 && px > 2.0;
      for (double cx = 3.0; cx < 9.0; cx += 1.5)
        occ |= (px - cx) * (px - cx) + (py - 4.0) * (py - 4.0) < 0.01;
      cells[y * n + x] = occ ? 1 : 0;
    }
  return appld::World(cells, n, n, 0.05, {0.0, 0.0});
}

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
