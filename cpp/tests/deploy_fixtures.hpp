// A small hand-written model for the deployment tests: a DWA model on 8-beam scans with
// 2 feature bins, two contexts and a logistic classifier that says context 1 when the
// first sector's nearest return is closer than half the clip distance.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace deploy_test {

inline nlohmann::json dwaParams(double max_vel_x) {
  return {{"max_vel_x", max_vel_x}, {"max_vel_theta", 1.57},  {"vx_samples", 6},
          {"vtheta_samples", 20},   {"occdist_scale", 0.1},   {"pdist_scale", 0.75},
          {"gdist_scale", 1.0},     {"inflation_radius", 0.3}};
}

inline nlohmann::json smallModel() {
  using nlohmann::json;
  json clf = {
      {"format", "appld.context_classifier"},
      {"version", 1},
      {"feature_spec", {{"bins", 2}, {"clip", 4.0}}},
      {"n_features", 2},
      {"classes", {0, 1}},
      {"activation", "relu"},
      {"output_activation", "logistic"},
      {"scaler_mean", {0.0, 0.0}},
      {"scaler_scale", {1.0, 1.0}},
      // hidden: relu(1 - f0); output: hidden - 0.5  > 0  <=>  f0 < 0.5
      {"coefs",
       {json::array({json::array({-1.0}), json::array({0.0})}), json::array({json::array({1.0})})}},
      {"intercepts", {json::array({1.0}), json::array({-0.5})}}};
  return {{"format", "appld.model"},
          {"version", 1},
          {"planner", "dwa"},
          {"param_names",
           {"max_vel_x", "max_vel_theta", "vx_samples", "vtheta_samples", "occdist_scale",
            "pdist_scale", "gdist_scale", "inflation_radius"}},
          {"default_params", dwaParams(0.5)},
          {"no_context", {{"params", dwaParams(0.5)}, {"loss", 0.1}}},
          {"contexts",
           {{{"name", "open"},
             {"params", dwaParams(0.5)},
             {"segments", {{0.0, 1.0}}},
             {"loss", 0.1},
             {"default_loss", 0.2},
             {"no_context_loss", 0.3}},
            {{"name", "tight"},
             {"params", dwaParams(0.3)},
             {"segments", {{1.0, 2.0}}},
             {"loss", 0.1},
             {"default_loss", 0.2},
             {"no_context_loss", 0.3}}}},
          {"classifier", clf},
          {"feature_spec", {{"bins", 2}, {"clip", 4.0}}},
          {"window", 3},
          {"scan",
           {{"beams", 8},
            {"angle_min", -1.5707963267948966},
            {"angle_increment", 0.4487989505128276},
            {"range_min", 0.1},
            {"range_max", 30.0}}},
          {"report", json::object()}};
}

}  // namespace deploy_test
