// The interface every local planner (DWA, e-band) offers to replay, the simulator and
// deployment: parameters as a vector ordered like the planner's spec, and one call per
// control cycle from a frame's theta-independent inputs to a command and its work.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/footprint.hpp"
#include "appld/param_spec.hpp"
#include "appld/path_distance_map.hpp"

namespace appld {

// Inputs of one control cycle that do not depend on the planner's parameters.
struct PlanningFrame {
  const Costmap* costmap = nullptr;
  const std::vector<Point2>* path = nullptr;  // global path, world frame, from the robot on
  // Optional: grids already built for this costmap and path, shared by the cycles that
  // plan on it (the DWA builds its own without).
  const MapGridCache* map_grids = nullptr;
  // Optional yaw per path point (a plan's pose orientations); null or empty when the
  // plan has positions only.
  const std::vector<double>* headings = nullptr;
  Pose2D goal;
};

struct PlanResult {
  Velocity cmd;
  PlannerWork work;
  bool valid = false;  // false: zero command, `reason` says why
  bool goal_reached = false;
  const char* reason = "";
};

class APPLD_API LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;
  virtual std::string kind() const = 0;
  virtual const std::vector<ParamSpec>& spec() const = 0;
  // Validates (see validateParams) and applies; on error the old values stay.
  virtual void setParams(const std::vector<double>& values) = 0;
  virtual const std::vector<double>& params() const = 0;
  virtual const Footprint& footprint() const = 0;
  virtual PlanResult plan(const PlanningFrame& frame, const Pose2D& pose,
                          const Velocity& velocity) = 0;
  // Forgets state kept between cycles (e-band's band) so an evaluation starts fresh.
  virtual void reset() {}
};

struct RobotProfile;

// "dwa" or "eband" on the kind's built-in robot (RobotProfile::forPlanner), or on
// `robot`: its planning footprint, fixed values and tuned space. Throws appld::Error
// for another name.
APPLD_API std::unique_ptr<LocalPlanner> makePlanner(const std::string& kind);
APPLD_API std::unique_ptr<LocalPlanner> makePlanner(const std::string& kind,
                                                    const RobotProfile& robot);
// The kind's own table: names, the paper's robot's defaults, the widest search bounds
// (a robot narrows them: RobotProfile::spec).
APPLD_API const std::vector<ParamSpec>& plannerSpec(const std::string& kind);
APPLD_API std::vector<std::string> plannerKinds();
// Named parameter sets: "default" for every kind; "expert" for "eband" (the paper's
// expert-tuned BWIBot row). Throws appld::Error for an unknown kind or preset.
APPLD_API std::vector<double> plannerPreset(const std::string& kind, const std::string& preset);

}  // namespace appld
