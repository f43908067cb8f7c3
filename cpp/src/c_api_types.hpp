// Internal: the opaque handle types shared by the C ABI's translation units.
#pragma once

#include <memory>
#include <vector>

#include "appld/appld.h"
#include "appld/closed_loop.hpp"
#include "appld/laser_scan.hpp"
#include "appld/local_planner.hpp"
#include "appld/replay.hpp"
#include "appld/simulator.hpp"
#include "appld/world.hpp"

struct appld_world {
  appld::World world;
};

struct appld_planner {
  std::unique_ptr<appld::LocalPlanner> planner;
};

struct appld_sim {
  appld::Simulator sim;
};

struct appld_run {
  appld::ClosedLoopResult result;
};

namespace appld::capi {

// A C struct that mirrors a C++ one lists the fields they share once, as a function
// template applying a copy to each (C field, C++ field) pair; these two pick the
// direction, so that reading the C struct and writing its defaults cannot disagree.
inline constexpr auto copyFromC = [](const auto& c, auto& cpp) { cpp = c; };
inline constexpr auto copyToC = [](auto& c, const auto& cpp) { c = cpp; };

template <typename C, typename Cpp, typename Copy>
void lidarFields(C& c, Cpp& cpp, Copy copy) {
  copy(c.fov, cpp.fov);
  copy(c.beams, cpp.beams);
  copy(c.range_min, cpp.range_min);
  copy(c.range_max, cpp.range_max);
  copy(c.noise_std, cpp.noise_std);
}

// The closed loop's settings from the C struct (NULL: the defaults); in c_api_sim.cpp.
ClosedLoopConfig readRunConfig(const appld_run_config* c);

// A demonstration's arrays copied from the C struct; in c_api_replay.cpp. Only their
// lengths are checked here: DemonstrationData::validate checks the rest.
DemonstrationData readDemo(const appld_demo& d);

inline LocalPlanner& plannerOf(appld_planner* p) { return *p->planner; }

// The arguments of a planning call (appld_planner_plan_scan, appld_adaptive_plan_scan),
// read and checked; defined in c_api.cpp.
struct CycleArgs {
  LaserScan scan;
  Pose2D pose;
  Velocity velocity;
  Pose2D goal;
  std::vector<Point2> path;  // empty: plan one on the scan's costmap

  const std::vector<Point2>* givenPath() const { return path.empty() ? nullptr : &path; }
};
CycleArgs readCycle(const appld_scan* scan, const double* pose3, const double* velocity2,
                    const double* goal3, const double* path_xy, int64_t n_path);
void writePlanResult(const PlanResult& r, appld_plan_result* out);

inline appld_work toC(const PlannerWork& w) {
  return {w.rollouts, w.steps, w.footprint_checks, w.band_iterations, w.bubbles};
}

}  // namespace appld::capi
