#include "appld/param_spec.hpp"

#include <cmath>
#include <sstream>

namespace appld {

void validateParams(const std::vector<ParamSpec>& spec, const std::vector<double>& values) {
  if (values.size() != spec.size()) {
    std::ostringstream msg;
    msg << "expected " << spec.size() << " parameter values, got " << values.size();
    throw Error(msg.str());
  }
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const ParamSpec& p = spec[i];
    const double v = values[i];
    std::ostringstream msg;
    if (!std::isfinite(v)) {
      msg << "parameter " << p.name << " is not finite";
      throw Error(msg.str());
    }
    if (v < p.lower || v > p.upper) {
      msg << "parameter " << p.name << " = " << v << " is outside its bounds [" << p.lower << ", "
          << p.upper << "]";
      throw Error(msg.str());
    }
    if (p.integer && v != std::floor(v)) {
      msg << "parameter " << p.name << " = " << v << " must be an integer";
      throw Error(msg.str());
    }
  }
}

std::vector<double> defaultParams(const std::vector<ParamSpec>& spec) {
  std::vector<double> out;
  out.reserve(spec.size());
  for (const ParamSpec& p : spec) out.push_back(p.default_value);
  return out;
}

}  // namespace appld
