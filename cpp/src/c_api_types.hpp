// Internal: the opaque handle types shared by the C ABI's translation units.
#pragma once

#include <memory>
#include <vector>

#include "appld/appld.h"
#include "appld/closed_loop.hpp"
#include "appld/laser_scan.hpp"
#include "appld/local_planner.hpp"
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

// The closed loop's settings from the C struct (NULL: the defaults); in c_api_sim.cpp.
ClosedLoopConfig readRunConfig(const appld_run_config* c);

inline LocalPlanner& plannerOf(appld_planner* p) { return *p->planner; }

// Conversions shared by the C ABI's planning calls (defined in c_api.cpp).
// One scan from the C struct (validated: ranges present, angles sane).
appld::LaserScan readScan(const appld_scan* scan);
// The optional global path (n x 2, finite); empty when none is given.
std::vector<appld::Point2> readPath(const double* path_xy, int64_t n_path);
void writePlanResult(const appld::PlanResult& r, appld_plan_result* out);

inline appld_work toC(const PlannerWork& w) {
  return {w.rollouts, w.steps, w.footprint_checks, w.band_iterations, w.bubbles};
}

}  // namespace appld::capi
