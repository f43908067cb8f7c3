// The C ABI of deployment: model files, the adaptive planner and closed-loop runs with it.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "appld/closed_loop.hpp"
#include "appld/cycle.hpp"
#include "appld/deploy/adaptive_planner.hpp"
#include "appld/deploy/mode_filter.hpp"
#include "appld/deploy/model_file.hpp"
#include "c_api_support.hpp"
#include "c_api_types.hpp"

struct appld_model {
  std::shared_ptr<const appld::Model> model;
};

struct appld_adaptive {
  appld::AdaptivePlanner planner;
};

using appld::capi::copyText;
using appld::capi::guarded;
using appld::capi::readPose;
using appld::capi::requireNonNull;

namespace {

const appld::Model& modelOf(const appld_model* m) {
  requireNonNull(m, "model");
  return *m->model;
}

// Far more than any LiDAR has; it keeps a bad length from reaching the int beam count.
constexpr int64_t kMaxBeams = 1 << 24;

int beamCount(int64_t n) {
  if (n <= 0 || n > kMaxBeams) throw appld::Error("ranges has " + std::to_string(n) + " entries");
  return static_cast<int>(n);
}

// The number of rows of a batch (0 allowed) as an index type.
std::size_t rowCount(int64_t n, const char* what) {
  if (n < 0) throw appld::Error(std::string(what) + " is negative: " + std::to_string(n));
  return static_cast<std::size_t>(n);
}

const appld::ModelContext& contextOf(const appld::Model& m, int32_t context) {
  if (context < 0 || static_cast<std::size_t>(context) >= m.contexts.size()) {
    throw appld::Error("context " + std::to_string(context) + " is not in 0.." +
                       std::to_string(m.contexts.size() - 1));
  }
  return m.contexts[static_cast<std::size_t>(context)];
}

// One of the model's theta (spec order) into the caller's n values.
void copyParams(const appld::Model& m, const std::vector<double>& p, double* values_out,
                int64_t n) {
  requireNonNull(values_out, "values_out");
  if (n != static_cast<int64_t>(p.size())) {
    throw appld::Error("values_out has " + std::to_string(n) + " entries, the " + m.planner +
                       " planner has " + std::to_string(p.size()) + " parameters");
  }
  std::memcpy(values_out, p.data(), sizeof(double) * p.size());
}

}  // namespace

extern "C" {

int appld_model_load(const char* path, appld_model** out) {
  return guarded([&] {
    requireNonNull(path, "path");
    requireNonNull(out, "out");
    *out = new appld_model{std::make_shared<const appld::Model>(appld::loadModel(path))};
  });
}

int appld_model_parse(const char* json_text, appld_model** out) {
  return guarded([&] {
    requireNonNull(json_text, "json_text");
    requireNonNull(out, "out");
    *out = new appld_model{std::make_shared<const appld::Model>(appld::parseModel(json_text))};
  });
}

void appld_model_destroy(appld_model* model) { delete model; }

int appld_model_planner_kind(const appld_model* model, const char** kind_out) {
  return guarded([&] {
    requireNonNull(kind_out, "kind_out");
    *kind_out = modelOf(model).planner.c_str();
  });
}

int appld_model_robot_json(const appld_model* model, char* out, int64_t capacity,
                           int64_t* length_out) {
  return guarded([&] {
    requireNonNull(model, "model");
    copyText(modelOf(model).robot.toJson(), out, capacity, length_out);
  });
}

int appld_model_context_count(const appld_model* model, int32_t* n_out) {
  return guarded([&] {
    requireNonNull(n_out, "n_out");
    *n_out = static_cast<int32_t>(modelOf(model).contexts.size());
  });
}

int appld_model_window(const appld_model* model, int32_t* window_out) {
  return guarded([&] {
    requireNonNull(window_out, "window_out");
    *window_out = modelOf(model).window;
  });
}

int appld_model_beams(const appld_model* model, int32_t* beams_out) {
  return guarded([&] {
    requireNonNull(beams_out, "beams_out");
    *beams_out = modelOf(model).scan.beams;
  });
}

int appld_model_scan_geometry(const appld_model* model, double* angle_min, double* angle_increment,
                              double* range_min, double* range_max) {
  return guarded([&] {
    const appld::ModelScan& s = modelOf(model).scan;
    if (angle_min) *angle_min = s.angle_min;
    if (angle_increment) *angle_increment = s.angle_increment;
    if (range_min) *range_min = s.range_min;
    if (range_max) *range_max = s.range_max;
  });
}

int appld_model_context_params(const appld_model* model, int32_t context, double* values_out,
                               int64_t n) {
  return guarded([&] {
    const appld::Model& m = modelOf(model);
    copyParams(m, contextOf(m, context).params, values_out, n);
  });
}

int appld_model_default_params(const appld_model* model, double* values_out, int64_t n) {
  return guarded([&] {
    const appld::Model& m = modelOf(model);
    copyParams(m, m.default_params, values_out, n);
  });
}

int appld_model_no_context_params(const appld_model* model, double* values_out, int64_t n) {
  return guarded([&] {
    const appld::Model& m = modelOf(model);
    copyParams(m, m.no_context_params, values_out, n);
  });
}

int appld_model_context_name(const appld_model* model, int32_t context, const char** name_out) {
  return guarded([&] {
    requireNonNull(name_out, "name_out");
    *name_out = contextOf(modelOf(model), context).name.c_str();
  });
}

int appld_model_feature_spec(const appld_model* model, int32_t* bins_out, double* clip_out) {
  return guarded([&] {
    const appld::ScanFeatureSpec& f = modelOf(model).feature_spec;
    if (bins_out) *bins_out = f.bins;
    if (clip_out) *clip_out = f.clip;
  });
}

int appld_model_predict_scans(const appld_model* model, const double* ranges, int64_t n_scans,
                              int32_t beams, int32_t* contexts_out) {
  return guarded([&] {
    const appld::Model& m = modelOf(model);
    if (beams != m.scan.beams) {
      throw appld::Error("the scans have " + std::to_string(beams) +
                         " beams, the model was trained on " + std::to_string(m.scan.beams) +
                         "-beam scans");
    }
    const std::size_t n = rowCount(n_scans, "n_scans");
    if (n == 0) return;
    requireNonNull(ranges, "ranges");
    requireNonNull(contexts_out, "contexts_out");
    std::vector<double> features(static_cast<std::size_t>(m.feature_spec.bins));
    for (std::size_t i = 0; i < n; ++i) {
      contexts_out[i] =
          appld::predictScan(m, ranges + i * static_cast<std::size_t>(beams), features.data());
    }
  });
}

int appld_model_predict_features(const appld_model* model, const double* features, int64_t n,
                                 int32_t bins, int32_t* contexts_out) {
  return guarded([&] {
    const appld::Model& m = modelOf(model);
    if (bins != m.feature_spec.bins) {
      throw appld::Error("the features have " + std::to_string(bins) +
                         " bins, the model's feature spec has " +
                         std::to_string(m.feature_spec.bins));
    }
    const std::size_t rows = rowCount(n, "n");
    if (rows == 0) return;
    requireNonNull(features, "features");
    requireNonNull(contexts_out, "contexts_out");
    const std::size_t cols = static_cast<std::size_t>(bins);
    for (std::size_t i = 0; i < rows * cols; ++i) {
      if (!std::isfinite(features[i])) {
        throw appld::Error("features[" + std::to_string(i / cols) + "][" +
                           std::to_string(i % cols) + "] is not finite");
      }
    }
    for (std::size_t i = 0; i < rows; ++i)
      contexts_out[i] = appld::predictFeatures(m, features + i * cols);
  });
}

int appld_mode_filter(const int32_t* predictions, int64_t n, int32_t window, int32_t* out) {
  return guarded([&] {
    appld::ModeFilter filter(window);
    const std::size_t count = rowCount(n, "n");
    if (count == 0) return;
    requireNonNull(predictions, "predictions");
    requireNonNull(out, "out");
    // The filter only compares predictions, so it runs on dense codes (in order of first
    // appearance): a large context index then costs no memory.
    std::unordered_map<int32_t, int> code_of;
    std::vector<int32_t> value_of;
    std::vector<int> codes(count);
    for (std::size_t i = 0; i < count; ++i) {
      if (predictions[i] < 0) {
        throw appld::Error("predictions[" + std::to_string(i) + "] is " +
                           std::to_string(predictions[i]) +
                           ": a prediction must be a context index >= 0");
      }
      const auto [it, added] = code_of.emplace(predictions[i], static_cast<int>(value_of.size()));
      if (added) value_of.push_back(predictions[i]);
      codes[i] = it->second;
    }
    for (std::size_t i = 0; i < count; ++i)
      out[i] = value_of[static_cast<std::size_t>(filter.update(codes[i]))];
  });
}

int appld_adaptive_create(const appld_model* model, appld_adaptive** out) {
  return guarded([&] {
    requireNonNull(model, "model");
    requireNonNull(out, "out");
    *out = new appld_adaptive{appld::AdaptivePlanner(model->model)};
  });
}

void appld_adaptive_destroy(appld_adaptive* adaptive) { delete adaptive; }

int appld_adaptive_reset(appld_adaptive* adaptive) {
  return guarded([&] {
    requireNonNull(adaptive, "adaptive");
    adaptive->planner.reset();
  });
}

int appld_adaptive_classify(appld_adaptive* adaptive, const double* ranges, int64_t n,
                            int32_t* raw_context, int32_t* filtered_context) {
  return guarded([&] {
    requireNonNull(adaptive, "adaptive");
    requireNonNull(ranges, "ranges");
    const int filtered = adaptive->planner.update(ranges, beamCount(n));
    if (raw_context) *raw_context = adaptive->planner.rawContext();
    if (filtered_context) *filtered_context = filtered;
  });
}

int appld_adaptive_state(const appld_adaptive* adaptive, int32_t* context_out,
                         int64_t* switches_out) {
  return guarded([&] {
    requireNonNull(adaptive, "adaptive");
    if (context_out) *context_out = adaptive->planner.context();
    if (switches_out) *switches_out = adaptive->planner.switches();
  });
}

int appld_adaptive_plan_scan(appld_adaptive* adaptive, const appld_scan* scan, const double* pose3,
                             const double* velocity2, const double* goal3, const double* path_xy,
                             int64_t n_path, appld_plan_result* out, int32_t* context_out) {
  return guarded([&] {
    requireNonNull(adaptive, "adaptive");
    requireNonNull(out, "out");
    const appld::capi::CycleArgs a =
        appld::capi::readCycle(scan, pose3, velocity2, goal3, path_xy, n_path);
    appld::capi::writePlanResult(
        adaptive->planner.planScan(a.scan, a.pose, a.velocity, a.goal, a.givenPath()), out);
    if (context_out) *context_out = adaptive->planner.context();
  });
}

int appld_sim_run_model(appld_sim* sim, const appld_model* model, const double* start3,
                        const double* goal3, const appld_run_config* config, appld_run** out) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    const appld::Model& m = modelOf(model);
    requireNonNull(out, "out");
    const int beams = sim->sim.robot().lidar.beams;
    if (beams != m.scan.beams) {
      throw appld::Error("the simulator's LiDAR has " + std::to_string(beams) +
                         " beams, the model was trained on " + std::to_string(m.scan.beams) +
                         "-beam scans");
    }
    const appld::Pose2D start = readPose(start3, "start");
    const appld::Pose2D goal = readPose(goal3, "goal");
    const appld::ClosedLoopConfig c = appld::capi::readRunConfig(config);
    appld::AdaptivePlanner adaptive(model->model);
    // The controller runs faster than the LiDAR, so a cycle often sees the scan the
    // previous one saw; the filter's window counts scan frames, so it gets each scan
    // once (bitwise comparison). With sensor noise two consecutive scans never agree; without,
    // an identical scan gives the identical prediction, so skipping it only delays.
    std::vector<double> last;
    const appld::ParameterPolicy policy = [&](const appld::CycleInputs& in, appld::LocalPlanner&) {
      const std::vector<double>& r = in.scan->ranges;
      const bool seen = r.size() == last.size() &&
                        std::memcmp(r.data(), last.data(), sizeof(double) * r.size()) == 0;
      if (!seen || adaptive.context() < 0) {
        last = in.scan->ranges;
        adaptive.update(*in.scan);
      }
      return adaptive.context();
    };
    *out = new appld_run{appld::runClosedLoop(sim->sim, adaptive, start, goal, c, policy)};
  });
}

}  // extern "C"
