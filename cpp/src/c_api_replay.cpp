// The C ABI of replay, the BC loss and scan features, and the reading of a demonstration
// (which the occupancy grid's C ABI shares).
#include <algorithm>
#include <cstring>
#include <string>

#include "appld/replay.hpp"
#include "appld/scan_features.hpp"
#include "c_api_support.hpp"
#include "c_api_types.hpp"

struct appld_replay_cache {
  appld::ReplayCache cache;
};

struct appld_replay_result {
  appld::ReplayResult result;
};

using appld::capi::guarded;
using appld::capi::requireNonNull;

namespace {

template <typename T>
std::vector<T> copyArray(const T* p, std::int64_t n, const char* name) {
  if (n < 0) throw appld::Error(std::string(name) + " has a negative length");
  if (n > 0) requireNonNull(p, name);
  return std::vector<T>(p, p + n);
}

}  // namespace

namespace appld::capi {

DemonstrationData readDemo(const appld_demo& d) {
  // The sizes are bounded before the copies they decide (validate() repeats the checks
  // with the counts of what was copied).
  using L = appld::DemonstrationLimits;
  for (const std::int64_t n : {d.n_scans, d.n_odom, d.n_cmds}) {
    if (n > L::kMaxSamples)
      throw appld::Error("demonstration: a stream has " + std::to_string(n) +
                         " samples, more than the limit of " + std::to_string(L::kMaxSamples));
  }
  if (d.beams > L::kMaxBeams)
    throw appld::Error("demonstration: scans have " + std::to_string(d.beams) +
                       " beams, more than the limit of " + std::to_string(L::kMaxBeams));
  DemonstrationData out;
  out.scan_times = copyArray(d.scan_times, d.n_scans, "scan_times");
  out.beams = d.beams;
  if (d.beams <= 0) throw appld::Error("demonstration: scans have no beams");
  out.ranges = copyArray(d.ranges, d.n_scans * d.beams, "ranges");
  out.angle_min = d.angle_min;
  out.angle_increment = d.angle_increment;
  out.range_min = d.range_min;
  out.range_max = d.range_max;
  out.odom_times = copyArray(d.odom_times, d.n_odom, "odom_times");
  out.poses = copyArray(d.poses, d.n_odom * 3, "poses");
  out.velocities = copyArray(d.velocities, d.n_odom * 2, "velocities");
  out.cmd_times = copyArray(d.cmd_times, d.n_cmds, "cmd_times");
  out.commands = copyArray(d.commands, d.n_cmds * 2, "commands");
  out.goal = readPose(d.goal3, "goal");
  if (d.map != nullptr) {
    appld::checkGridGeometry("demonstration: static map", d.map_width, d.map_height,
                             d.map_resolution, {d.map_origin_x, d.map_origin_y});
    out.map.assign(d.map, d.map + static_cast<std::size_t>(d.map_width) * d.map_height);
    out.map_width = d.map_width;
    out.map_height = d.map_height;
    out.map_resolution = d.map_resolution;
    out.map_origin = {d.map_origin_x, d.map_origin_y};
  }
  return out;
}

}  // namespace appld::capi

namespace {

template <typename C, typename Cpp, typename Copy>
void replayOptionFields(C& c, Cpp& cpp, Copy copy) {
  copy(c.t0, cpp.t0);
  copy(c.t1, cpp.t1);
  copy(c.epsilon, cpp.epsilon);
  copy(c.weight_v, cpp.weight_v);
  copy(c.weight_omega, cpp.weight_omega);
  copy(c.controller_frequency, cpp.controller_frequency);
  copy(c.jitter, cpp.compute.jitter);
  copy(c.seed, cpp.seed);
}

appld::ReplayOptions readOptions(const appld_replay_options* o) {
  appld::ReplayOptions out;
  if (o == nullptr) return out;
  replayOptionFields(*o, out, appld::capi::copyFromC);
  if (!(out.weight_v >= 0.0) || !(out.weight_omega >= 0.0))
    throw appld::Error("replay: weights must be >= 0");
  if (!(out.controller_frequency > 0.0))
    throw appld::Error("replay: controller_frequency must be positive");
  if (!(out.compute.jitter >= 0.0)) throw appld::Error("replay: jitter must be >= 0");
  return out;
}

}  // namespace

extern "C" {

void appld_replay_options_default(appld_replay_options* out) {
  if (out == nullptr) return;
  const appld::ReplayOptions d;
  replayOptionFields(*out, d, appld::capi::copyToC);
}

int appld_replay_cache_create(const appld_demo* demo, const char* planner_kind,
                              appld_replay_cache** out) {
  return guarded([&] {
    requireNonNull(demo, "demo");
    requireNonNull(planner_kind, "planner_kind");
    requireNonNull(out, "out");
    const double r_in = appld::makePlanner(planner_kind)->footprint().inscribedRadius();
    *out = new appld_replay_cache{appld::ReplayCache(appld::capi::readDemo(*demo), r_in)};
  });
}

int appld_replay_cache_create_for(const appld_demo* demo, const char* planner_kind,
                                  const char* robot, appld_replay_cache** out) {
  return guarded([&] {
    requireNonNull(demo, "demo");
    requireNonNull(planner_kind, "planner_kind");
    requireNonNull(out, "out");
    const appld::RobotProfile profile =
        appld::RobotProfile::resolve(robot == nullptr ? "" : robot, planner_kind);
    const double r_in = appld::makePlanner(planner_kind, profile)->footprint().inscribedRadius();
    *out = new appld_replay_cache{appld::ReplayCache(appld::capi::readDemo(*demo), r_in)};
  });
}

void appld_replay_cache_destroy(appld_replay_cache* cache) { delete cache; }

int appld_replay_cache_estimate(const appld_demo* demo, int64_t* bytes_out) {
  return guarded([&] {
    requireNonNull(demo, "demo");
    requireNonNull(bytes_out, "bytes_out");
    *bytes_out =
        static_cast<int64_t>(appld::ReplayCache::estimateBytes(appld::capi::readDemo(*demo)));
  });
}

void appld_demo_limits(double* max_duration_out, int32_t* max_beams_out, int64_t* max_samples_out) {
  using L = appld::DemonstrationLimits;
  if (max_duration_out) *max_duration_out = L::kMaxDuration;
  if (max_beams_out) *max_beams_out = L::kMaxBeams;
  if (max_samples_out) *max_samples_out = L::kMaxSamples;
}

void appld_grid_limits(double* min_resolution_out, double* max_resolution_out,
                       int64_t* max_cells_out) {
  if (min_resolution_out) *min_resolution_out = appld::kMinGridResolution;
  if (max_resolution_out) *max_resolution_out = appld::kMaxGridResolution;
  if (max_cells_out) *max_cells_out = static_cast<int64_t>(appld::kMaxGridCells);
}

int appld_replay_cache_memory(const appld_replay_cache* cache, int64_t* bytes_out) {
  return guarded([&] {
    requireNonNull(cache, "cache");
    requireNonNull(bytes_out, "bytes_out");
    *bytes_out = static_cast<int64_t>(cache->cache.memoryBytes());
  });
}

int appld_bc_loss(const appld_replay_cache* cache, appld_planner* planner,
                  const appld_replay_options* options, double* loss_out, appld_work* work_out) {
  return guarded([&] {
    requireNonNull(cache, "cache");
    requireNonNull(planner, "planner");
    requireNonNull(loss_out, "loss_out");
    const appld::ReplayResult r =
        appld::replay(cache->cache, appld::capi::plannerOf(planner), readOptions(options));
    *loss_out = r.loss;
    if (work_out != nullptr) *work_out = appld::capi::toC(r.work);
  });
}

int appld_replay_run(const appld_replay_cache* cache, appld_planner* planner,
                     const appld_replay_options* options, appld_replay_result** out) {
  return guarded([&] {
    requireNonNull(cache, "cache");
    requireNonNull(planner, "planner");
    requireNonNull(out, "out");
    *out = new appld_replay_result{
        appld::replay(cache->cache, appld::capi::plannerOf(planner), readOptions(options))};
  });
}

int appld_replay_result_loss(const appld_replay_result* result, double* loss_out) {
  return guarded([&] {
    requireNonNull(result, "result");
    requireNonNull(loss_out, "loss_out");
    *loss_out = result->result.loss;
  });
}

int appld_replay_result_rows(const appld_replay_result* result, int32_t which, int64_t* rows_out) {
  return guarded([&] {
    requireNonNull(result, "result");
    requireNonNull(rows_out, "rows_out");
    if (which == APPLD_REPLAY_CYCLES) {
      *rows_out = static_cast<int64_t>(result->result.cycle_start.size());
    } else if (which == APPLD_REPLAY_MATCHED) {
      *rows_out = static_cast<int64_t>(result->result.cmd_time.size());
    } else {
      throw appld::Error("unknown replay result table " + std::to_string(which));
    }
  });
}

int appld_replay_result_copy(const appld_replay_result* result, int32_t which, double* out,
                             int64_t rows) {
  return guarded([&] {
    requireNonNull(result, "result");
    requireNonNull(out, "out");
    const appld::ReplayResult& r = result->result;
    if (which == APPLD_REPLAY_CYCLES) {
      if (rows != static_cast<int64_t>(r.cycle_start.size()))
        throw appld::Error("row count mismatch");
      for (std::size_t i = 0; i < r.cycle_start.size(); ++i) {
        out[4 * i] = r.cycle_start[i];
        out[4 * i + 1] = r.publish[i];
        out[4 * i + 2] = r.v[i];
        out[4 * i + 3] = r.omega[i];
      }
    } else if (which == APPLD_REPLAY_MATCHED) {
      if (rows != static_cast<int64_t>(r.cmd_time.size())) throw appld::Error("row count mismatch");
      for (std::size_t i = 0; i < r.cmd_time.size(); ++i) {
        out[3 * i] = r.cmd_time[i];
        out[3 * i + 1] = r.matched_v[i];
        out[3 * i + 2] = r.matched_omega[i];
      }
    } else {
      throw appld::Error("unknown replay result table " + std::to_string(which));
    }
  });
}

void appld_replay_result_destroy(appld_replay_result* result) { delete result; }

int appld_scan_features(const double* ranges, int32_t beams, double range_min, double range_max,
                        int32_t bins, double clip, double* out) {
  return guarded([&] {
    requireNonNull(ranges, "ranges");
    requireNonNull(out, "out");
    appld::scanFeatures(ranges, beams, range_min, range_max, {bins, clip}, out);
  });
}

void appld_feature_spec_default(int32_t* bins_out, double* clip_out) {
  const appld::ScanFeatureSpec d;
  if (bins_out) *bins_out = d.bins;
  if (clip_out) *clip_out = d.clip;
}

}  // extern "C"
