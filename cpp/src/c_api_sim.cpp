// The C ABI of the simulator and the closed-loop runner.
#include <cstring>
#include <string>

#include "appld/closed_loop.hpp"
#include "c_api_support.hpp"
#include "c_api_types.hpp"

using appld::capi::guarded;
using appld::capi::readPose;
using appld::capi::requireNonNull;

static_assert(APPLD_OUTCOME_SUCCESS == static_cast<int>(appld::Outcome::Success) &&
                  APPLD_OUTCOME_COLLISION == static_cast<int>(appld::Outcome::Collision) &&
                  APPLD_OUTCOME_STUCK == static_cast<int>(appld::Outcome::Stuck) &&
                  APPLD_OUTCOME_TIMEOUT == static_cast<int>(appld::Outcome::Timeout) &&
                  APPLD_OUTCOME_ABORTED == static_cast<int>(appld::Outcome::Aborted),
              "appld_run_outcome reports appld::Outcome's values");
static_assert(APPLD_RECOVERY_CONSERVATIVE_RESET ==
                      static_cast<int>(appld::RecoveryBehavior::ConservativeReset) &&
                  APPLD_RECOVERY_ROTATE ==
                      static_cast<int>(appld::RecoveryBehavior::RotateRecovery) &&
                  APPLD_RECOVERY_AGGRESSIVE_RESET ==
                      static_cast<int>(appld::RecoveryBehavior::AggressiveReset),
              "the RECOVERIES table codes appld::RecoveryBehavior's values");
static_assert(APPLD_TRIGGER_NONE == static_cast<int>(appld::RecoveryTrigger::None) &&
                  APPLD_TRIGGER_PLANNING == static_cast<int>(appld::RecoveryTrigger::Planning) &&
                  APPLD_TRIGGER_CONTROLLING ==
                      static_cast<int>(appld::RecoveryTrigger::Controlling) &&
                  APPLD_TRIGGER_OSCILLATION ==
                      static_cast<int>(appld::RecoveryTrigger::Oscillation),
              "the RECOVERIES table codes appld::RecoveryTrigger's values");

namespace appld::capi {

namespace {

template <typename C, typename Cpp, typename Copy>
void runConfigFields(C& c, Cpp& cpp, Copy copy) {
  copy(c.odom_rate, cpp.odom_rate);
  copy(c.scan_rate, cpp.scan_rate);
  copy(c.controller_frequency, cpp.controller_frequency);
  copy(c.planner_frequency, cpp.planner_frequency);
  copy(c.epsilon, cpp.epsilon);
  copy(c.time_limit, cpp.time_limit);
  copy(c.goal_tolerance, cpp.goal_tolerance);
  copy(c.stuck_window, cpp.stuck_window);
  copy(c.stuck_distance, cpp.stuck_distance);
  copy(c.jitter, cpp.compute.jitter);
  copy(c.seed, cpp.seed);
  copy(c.replan_every_scan, cpp.replan_every_scan);
  copy(c.controller_patience, cpp.move_base.controller_patience);
  copy(c.planner_patience, cpp.move_base.planner_patience);
  copy(c.oscillation_timeout, cpp.move_base.oscillation_timeout);
  copy(c.oscillation_distance, cpp.move_base.oscillation_distance);
  copy(c.recovery_behavior_enabled, cpp.move_base.recovery_behavior_enabled);
}

// The global map travels as its code; out-of-range codes are rejected on the way in.
void copyGlobalMap(const appld_run_config& c, ClosedLoopConfig& cpp) {
  if (c.global_map != APPLD_GLOBAL_MAP_KNOWN && c.global_map != APPLD_GLOBAL_MAP_SENSED)
    throw appld::Error("run config: unknown global_map " + std::to_string(c.global_map));
  cpp.global_map = static_cast<appld::GlobalMap>(c.global_map);
}

}  // namespace

ClosedLoopConfig readRunConfig(const appld_run_config* c) {
  appld::ClosedLoopConfig out;
  if (c == nullptr) return out;
  runConfigFields(*c, out, copyFromC);
  copyGlobalMap(*c, out);
  if (!(out.compute.jitter >= 0.0)) throw appld::Error("run config: jitter must be >= 0");
  if (!(out.planner_frequency >= 0.0))
    throw appld::Error("run config: planner_frequency must be >= 0");
  appld::MoveBase{out.move_base};  // its constructor rejects bad patience or oscillation values
  return out;
}

}  // namespace appld::capi

extern "C" {

int appld_sim_create(const appld_world* world, const char* robot, appld_sim** out) {
  return guarded([&] {
    requireNonNull(world, "world");
    requireNonNull(robot, "robot");
    requireNonNull(out, "out");
    *out = new appld_sim{appld::Simulator(
        world->world, appld::RobotModel::fromProfile(appld::RobotProfile::resolve(robot, "dwa")))};
  });
}

void appld_sim_destroy(appld_sim* sim) { delete sim; }

int appld_sim_reset(appld_sim* sim, const double* pose3) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    sim->sim.reset(readPose(pose3, "pose"));
  });
}

int appld_sim_step(appld_sim* sim, const double* cmd2, double dt) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    requireNonNull(cmd2, "command");
    sim->sim.step({cmd2[0], cmd2[1]}, dt);
  });
}

int appld_sim_state(const appld_sim* sim, double* pose3_out, double* velocity2_out,
                    int32_t* collided_out) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    const appld::Pose2D& p = sim->sim.pose();
    if (pose3_out) pose3_out[0] = p.x, pose3_out[1] = p.y, pose3_out[2] = p.theta;
    if (velocity2_out)
      velocity2_out[0] = sim->sim.velocity().v, velocity2_out[1] = sim->sim.velocity().omega;
    if (collided_out) *collided_out = sim->sim.collided() ? 1 : 0;
  });
}

int appld_sim_collides(const appld_sim* sim, const double* pose3, int32_t* collides_out) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    requireNonNull(collides_out, "collides_out");
    *collides_out = sim->sim.collides(readPose(pose3, "pose")) ? 1 : 0;
  });
}

int appld_sim_lidar(const appld_sim* sim, appld_lidar_config* out) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    requireNonNull(out, "out");
    appld::capi::lidarFields(*out, sim->sim.robot().lidar, appld::capi::copyToC);
  });
}

int appld_sim_body_radius(const appld_sim* sim, double* radius_out) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    requireNonNull(radius_out, "radius_out");
    *radius_out = sim->sim.robot().body.circumscribedRadius();
  });
}

int appld_sim_scan(const appld_sim* sim, uint64_t seed, double* ranges_out, int64_t n_ranges) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    requireNonNull(ranges_out, "ranges_out");
    const appld::LaserScan scan = sim->sim.scan(seed);
    if (n_ranges != static_cast<int64_t>(scan.ranges.size())) {
      throw appld::Error("ranges_out has " + std::to_string(n_ranges) + " entries, the lidar has " +
                         std::to_string(scan.ranges.size()) + " beams");
    }
    std::memcpy(ranges_out, scan.ranges.data(), sizeof(double) * scan.ranges.size());
  });
}

const char* appld_outcome_name(int32_t outcome) {
  if (outcome < APPLD_OUTCOME_SUCCESS || outcome > APPLD_OUTCOME_ABORTED) return nullptr;
  return appld::outcomeName(static_cast<appld::Outcome>(outcome));
}

const char* appld_recovery_name(int32_t behavior) {
  if (behavior < APPLD_RECOVERY_CONSERVATIVE_RESET || behavior > APPLD_RECOVERY_AGGRESSIVE_RESET)
    return nullptr;
  return appld::recoveryName(static_cast<appld::RecoveryBehavior>(behavior));
}

const char* appld_trigger_name(int32_t trigger) {
  if (trigger < APPLD_TRIGGER_NONE || trigger > APPLD_TRIGGER_OSCILLATION) return nullptr;
  return appld::triggerName(static_cast<appld::RecoveryTrigger>(trigger));
}

void appld_run_config_default(appld_run_config* out) {
  if (out == nullptr) return;
  const appld::ClosedLoopConfig d;
  appld::capi::runConfigFields(*out, d, appld::capi::copyToC);
  out->global_map = static_cast<int32_t>(d.global_map);
}

const char* appld_global_map_name(int32_t global_map) {
  if (global_map != APPLD_GLOBAL_MAP_KNOWN && global_map != APPLD_GLOBAL_MAP_SENSED) return nullptr;
  return appld::globalMapName(static_cast<appld::GlobalMap>(global_map));
}

int appld_sim_run(appld_sim* sim, appld_planner* planner, const double* start3, const double* goal3,
                  const appld_run_config* config, const int32_t* region_map,
                  const double* region_params, int32_t n_regions, appld_run** out) {
  return guarded([&] {
    requireNonNull(sim, "sim");
    requireNonNull(planner, "planner");
    requireNonNull(out, "out");
    appld::LocalPlanner& p = appld::capi::plannerOf(planner);
    appld::ParameterPolicy policy;
    std::vector<std::vector<double>> params;
    if (region_map != nullptr) {
      requireNonNull(region_params, "region_params");
      if (n_regions <= 0) throw appld::Error("region_params needs at least one region");
      const std::size_t n = p.spec().size();
      for (int32_t k = 0; k < n_regions; ++k) {
        params.emplace_back(region_params + k * n, region_params + (k + 1) * n);
        appld::validateParams(p.spec(), params.back());
      }
      const appld::World& w = sim->sim.world();
      policy = [&, region_map](const appld::CycleInputs& in, appld::LocalPlanner& lp) {
        int cx, cy;
        w.worldToCell(in.pose.x, in.pose.y, cx, cy);
        if (!w.inBounds(cx, cy)) return -1;
        const int32_t k = region_map[static_cast<std::size_t>(cy) * w.width() + cx];
        if (k < 0 || k >= n_regions) return -1;
        if (lp.params() != params[k]) lp.setParams(params[k]);
        return static_cast<int>(k);
      };
    }
    *out = new appld_run{appld::runClosedLoop(sim->sim, p, readPose(start3, "start"),
                                              readPose(goal3, "goal"),
                                              appld::capi::readRunConfig(config), policy)};
  });
}

int appld_run_outcome(const appld_run* run, int32_t* outcome_out, double* time_out) {
  return guarded([&] {
    requireNonNull(run, "run");
    if (outcome_out) *outcome_out = static_cast<int32_t>(run->result.outcome);
    if (time_out) *time_out = run->result.time;
  });
}

int appld_run_reason(const appld_run* run, const char** reason_out) {
  return guarded([&] {
    requireNonNull(run, "run");
    requireNonNull(reason_out, "reason_out");
    *reason_out = run->result.reason.c_str();
  });
}

int appld_run_reason_count(const appld_run* run, int32_t* count_out) {
  return guarded([&] {
    requireNonNull(run, "run");
    requireNonNull(count_out, "count_out");
    *count_out = static_cast<int32_t>(run->result.reasons.size());
  });
}

int appld_run_cycle_reason(const appld_run* run, int32_t index, const char** reason_out) {
  return guarded([&] {
    requireNonNull(run, "run");
    requireNonNull(reason_out, "reason_out");
    if (index < 0 || index >= static_cast<int32_t>(run->result.reasons.size()))
      throw appld::Error("reason index " + std::to_string(index) + " out of range");
    *reason_out = run->result.reasons[static_cast<std::size_t>(index)].c_str();
  });
}

int appld_run_table_shape(const appld_run* run, int32_t which, int64_t* rows_out,
                          int64_t* cols_out) {
  return guarded([&] {
    requireNonNull(run, "run");
    requireNonNull(rows_out, "rows_out");
    requireNonNull(cols_out, "cols_out");
    const appld::ClosedLoopResult& r = run->result;
    switch (which) {
      case APPLD_RUN_ODOM:
        *rows_out = static_cast<int64_t>(r.odom_times.size()), *cols_out = 6;
        break;
      case APPLD_RUN_COMMANDS:
        *rows_out = static_cast<int64_t>(r.cmd_times.size()), *cols_out = 3;
        break;
      case APPLD_RUN_SCAN_TIMES:
        *rows_out = static_cast<int64_t>(r.scan_times.size()), *cols_out = 1;
        break;
      case APPLD_RUN_RANGES:
        *rows_out = static_cast<int64_t>(r.scan_times.size()), *cols_out = r.beams;
        break;
      case APPLD_RUN_CYCLES:
        *rows_out = static_cast<int64_t>(r.cycle_start.size()), *cols_out = 6;
        break;
      case APPLD_RUN_RECOVERIES:
        *rows_out = static_cast<int64_t>(r.recoveries.size()), *cols_out = 3;
        break;
      default:
        throw appld::Error("unknown run table " + std::to_string(which));
    }
  });
}

int appld_run_table_copy(const appld_run* run, int32_t which, double* out, int64_t n_values) {
  return guarded([&] {
    requireNonNull(run, "run");
    requireNonNull(out, "out");
    int64_t rows = 0, cols = 0;
    if (appld_run_table_shape(run, which, &rows, &cols) != APPLD_OK)
      throw appld::Error(appld_last_error());
    if (n_values != rows * cols) throw appld::Error("output buffer has the wrong size");
    const appld::ClosedLoopResult& r = run->result;
    for (int64_t i = 0; i < rows; ++i) {
      double* row = out + i * cols;
      switch (which) {
        case APPLD_RUN_ODOM:
          row[0] = r.odom_times[i];
          for (int k = 0; k < 3; ++k) row[1 + k] = r.poses[3 * i + k];
          for (int k = 0; k < 2; ++k) row[4 + k] = r.velocities[2 * i + k];
          break;
        case APPLD_RUN_COMMANDS:
          row[0] = r.cmd_times[i], row[1] = r.commands[2 * i], row[2] = r.commands[2 * i + 1];
          break;
        case APPLD_RUN_SCAN_TIMES:
          row[0] = r.scan_times[i];
          break;
        case APPLD_RUN_RANGES:
          std::memcpy(row, r.ranges.data() + i * cols, sizeof(double) * cols);
          break;
        case APPLD_RUN_CYCLES:
          row[0] = r.cycle_start[i], row[1] = r.publish[i], row[2] = r.out_v[i],
          row[3] = r.out_omega[i];
          row[4] = r.cycle_context[i];
          row[5] = r.cycle_reason[i];
          break;
        case APPLD_RUN_RECOVERIES:
          row[0] = r.recoveries[i].time;
          row[1] = static_cast<double>(r.recoveries[i].behavior);
          row[2] = static_cast<double>(r.recoveries[i].trigger);
          break;
      }
    }
  });
}

int appld_run_scan_geometry(const appld_run* run, double* angle_min, double* angle_increment,
                            double* range_min, double* range_max) {
  return guarded([&] {
    requireNonNull(run, "run");
    const appld::LaserScan& g = run->result.scan_geometry;
    if (angle_min) *angle_min = g.angle_min;
    if (angle_increment) *angle_increment = g.angle_increment;
    if (range_min) *range_min = g.range_min;
    if (range_max) *range_max = g.range_max;
  });
}

void appld_run_destroy(appld_run* run) { delete run; }

}  // extern "C"
