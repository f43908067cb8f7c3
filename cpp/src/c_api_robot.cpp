// The C ABI of robot profiles, and the planner, replay-cache and simulator constructors
// that take one. A `robot` argument is a built-in's name, a profile as a JSON object, or
// NULL / "" for the planner kind's built-in robot (RobotProfile::resolve).
#include <algorithm>
#include <cstring>
#include <string>

#include "appld/robot_profile.hpp"
#include "c_api_support.hpp"
#include "c_api_types.hpp"

using appld::capi::copyText;
using appld::capi::guarded;
using appld::capi::requireNonNull;

namespace {

appld::RobotProfile profileOf(const char* robot, const char* kind) {
  return appld::RobotProfile::resolve(robot == nullptr ? "" : robot, kind == nullptr ? "" : kind);
}

}  // namespace

extern "C" {

int appld_robot_profile_json(const char* robot, const char* kind, char* out, int64_t capacity,
                             int64_t* length_out) {
  return guarded([&] {
    if (robot == nullptr || robot[0] == '\0') requireNonNull(kind, "kind");
    copyText(profileOf(robot, kind).toJson(), out, capacity, length_out);
  });
}

int appld_robot_spec_size(const char* kind, const char* robot, int32_t* n_out) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(n_out, "n_out");
    *n_out = static_cast<int32_t>(profileOf(robot, kind).spec(kind).size());
  });
}

int appld_robot_spec_get(const char* kind, const char* robot, int32_t index,
                         appld_param_spec* out) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(out, "out");
    const std::vector<appld::ParamSpec> spec = profileOf(robot, kind).spec(kind);
    if (index < 0 || static_cast<std::size_t>(index) >= spec.size()) {
      throw appld::Error("parameter index " + std::to_string(index) + " out of range");
    }
    const appld::ParamSpec& p = spec[static_cast<std::size_t>(index)];
    // The name's storage must outlive this call: the table's, same names in same order.
    out->name = appld::plannerSpec(kind)[static_cast<std::size_t>(index)].name.c_str();
    out->default_value = p.default_value;
    out->lower = p.lower;
    out->upper = p.upper;
    out->integer = p.integer ? 1 : 0;
  });
}

int appld_robot_preset(const char* kind, const char* robot, const char* preset, double* values_out,
                       int64_t n) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(preset, "preset");
    requireNonNull(values_out, "values_out");
    const std::vector<double> values = profileOf(robot, kind).preset(kind, preset);
    if (n != static_cast<int64_t>(values.size())) {
      throw appld::Error("values_out has " + std::to_string(n) + " entries, " + kind + " has " +
                         std::to_string(values.size()) + " parameters");
    }
    std::copy(values.begin(), values.end(), values_out);
  });
}

int appld_planner_create_for(const char* kind, const char* robot, appld_planner** out) {
  return guarded([&] {
    requireNonNull(kind, "kind");
    requireNonNull(out, "out");
    *out = new appld_planner{appld::makePlanner(kind, profileOf(robot, kind))};
  });
}

int appld_planner_footprint(const appld_planner* planner, double* xy_out, int64_t capacity,
                            int64_t* n_out) {
  return guarded([&] {
    requireNonNull(planner, "planner");
    requireNonNull(n_out, "n_out");
    const std::vector<appld::Point2>& poly = planner->planner->footprint().polygon();
    *n_out = static_cast<int64_t>(poly.size());
    if (capacity <= 0) return;
    requireNonNull(xy_out, "xy_out");
    const std::size_t n = std::min(poly.size(), static_cast<std::size_t>(capacity));
    for (std::size_t i = 0; i < n; ++i) {
      xy_out[2 * i] = poly[i].x;
      xy_out[2 * i + 1] = poly[i].y;
    }
  });
}

}  // extern "C"
