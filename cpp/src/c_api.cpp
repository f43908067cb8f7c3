// The core part of the C ABI: errors, parameter specs, worlds and one-cycle planning.
#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "appld/cycle.hpp"
#include "appld/eband/eband_planner.hpp"
#include "appld/ray_caster.hpp"
#include "c_api_support.hpp"
#include "c_api_types.hpp"

namespace appld::capi {

namespace {

thread_local std::string last_error;

LaserScan readScan(const appld_scan* scan) {
  requireNonNull(scan, "scan");
  if (scan->n_ranges <= 0) throw Error("scan has no ranges");
  requireNonNull(scan->ranges, "scan ranges");
  if (!(scan->angle_increment > 0.0) || !std::isfinite(scan->angle_min)) {
    throw Error("scan angle_min/angle_increment are invalid");
  }
  LaserScan s;
  s.angle_min = scan->angle_min;
  s.angle_increment = scan->angle_increment;
  s.range_min = scan->range_min;
  s.range_max = scan->range_max;
  s.ranges.assign(scan->ranges, scan->ranges + scan->n_ranges);
  return s;
}

std::vector<Point2> readPath(const double* path_xy, int64_t n_path) {
  std::vector<Point2> path;
  if (path_xy == nullptr || n_path <= 0) return path;
  path.reserve(static_cast<std::size_t>(n_path));
  for (int64_t i = 0; i < n_path; ++i) {
    const Point2 p{path_xy[2 * i], path_xy[2 * i + 1]};
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw Error("path point is not finite");
    path.push_back(p);
  }
  return path;
}

}  // namespace

void setError(const std::string& message) { last_error = message; }

CycleArgs readCycle(const appld_scan* scan, const double* pose3, const double* velocity2,
                    const double* goal3, const double* path_xy, int64_t n_path) {
  requireNonNull(velocity2, "velocity");
  CycleArgs a;
  a.scan = readScan(scan);
  a.pose = readPose(pose3, "pose");
  a.velocity = {velocity2[0], velocity2[1]};
  a.goal = readPose(goal3, "goal");
  a.path = readPath(path_xy, n_path);
  return a;
}

void writePlanResult(const PlanResult& r, appld_plan_result* out) {
  out->v = r.cmd.v;
  out->omega = r.cmd.omega;
  out->valid = r.valid ? 1 : 0;
  out->goal_reached = r.goal_reached ? 1 : 0;
  out->reason = r.reason;
  out->work = toC(r.work);
}

}  // namespace appld::capi

using appld::capi::guarded;
using appld::capi::readPose;
using appld::capi::requireNonNull;

extern "C" {

const char* appld_last_error(void) { return appld::capi::last_error.c_str(); }

const char* appld_version(void) { return APPLD_VERSION_STRING; }

int32_t appld_planner_kind_count(void) {
  return static_cast<int32_t>(appld::plannerKinds().size());
}

const char* appld_planner_kind_name(int32_t index) {
  static const std::vector<std::string> kinds = appld::plannerKinds();
  if (index < 0 || static_cast<std::size_t>(index) >= kinds.size()) return nullptr;
  return kinds[index].c_str();
}

int appld_planner_spec_size(const char* kind, int32_t* n_out) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(n_out, "n_out");
    *n_out = static_cast<int32_t>(appld::plannerSpec(kind).size());
  });
}

int appld_planner_spec_get(const char* kind, int32_t index, appld_param_spec* out) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(out, "out");
    const auto& spec = appld::plannerSpec(kind);
    if (index < 0 || static_cast<std::size_t>(index) >= spec.size()) {
      throw appld::Error("parameter index " + std::to_string(index) + " out of range");
    }
    const appld::ParamSpec& p = spec[index];
    out->name = p.name.c_str();
    out->default_value = p.default_value;
    out->lower = p.lower;
    out->upper = p.upper;
    out->integer = p.integer ? 1 : 0;
  });
}

int appld_planner_preset(const char* kind, const char* preset, double* values_out, int64_t n) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(preset, "preset");
    requireNonNull(values_out, "values_out");
    const std::vector<double> values = appld::plannerPreset(kind, preset);
    if (n != static_cast<int64_t>(values.size())) {
      throw appld::Error("values_out has " + std::to_string(n) + " entries, " + kind + " has " +
                         std::to_string(values.size()) + " parameters");
    }
    std::copy(values.begin(), values.end(), values_out);
  });
}

void appld_lidar_default(appld_lidar_config* out) {
  if (out == nullptr) return;
  const appld::LidarConfig c;
  appld::capi::lidarFields(*out, c, appld::capi::copyToC);
}

int appld_lidar_geometry(const appld_lidar_config* lidar, double* angle_min_out,
                         double* angle_increment_out) {
  return guarded([&] {
    requireNonNull(lidar, "lidar");
    appld::LidarConfig c;
    appld::capi::lidarFields(*lidar, c, appld::capi::copyFromC);
    if (angle_min_out) *angle_min_out = c.angleMin();
    if (angle_increment_out) *angle_increment_out = c.angleIncrement();
  });
}

int appld_world_create(const uint8_t* cells, int32_t width, int32_t height, double resolution,
                       double origin_x, double origin_y, appld_world** out) {
  return guarded([&] {
    requireNonNull(cells, "cells");
    requireNonNull(out, "out");
    // Before the copy: its size is width * height.
    appld::checkGridGeometry("world", width, height, resolution, {origin_x, origin_y});
    std::vector<std::uint8_t> v(cells, cells + static_cast<std::size_t>(width) * height);
    *out = new appld_world{
        appld::World(std::move(v), width, height, resolution, {origin_x, origin_y})};
  });
}

void appld_world_destroy(appld_world* world) { delete world; }

int appld_world_scan(const appld_world* world, const double* pose3, const appld_lidar_config* lidar,
                     uint64_t seed, double* ranges_out, int64_t n_ranges) {
  return guarded([&] {
    requireNonNull(world, "world");
    requireNonNull(lidar, "lidar");
    requireNonNull(ranges_out, "ranges_out");
    const appld::Pose2D pose = readPose(pose3, "pose");
    appld::LidarConfig config;
    appld::capi::lidarFields(*lidar, config, appld::capi::copyFromC);
    if (n_ranges != config.beams) {
      throw appld::Error("ranges_out has " + std::to_string(n_ranges) + " entries, the lidar has " +
                         std::to_string(config.beams) + " beams");
    }
    const appld::LaserScan scan = appld::castScan(world->world, pose, config, seed);
    std::memcpy(ranges_out, scan.ranges.data(), sizeof(double) * scan.ranges.size());
  });
}

int appld_planner_create(const char* kind, appld_planner** out) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(out, "out");
    *out = new appld_planner{appld::makePlanner(kind)};
  });
}

void appld_planner_destroy(appld_planner* planner) { delete planner; }

int appld_planner_set_params(appld_planner* planner, const double* values, int64_t n) {
  return guarded([&] {
    requireNonNull(planner, "planner");
    requireNonNull(values, "values");
    planner->planner->setParams(std::vector<double>(values, values + n));
  });
}

int appld_planner_reset(appld_planner* planner) {
  return guarded([&] {
    requireNonNull(planner, "planner");
    planner->planner->reset();
  });
}

int appld_planner_band(const appld_planner* planner, double* out, int64_t capacity,
                       int64_t* n_out) {
  return guarded([&] {
    requireNonNull(planner, "planner");
    requireNonNull(n_out, "n_out");
    if (capacity < 0) throw appld::Error("band capacity must not be negative");
    if (capacity > 0) requireNonNull(out, "out");
    const auto* eband = dynamic_cast<const appld::eband::EbandPlanner*>(planner->planner.get());
    if (eband == nullptr)
      throw appld::Error("planner '" + planner->planner->kind() +
                         "' has no band: only an 'eband' planner keeps one");
    const auto& band = eband->band();
    const auto n = static_cast<int64_t>(band.size());
    for (int64_t i = 0; i < std::min(n, capacity); ++i) {
      const auto& b = band[static_cast<std::size_t>(i)];
      out[4 * i] = b.center.x;
      out[4 * i + 1] = b.center.y;
      out[4 * i + 2] = b.theta;
      out[4 * i + 3] = b.expansion;
    }
    *n_out = n;
  });
}

int appld_planner_plan_scan(appld_planner* planner, const appld_scan* scan, const double* pose3,
                            const double* velocity2, const double* goal3, const double* path_xy,
                            int64_t n_path, appld_plan_result* out) {
  return guarded([&] {
    requireNonNull(planner, "planner");
    requireNonNull(out, "out");
    const appld::capi::CycleArgs a =
        appld::capi::readCycle(scan, pose3, velocity2, goal3, path_xy, n_path);
    appld::capi::writePlanResult(
        appld::planFromScan(*planner->planner, a.scan, a.pose, a.velocity, a.goal, a.givenPath()),
        out);
  });
}

int appld_planner_plan_costmap(appld_planner* planner, const uint8_t* lethal, int32_t width,
                               int32_t height, double resolution, double origin_x, double origin_y,
                               const double* pose3, const double* velocity2, const double* path,
                               int64_t n_path, int32_t path_cols, appld_plan_result* out) {
  return guarded([&] {
    requireNonNull(planner, "planner");
    requireNonNull(lethal, "lethal");
    requireNonNull(velocity2, "velocity");
    requireNonNull(path, "path");
    requireNonNull(out, "out");
    // Before the copy: its size is width * height.
    appld::checkGridGeometry("costmap", width, height, resolution, {origin_x, origin_y});
    if (path_cols != 2 && path_cols != 3)
      throw appld::Error("path must have 2 (x, y) or 3 (x, y, yaw) columns, got " +
                         std::to_string(path_cols));
    if (n_path <= 0) throw appld::Error("path is empty");
    const appld::Costmap map(
        std::vector<std::uint8_t>(lethal, lethal + static_cast<std::size_t>(width) * height), width,
        height, resolution, {origin_x, origin_y});
    std::vector<appld::Point2> points(static_cast<std::size_t>(n_path));
    std::vector<double> headings(path_cols == 3 ? static_cast<std::size_t>(n_path) : 0);
    for (int64_t i = 0; i < n_path; ++i) {
      points[i] = {path[i * path_cols], path[i * path_cols + 1]};
      if (path_cols == 3) headings[i] = path[i * path_cols + 2];
    }
    appld::capi::writePlanResult(
        appld::planFromCostmap(*planner->planner, map, readPose(pose3, "pose"),
                               {velocity2[0], velocity2[1]}, points, headings),
        out);
  });
}

}  // extern "C"
