#include "appld/local_planner.hpp"

#include "appld/dwa/dwa_planner.hpp"
#include "appld/eband/eband_planner.hpp"
#include "appld/robot_profile.hpp"

namespace appld {

std::unique_ptr<LocalPlanner> makePlanner(const std::string& kind) {
  return makePlanner(kind, RobotProfile::forPlanner(kind));
}

std::unique_ptr<LocalPlanner> makePlanner(const std::string& kind, const RobotProfile& robot) {
  if (kind == "dwa") {
    return std::make_unique<dwa::DwaPlanner>(robot.dwa, robot.planningFootprint(),
                                             robot.spec(kind));
  }
  if (kind == "eband") {
    return std::make_unique<eband::EbandPlanner>(robot.eband, robot.planningFootprint(),
                                                 robot.spec(kind));
  }
  throw Error("unknown planner '" + kind + "' (known: dwa, eband)");
}

const std::vector<ParamSpec>& plannerSpec(const std::string& kind) {
  if (kind == "dwa") return dwa::dwaParamSpec();
  if (kind == "eband") return eband::ebandParamSpec();
  throw Error("unknown planner '" + kind + "' (known: dwa, eband)");
}

std::vector<std::string> plannerKinds() { return {"dwa", "eband"}; }

std::vector<double> plannerPreset(const std::string& kind, const std::string& preset) {
  if (preset == "default") return defaultParams(plannerSpec(kind));
  if (kind == "eband" && preset == "expert") return eband::expertParams().toVector();
  plannerSpec(kind);  // an unknown kind is reported as such
  throw Error("planner '" + kind + "' has no preset '" + preset + "' (known: default" +
              (kind == "eband" ? ", expert)" : ")"));
}

}  // namespace appld
