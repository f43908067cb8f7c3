// A planner's tunable parameter space: each parameter's name (the ROS name), default,
// bounds and whether it is an integer. Python reads these through the C ABI and never
// repeats them.
#pragma once

#include <string>
#include <vector>

#include "appld/types.hpp"

namespace appld {

struct ParamSpec {
  std::string name;
  double default_value;
  double lower;
  double upper;
  bool integer;
};

// Throws appld::Error naming the parameter when a value is missing, not finite,
// outside its bounds, or not a whole number for an integer parameter.
APPLD_API void validateParams(const std::vector<ParamSpec>& spec,
                              const std::vector<double>& values);

APPLD_API std::vector<double> defaultParams(const std::vector<ParamSpec>& spec);

}  // namespace appld
