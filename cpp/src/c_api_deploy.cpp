// The C ABI of deployment: model files, the adaptive planner and closed-loop runs with it.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "appld/closed_loop.hpp"
#include "appld/cycle.hpp"
#include "appld/deploy/adaptive_planner.hpp"
#include "appld/deploy/model_file.hpp"
#include "c_api_support.hpp"
#include "c_api_types.hpp"

struct appld_model {
  std::shared_ptr<const appld::Model> model;
};

struct appld_adaptive {
  appld::AdaptivePlanner planner;
};

using appld::capi::guarded;
using appld::capi::readPose;
using appld::capi::requireNonNull;

namespace {

const appld::Model& modelOf(const appld_model* m) {
  requireNonNull(m, "model");
  return *m->model;
}

int beamCount(int64_t n) {
  if (n <= 0 || n > 1 << 24) throw appld::Error("ranges has " + std::to_string(n) + " entries");
  return static_cast<int>(n);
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

int appld_model_context_params(const appld_model* model, int32_t context, double* values_out, int64_t n) {
  return guarded([&] {
    const appld::Model& m = modelOf(model);
    requireNonNull(values_out, "values_out");
    if (context < 0 || static_cast<std::size_t>(context) >= m.contexts.size()) {
      throw appld::Error("context " + std::to_string(context) + " is not in 0.." +
                         std::to_string(m.contexts.size() - 1));
    }
    const std::vector<double>& p = m.contexts[static_cast<std::size_t>(context)].params;
    if (n != static_cast<int64_t>(p.size())) {
      throw appld::Error("values_out has " + std::to_string(n) + " entries, the " + m.planner + " planner has " +
                         std::to_string(p.size()) + " parameters");
    }
    std::memcpy(values_out, p.data(), sizeof(double) * p.size());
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

int appld_adaptive_classify(appld_adaptive* adaptive, const double* ranges, int64_t n, int32_t* raw_context,
                            int32_t* filtered_context) {
  return guarded([&] {
    requireNonNull(adaptive, "adaptive");
    requireNonNull(ranges, "ranges");
    const int filtered = adaptive->planner.update(ranges, beamCount(n));
    if (raw_context) *raw_context = adaptive->planner.rawContext();
    if (filtered_context) *filtered_context = filtered;
  });
}

int appld_adaptive_state(const appld_adaptive* adaptive, int32_t* context_out, int64_t* switches_out) {
  return guarded([&] {
    requireNonNull(adaptive, "adaptive");
    if (context_out) *context_out = adaptive->planner.context();
    if (switches_out) *switches_out = adaptive->planner.switches();
  });
}

int appld_adaptive_plan_scan(appld_adaptive* adaptive, const appld_scan* scan, const double* pose3,
                             const double* velocity2, const double* goal3, const double* path_xy, int64_t n_path,
                             appld_plan_result* out, int32_t* context_out) {
  return guarded([&] {
    requireNonNull(adaptive, "adaptive");
    requireNonNull(out, "out");
    requireNonNull(velocity2, "velocity");
    const appld::LaserScan s = appld::capi::readScan(scan);
    const appld::Pose2D pose = readPose(pose3, "pose");
    const appld::Pose2D goal = readPose(goal3, "goal");
    const std::vector<appld::Point2> path = appld::capi::readPath(path_xy, n_path);
    appld::capi::writePlanResult(adaptive->planner.planScan(s, pose, {velocity2[0], velocity2[1]}, goal,
                                                            path.empty() ? nullptr : &path),
                                 out);
    if (context_out) *context_out = adaptive->planner.context();
  });
}

int appld_sim_run_model(appld_sim* sim, const appld_model* model, const double* start3, const double* goal3,
                        const appld_run_config* config, appld_run** out) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    const appld::Model& m = modelOf(model);
    requireNonNull(out, "out");
    const int beams = sim->sim.robot().lidar.beams;
    if (beams != m.scan.beams) {
      throw appld::Error("the simulator's LiDAR has " + std::to_string(beams) + " beams, the model was trained on " +
                         std::to_string(m.scan.beams) + "-beam scans");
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
      const bool seen = r.size() == last.size() && std::memcmp(r.data(), last.data(), sizeof(double) * r.size()) == 0;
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
