#include "appld/local_planner.hpp"

#include "appld/dwa/dwa_planner.hpp"

namespace appld {

std::unique_ptr<LocalPlanner> makePlanner(const std::string& kind) {
  if (kind == "dwa") return std::make_unique<dwa::DwaPlanner>();
  throw Error("unknown planner '" + kind + "' (known: dwa)");
}

const std::vector<ParamSpec>& plannerSpec(const std::string& kind) {
  if (kind == "dwa") return dwa::dwaParamSpec();
  throw Error("unknown planner '" + kind + "' (known: dwa)");
}

std::vector<std::string> plannerKinds() { return {"dwa"}; }

}  // namespace appld
