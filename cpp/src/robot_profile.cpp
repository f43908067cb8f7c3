#include "appld/robot_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "appld/local_planner.hpp"

namespace appld {

namespace {

using dwa::DwaFixedConfig;
using eband::EbandFixedConfig;
using nlohmann::json;

constexpr const char* kFormat = "appld.robot";
constexpr int kVersion = 1;

// A fixed value of a planner, by its ROS name, with the value ROS runs when the user
// leaves it out.
template <typename C>
struct RealKey {
  const char* name;
  double C::*member;
  double ros_default;
};
template <typename C>
struct IntKey {
  const char* name;
  int C::*member;
  int ros_default;
};

// BaseLocalPlanner.cfg's defaults (dynamic_reconfigure applies them at start-up, over
// initialize()'s), except the goal tolerances, which only initialize() reads.
constexpr RealKey<DwaFixedConfig> kDwaKeys[] = {
    {"acc_lim_x", &DwaFixedConfig::acc_lim_x, 2.5},
    {"acc_lim_theta", &DwaFixedConfig::acc_lim_theta, 3.2},
    {"min_vel_x", &DwaFixedConfig::min_vel_x, 0.0},
    {"min_in_place_vel_theta", &DwaFixedConfig::min_in_place_vel_theta, 0.4},
    {"sim_time", &DwaFixedConfig::sim_time, 1.7},
    {"sim_granularity", &DwaFixedConfig::sim_granularity, 0.025},
    {"angular_sim_granularity", &DwaFixedConfig::angular_sim_granularity, 0.025},
    {"heading_lookahead", &DwaFixedConfig::heading_lookahead, 0.325},
    {"xy_goal_tolerance", &DwaFixedConfig::xy_goal_tolerance, 0.10},
    {"yaw_goal_tolerance", &DwaFixedConfig::yaw_goal_tolerance, 0.05},
    {"escape_vel", &DwaFixedConfig::escape_vel, -0.1},
    {"oscillation_reset_dist", &DwaFixedConfig::oscillation_reset_dist, 0.05},
    {"escape_reset_dist", &DwaFixedConfig::escape_reset_dist, 0.10},
    {"escape_reset_theta", &DwaFixedConfig::escape_reset_theta, M_PI / 2},
};

// The tuned DWA values ROS runs when unset (BaseLocalPlanner.cfg), by spec name; the
// biases are also read under their current ROS names.
const std::map<std::string, double>& dwaTunedRosDefaults() {
  static const std::map<std::string, double> d = {
      {"max_vel_x", 0.55},     {"max_vel_theta", 1.0}, {"vx_samples", 20},   {"vtheta_samples", 20},
      {"occdist_scale", 0.01}, {"pdist_scale", 0.6},   {"gdist_scale", 0.8},
  };
  return d;
}
const std::map<std::string, std::string> kDwaBiasNames = {{"pdist_scale", "path_distance_bias"},
                                                          {"gdist_scale", "goal_distance_bias"}};

// ROS names that ROS itself ends up ignoring, with the reason (each is read by
// initialize() but reconfigure() then overwrites it with the cfg's value).
const std::map<std::string, std::string> kDwaOverridden = {
    {"max_rotational_vel", "dynamic_reconfigure's max_vel_theta wins"},
    {"min_in_place_rotational_vel", "dynamic_reconfigure's min_in_place_vel_theta wins"},
    {"backup_vel", "dynamic_reconfigure's escape_vel wins"},
};

constexpr RealKey<EbandFixedConfig> kEbandKeys[] = {
    {"eband_min_relative_overlap", &EbandFixedConfig::eband_min_relative_overlap, 0.7},
    {"eband_tiny_bubble_distance", &EbandFixedConfig::eband_tiny_bubble_distance, 0.01},
    {"eband_tiny_bubble_expansion", &EbandFixedConfig::eband_tiny_bubble_expansion, 0.01},
    {"eband_equilibrium_relative_overshoot",
     &EbandFixedConfig::eband_equilibrium_relative_overshoot, 0.75},
    {"eband_significant_force_lower_bound", &EbandFixedConfig::eband_significant_force_lower_bound,
     0.15},
    {"min_vel_lin", &EbandFixedConfig::min_vel_lin, 0.1},
    {"min_vel_th", &EbandFixedConfig::min_vel_th, 0.0},
    {"min_in_place_vel_th", &EbandFixedConfig::min_in_place_vel_th, 0.0},
    {"k_prop", &EbandFixedConfig::k_prop, 4.0},
    {"xy_goal_tolerance", &EbandFixedConfig::xy_goal_tolerance, 0.1},
    {"yaw_goal_tolerance", &EbandFixedConfig::yaw_goal_tolerance, 0.05},
    {"bubble_velocity_multiplier", &EbandFixedConfig::bubble_velocity_multiplier, 2.0},
    {"rotation_threshold_multiplier", &EbandFixedConfig::rotation_threshold_multiplier, 1.0},
    {"max_translational_acceleration", &EbandFixedConfig::max_translational_acceleration, 0.5},
};
constexpr IntKey<EbandFixedConfig> kEbandIntKeys[] = {
    {"num_iterations_eband_optimization", &EbandFixedConfig::num_iterations_eband_optimization, 3},
    {"eband_equilibrium_approx_max_recursion_depth",
     &EbandFixedConfig::eband_equilibrium_approx_max_recursion_depth, 4},
};

// costmap_2d's defaults.
constexpr double kRosRobotRadius = 0.46;
constexpr double kRosFootprintPadding = 0.01;
constexpr double kRosInflationRadius = 0.55;
constexpr double kRosCostScaling = 10.0;
constexpr double kRosControllerFrequency = 20.0;

bool isLinearSpeed(const std::string& name) { return name == "max_vel_x" || name == "max_vel_lin"; }
bool isAngularSpeed(const std::string& name) {
  return name == "max_vel_theta" || name == "max_vel_th";
}

// JSON access that names the key in every error.
class Reader {
 public:
  [[noreturn]] static void fail(const std::string& what) { throw Error("robot profile: " + what); }

  static double number(const json& v, const std::string& name) {
    if (!v.is_number()) fail(name + " must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(name + " must be finite");
    return x;
  }
  static double positive(const json& v, const std::string& name) {
    const double x = number(v, name);
    if (!(x > 0.0)) fail(name + " must be positive, got " + v.dump());
    return x;
  }
  static double nonNegative(const json& v, const std::string& name) {
    const double x = number(v, name);
    if (x < 0.0) fail(name + " must not be negative, got " + v.dump());
    return x;
  }
  static int integer(const json& v, const std::string& name) {
    const double x = number(v, name);
    if (x != std::floor(x) || std::fabs(x) > 1e9) fail(name + " must be a whole number");
    return static_cast<int>(x);
  }
  static bool flag(const json& v, const std::string& name) {
    if (!v.is_boolean()) fail(name + " must be true or false");
    return v.get<bool>();
  }
  static const json& object(const json& v, const std::string& name) {
    if (!v.is_object()) fail(name + " must be a mapping");
    return v;
  }
  static void onlyKeys(const json& obj, std::initializer_list<const char*> known,
                       const std::string& name) {
    for (const auto& item : obj.items()) {
      bool ok = false;
      for (const char* k : known) ok = ok || item.key() == k;
      if (!ok) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        fail(name + " has an unknown key '" + item.key() + "' (known: " + list + ")");
      }
    }
  }
};

std::vector<Point2> polygon(const json& v) {
  if (!v.is_array() || v.size() < 3) Reader::fail("footprint must be a list of >= 3 [x, y] points");
  std::vector<Point2> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = "footprint[" + std::to_string(i) + "]";
    if (!v[i].is_array() || v[i].size() != 2) Reader::fail(where + " must be an [x, y] pair");
    out.push_back({Reader::number(v[i][0], where + "[0]"), Reader::number(v[i][1], where + "[1]")});
  }
  return out;
}

std::vector<Point2> circlePolygon(double radius) { return Footprint::circle(radius).polygon(); }

// Reads TrajectoryPlannerROS: fixed values into p.dwa, tuned ones into tuned_defaults,
// everything else into p.ignored.
void readDwa(const json& sec, RobotProfile& p, double& controller_frequency,
             json& explicit_speeds) {
  const std::string ns = "TrajectoryPlannerROS";
  Reader::object(sec, ns);
  std::map<std::string, double>& tuned = p.tuned_defaults["dwa"];
  tuned = dwaTunedRosDefaults();
  for (const auto& item : sec.items()) {
    const std::string& key = item.key();
    const std::string name = ns + "." + key;
    const json& v = item.value();
    bool known = false;
    for (const auto& k : kDwaKeys) {
      if (key == k.name) {
        p.dwa.*k.member = Reader::number(v, name);
        known = true;
      }
    }
    if (known) continue;
    if (key == "max_vel_x" || key == "max_vel_theta") {
      tuned[key] = Reader::number(v, name);
      explicit_speeds[key] = tuned[key];
    } else if (key == "occdist_scale") {
      tuned[key] = Reader::number(v, name);
    } else if (key == "vx_samples" || key == "vtheta_samples") {
      tuned[key] = Reader::integer(v, name);
    } else if (key == "pdist_scale" || key == "gdist_scale" || key == "path_distance_bias" ||
               key == "goal_distance_bias") {
      const std::string spec = key[0] == 'p' ? "pdist_scale" : "gdist_scale";
      const std::string current = kDwaBiasNames.at(spec);
      const double x = Reader::number(v, name);
      // ROS copies the deprecated name onto the current one only when the current one is
      // unset, so the current name wins.
      if (key == current || !sec.contains(current)) tuned[spec] = x;
    } else if (key == "controller_frequency") {
      // searchParam finds the planner's own value before move_base's.
      controller_frequency = Reader::positive(v, name);
    } else if (key == "meter_scoring") {
      p.dwa.bias_scaling =
          Reader::flag(v, name) ? dwa::DwaBiasScaling::kResolution : dwa::DwaBiasScaling::kNone;
    } else if (key == "dwa") {
      p.dwa.dwa_mode = Reader::flag(v, name);
    } else if (key == "holonomic_robot") {
      p.dwa.holonomic_robot = Reader::flag(v, name);
    } else if (kDwaOverridden.count(key) != 0) {
      p.ignored.push_back(name + " (ROS ignores it too: " + kDwaOverridden.at(key) + ")");
    } else {
      p.ignored.push_back(name);
    }
  }
  for (const char* key : {"acc_lim_x", "acc_lim_theta"}) {
    if (sec.contains(key)) explicit_speeds[key] = sec[key];
  }
}

void readEband(const json& sec, RobotProfile& p, json& explicit_speeds) {
  const std::string ns = "EBandPlannerROS";
  Reader::object(sec, ns);
  std::map<std::string, double>& tuned = p.tuned_defaults["eband"];
  for (const ParamSpec& s : plannerSpec("eband")) tuned[s.name] = s.default_value;
  for (const auto& item : sec.items()) {
    const std::string& key = item.key();
    const std::string name = ns + "." + key;
    const json& v = item.value();
    bool known = false;
    for (const auto& k : kEbandKeys) {
      if (key == k.name) {
        p.eband.*k.member = Reader::number(v, name);
        known = true;
      }
    }
    for (const auto& k : kEbandIntKeys) {
      if (key == k.name) {
        p.eband.*k.member = Reader::integer(v, name);
        known = true;
      }
    }
    if (known) continue;
    if (tuned.count(key) != 0) {
      tuned[key] = Reader::number(v, name);
      if (isLinearSpeed(key) || isAngularSpeed(key)) explicit_speeds[key] = tuned[key];
    } else if (key == "disallow_hysteresis") {
      p.eband.disallow_hysteresis = Reader::flag(v, name);
    } else if (key == "differential_drive") {
      if (!Reader::flag(v, name)) {
        Reader::fail(name + " is false: APPLD models e-band's differential-drive controller only");
      }
    } else {
      p.ignored.push_back(name);
    }
  }
}

void readBase(const json& sec, RobotLimits& limits) {
  Reader::object(sec, "base");
  Reader::onlyKeys(sec, {"max_vel_x", "max_vel_theta", "acc_lim_x", "acc_lim_theta"}, "base");
  if (sec.contains("max_vel_x"))
    limits.max_v = Reader::positive(sec["max_vel_x"], "base.max_vel_x");
  if (sec.contains("max_vel_theta"))
    limits.max_omega = Reader::positive(sec["max_vel_theta"], "base.max_vel_theta");
  if (sec.contains("acc_lim_x"))
    limits.acc_v = Reader::positive(sec["acc_lim_x"], "base.acc_lim_x");
  if (sec.contains("acc_lim_theta"))
    limits.acc_omega = Reader::positive(sec["acc_lim_theta"], "base.acc_lim_theta");
}

void readLaser(const json& sec, LidarConfig& lidar) {
  Reader::object(sec, "laser");
  Reader::onlyKeys(sec, {"fov", "beams", "range_min", "range_max", "noise_std"}, "laser");
  if (sec.contains("fov")) lidar.fov = Reader::positive(sec["fov"], "laser.fov");
  if (sec.contains("beams")) lidar.beams = Reader::integer(sec["beams"], "laser.beams");
  if (sec.contains("range_min"))
    lidar.range_min = Reader::nonNegative(sec["range_min"], "laser.range_min");
  if (sec.contains("range_max"))
    lidar.range_max = Reader::positive(sec["range_max"], "laser.range_max");
  if (sec.contains("noise_std"))
    lidar.noise_std = Reader::nonNegative(sec["noise_std"], "laser.noise_std");
  if (lidar.fov > 2.0 * M_PI + 1e-9) Reader::fail("laser.fov must be at most 2 pi");
  if (lidar.beams < 1 || lidar.beams > 100000) Reader::fail("laser.beams must be 1..100000");
  if (!(lidar.range_min < lidar.range_max)) Reader::fail("laser.range_min must be < range_max");
}

void readBounds(const json& sec, RobotProfile& p) {
  Reader::object(sec, "bounds");
  for (const auto& item : sec.items()) {
    const std::string name = "bounds." + item.key();
    const json& v = item.value();
    if (!v.is_array() || v.size() != 2) Reader::fail(name + " must be a [lower, upper] pair");
    const double lo = Reader::number(v[0], name + "[0]");
    const double hi = Reader::number(v[1], name + "[1]");
    if (!(lo < hi)) Reader::fail(name + " must have lower < upper");
    bool known = false;
    for (const std::string& kind : plannerKinds())
      for (const ParamSpec& s : plannerSpec(kind)) known = known || s.name == item.key();
    if (!known) Reader::fail(name + ": no planner tunes a parameter of that name");
    p.bounds[item.key()] = {lo, hi};
  }
}

void validate(const RobotProfile& p) {
  Footprint(p.footprint).padded(p.footprint_padding);
  const DwaFixedConfig& d = p.dwa;
  for (const auto& [v, n] : {std::pair{d.sim_time, "sim_time"},
                             {d.sim_granularity, "sim_granularity"},
                             {d.angular_sim_granularity, "angular_sim_granularity"},
                             {d.controller_frequency, "controller_frequency"},
                             {d.acc_lim_x, "acc_lim_x"},
                             {d.acc_lim_theta, "acc_lim_theta"}}) {
    if (!(v > 0.0)) Reader::fail(std::string("TrajectoryPlannerROS.") + n + " must be positive");
  }
  if (d.sim_time / std::min(d.sim_granularity, d.angular_sim_granularity) > 1e6)
    Reader::fail("TrajectoryPlannerROS.sim_time / sim_granularity exceeds 10^6 steps");
  if (p.eband.num_iterations_eband_optimization < 0 ||
      p.eband.eband_equilibrium_approx_max_recursion_depth < 0)
    Reader::fail("EBandPlannerROS iteration counts must not be negative");
}

}  // namespace

RobotProfile RobotProfile::builtin(const std::string& name) {
  RobotProfile p;
  p.name = name;
  if (name == "jackal") {
    // jackal_navigation's costmap_common_params.yaml and base_local_planner_params.yaml;
    // the base's limits: jackal_control's velocity limits and the project's estimate of
    // what the motors deliver (jackal_control's controller would allow 20 m/s^2 and
    // 25 rad/s^2; with those the maze's planted demonstration gets stuck, so the change
    // is left to a run of the main job).
    p.footprint = Footprint::jackalBody().polygon();
    p.footprint_padding = 0.1;
    p.inflation_radius = 0.30;
    p.limits = {2.0, 4.0, 4.0, 8.0};
    for (const ParamSpec& s : plannerSpec("dwa")) p.tuned_defaults["dwa"][s.name] = s.default_value;
    p.tuned_defaults["dwa"].erase("inflation_radius");
  } else if (name == "bwibot") {
    // The Segway-based BWIBot: a 0.3 m circle, unpadded; no controller file is public, so
    // the limits are the project's own estimate. A Hokuyo with 240 degrees, 682 beams.
    p.footprint = circlePolygon(0.3);
    p.footprint_padding = 0.0;
    p.inflation_radius = 0.5;
    p.limits = {1.0, 2.0, 1.5, 3.0};
    p.lidar.fov = 4.18879020478639;
    p.lidar.beams = 682;
    p.lidar.range_max = 20.0;
  } else {
    throw Error("unknown robot '" + name + "' (known: jackal, bwibot)");
  }
  p.eband.inflation_radius = p.inflation_radius;
  for (const ParamSpec& s : plannerSpec("eband"))
    p.tuned_defaults["eband"][s.name] = s.default_value;
  return p;
}

RobotProfile RobotProfile::forPlanner(const std::string& kind) {
  plannerSpec(kind);  // an unknown kind is reported as such
  return builtin(kind == "eband" ? "bwibot" : "jackal");
}

RobotProfile RobotProfile::resolve(const std::string& text, const std::string& kind) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return forPlanner(kind);
  if (text[first] == '{') return fromJson(text);
  return builtin(text);
}

RobotProfile RobotProfile::fromJson(const std::string& json_text) {
  json d;
  try {
    d = json::parse(json_text);
  } catch (const json::parse_error& e) {
    Reader::fail(std::string("not valid JSON: ") + e.what());
  }
  Reader::object(d, "the profile");
  Reader::onlyKeys(d,
                   {"format", "version", "name", "footprint", "robot_radius", "footprint_padding",
                    "inflation_radius", "cost_scaling_factor", "controller_frequency", "base",
                    "laser", "TrajectoryPlannerROS", "EBandPlannerROS", "bounds", "ignored"},
                   "the profile");
  if (d.contains("format") && d["format"] != kFormat)
    Reader::fail(std::string("format must be '") + kFormat + "'");
  if (d.contains("version") && d["version"] != kVersion)
    Reader::fail("version must be " + std::to_string(kVersion));

  RobotProfile p;
  // Start from what ROS runs when nothing is set.
  for (const auto& k : kDwaKeys) p.dwa.*k.member = k.ros_default;
  p.dwa.bias_scaling = dwa::DwaBiasScaling::kNone;
  p.dwa.dwa_mode = false;
  p.dwa.holonomic_robot = true;
  for (const auto& k : kEbandKeys) p.eband.*k.member = k.ros_default;
  for (const auto& k : kEbandIntKeys) p.eband.*k.member = k.ros_default;
  p.tuned_defaults["dwa"] = dwaTunedRosDefaults();
  for (const ParamSpec& s : plannerSpec("eband"))
    p.tuned_defaults["eband"][s.name] = s.default_value;

  p.name = "custom";
  if (d.contains("name")) {
    if (!d["name"].is_string() || d["name"].get<std::string>().empty())
      Reader::fail("name must be a non-empty string");
    p.name = d["name"].get<std::string>();
  }
  if (d.contains("footprint") && d.contains("robot_radius"))
    Reader::fail("give footprint or robot_radius, not both");
  if (d.contains("footprint"))
    p.footprint = polygon(d["footprint"]);
  else
    p.footprint = circlePolygon(d.contains("robot_radius")
                                    ? Reader::positive(d["robot_radius"], "robot_radius")
                                    : kRosRobotRadius);
  p.footprint_padding = d.contains("footprint_padding")
                            ? Reader::nonNegative(d["footprint_padding"], "footprint_padding")
                            : kRosFootprintPadding;
  p.inflation_radius = d.contains("inflation_radius")
                           ? Reader::nonNegative(d["inflation_radius"], "inflation_radius")
                           : kRosInflationRadius;
  const double scaling = d.contains("cost_scaling_factor")
                             ? Reader::positive(d["cost_scaling_factor"], "cost_scaling_factor")
                             : kRosCostScaling;
  double frequency = d.contains("controller_frequency")
                         ? Reader::positive(d["controller_frequency"], "controller_frequency")
                         : kRosControllerFrequency;
  json speeds = json::object();
  if (d.contains("TrajectoryPlannerROS")) readDwa(d["TrajectoryPlannerROS"], p, frequency, speeds);
  if (d.contains("EBandPlannerROS")) readEband(d["EBandPlannerROS"], p, speeds);
  p.dwa.controller_frequency = frequency;
  p.dwa.cost_scaling_factor = scaling;
  p.eband.cost_scaling_factor = scaling;
  p.eband.inflation_radius = p.inflation_radius;

  // The base's own limits: as given, else the fastest the user's planner files allow
  // (the robot is run no faster than that), else ROS's defaults.
  const auto fastest = [&](std::initializer_list<const char*> keys, double fallback) {
    double best = -1.0;
    for (const char* k : keys)
      if (speeds.contains(k)) best = std::max(best, speeds[k].get<double>());
    return best > 0.0 ? best : fallback;
  };
  p.limits.max_v = fastest(
      {"max_vel_x", "max_vel_lin"},
      std::max(p.tuned_defaults["dwa"]["max_vel_x"], p.tuned_defaults["eband"]["max_vel_lin"]));
  p.limits.max_omega = fastest(
      {"max_vel_theta", "max_vel_th"},
      std::max(p.tuned_defaults["dwa"]["max_vel_theta"], p.tuned_defaults["eband"]["max_vel_th"]));
  p.limits.acc_v = speeds.contains("acc_lim_x") ? p.dwa.acc_lim_x : 2.5;
  p.limits.acc_omega = speeds.contains("acc_lim_theta") ? p.dwa.acc_lim_theta : 3.2;
  if (d.contains("base")) readBase(d["base"], p.limits);
  if (d.contains("laser")) readLaser(d["laser"], p.lidar);
  if (d.contains("bounds")) readBounds(d["bounds"], p);
  if (d.contains("ignored")) {
    if (!d["ignored"].is_array()) Reader::fail("ignored must be a list of strings");
    for (const json& s : d["ignored"]) {
      if (!s.is_string()) Reader::fail("ignored must be a list of strings");
      p.ignored.push_back(s.get<std::string>());
    }
  }
  validate(p);
  return p;
}

std::string RobotProfile::toJson() const {
  json d;
  d["format"] = kFormat;
  d["version"] = kVersion;
  d["name"] = name;
  json fp = json::array();
  for (const Point2& q : footprint) fp.push_back({q.x, q.y});
  d["footprint"] = fp;
  d["footprint_padding"] = footprint_padding;
  d["inflation_radius"] = inflation_radius;
  d["cost_scaling_factor"] = dwa.cost_scaling_factor;
  d["controller_frequency"] = dwa.controller_frequency;
  d["base"] = {{"max_vel_x", limits.max_v},
               {"max_vel_theta", limits.max_omega},
               {"acc_lim_x", limits.acc_v},
               {"acc_lim_theta", limits.acc_omega}};
  d["laser"] = {{"fov", lidar.fov},
                {"beams", lidar.beams},
                {"range_min", lidar.range_min},
                {"range_max", lidar.range_max},
                {"noise_std", lidar.noise_std}};
  json t;
  for (const auto& k : kDwaKeys) t[k.name] = dwa.*k.member;
  t["meter_scoring"] = dwa.bias_scaling == dwa::DwaBiasScaling::kResolution;
  t["dwa"] = dwa.dwa_mode;
  t["holonomic_robot"] = dwa.holonomic_robot;
  for (const ParamSpec& s : space("dwa")) {
    if (s.name == "inflation_radius") continue;
    if (s.integer)
      t[s.name] = static_cast<int>(s.default_value);
    else
      t[s.name] = s.default_value;
  }
  d["TrajectoryPlannerROS"] = t;
  json e;
  for (const auto& k : kEbandKeys) e[k.name] = eband.*k.member;
  for (const auto& k : kEbandIntKeys) e[k.name] = eband.*k.member;
  e["disallow_hysteresis"] = eband.disallow_hysteresis;
  for (const ParamSpec& s : space("eband")) e[s.name] = s.default_value;
  d["EBandPlannerROS"] = e;
  json b = json::object();
  for (const auto& [n, lohi] : bounds) b[n] = {lohi.first, lohi.second};
  d["bounds"] = b;
  d["ignored"] = ignored;
  return d.dump();
}

Footprint RobotProfile::body() const { return Footprint(footprint); }

Footprint RobotProfile::planningFootprint() const { return body().padded(footprint_padding); }

std::vector<ParamSpec> RobotProfile::space(const std::string& kind) const {
  std::vector<ParamSpec> out = plannerSpec(kind);
  const auto tuned = tuned_defaults.find(kind);
  for (ParamSpec& s : out) {
    if (kind == "dwa" && s.name == "inflation_radius") {
      s.default_value = inflation_radius;
    } else if (tuned != tuned_defaults.end()) {
      const auto it = tuned->second.find(s.name);
      if (it != tuned->second.end()) s.default_value = it->second;
    }
    const auto given = bounds.find(s.name);
    if (given != bounds.end()) {
      s.lower = given->second.first;
      s.upper = given->second.second;
      if (s.integer && (s.lower != std::floor(s.lower) || s.upper != std::floor(s.upper)))
        Reader::fail("bounds." + s.name + " must be whole numbers");
    } else {
      // A default faster than the base (another planner's, the robot never set it)
      // becomes the base's limit; a slower one widens the lower bound.
      if (isLinearSpeed(s.name)) s.upper = std::min(s.upper, limits.max_v);
      if (isAngularSpeed(s.name)) s.upper = std::min(s.upper, limits.max_omega);
      s.default_value = std::min(s.default_value, s.upper);
      s.lower = std::min(s.lower, s.default_value);
    }
    if (!(s.lower <= s.default_value && s.default_value <= s.upper)) {
      Reader::fail("robot '" + name + "': " + s.name + " = " + json(s.default_value).dump() +
                   " lies outside its search bounds [" + json(s.lower).dump() + ", " +
                   json(s.upper).dump() + "]" +
                   (given != bounds.end() ? "" : "; widen them with bounds." + s.name));
    }
  }
  return out;
}

std::vector<ParamSpec> RobotProfile::spec(const std::string& kind) const {
  std::vector<ParamSpec> out = space(kind);
  if (kind == "dwa") {
    if (!dwa.dwa_mode) {
      Reader::fail("robot '" + name +
                   "': TrajectoryPlannerROS.dwa is false (BaseLocalPlanner.cfg's default when "
                   "unset), so ROS runs trajectory rollout, which APPLD does not model; set "
                   "dwa: true in the robot's parameters");
    }
    if (dwa.holonomic_robot) {
      Reader::fail("robot '" + name +
                   "': TrajectoryPlannerROS.holonomic_robot is true (BaseLocalPlanner.cfg's "
                   "default when unset), so ROS also samples sideways velocities, which APPLD "
                   "does not model; set holonomic_robot: false in the robot's parameters");
    }
  }
  return out;
}

std::vector<double> RobotProfile::preset(const std::string& kind, const std::string& which) const {
  const std::vector<ParamSpec> s = spec(kind);
  if (which == "default") return defaultParams(s);
  const std::vector<double> values = plannerPreset(kind, which);
  try {
    validateParams(s, values);
  } catch (const Error& e) {
    throw Error("preset '" + which + "' does not fit robot '" + name + "': " + e.what());
  }
  return values;
}

}  // namespace appld
