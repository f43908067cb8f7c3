// Internal: the opaque handle types shared by the C ABI's translation units.
#pragma once

#include <memory>

#include "appld/appld.h"
#include "appld/local_planner.hpp"
#include "appld/world.hpp"

struct appld_world {
  appld::World world;
};

struct appld_planner {
  std::unique_ptr<appld::LocalPlanner> planner;
};

namespace appld::capi {

inline LocalPlanner& plannerOf(appld_planner* p) { return *p->planner; }

inline appld_work toC(const PlannerWork& w) {
  return {w.rollouts, w.steps, w.footprint_checks, w.band_iterations, w.bubbles};
}

}  // namespace appld::capi
