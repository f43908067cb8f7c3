// What the adaptive planner's benchmark and soak share: a synthetic model built in code
// (DWA, 720 beams, 36 bins, the default (64, 64) hidden layers, three contexts (softmax),
// window 5, random weights, so that the predictions and theta switches change often: the
// worst case for the filter) and a 10 m x 10 m world with posts and a wall to scan.
#pragma once

#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "appld/world.hpp"

namespace bench {

inline std::string syntheticModel() {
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

inline appld::World posts() {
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

}  // namespace bench
