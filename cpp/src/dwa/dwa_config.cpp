#include "appld/dwa/dwa_config.hpp"

#include "../param_table.hpp"

namespace appld::dwa {

namespace {

// The tuned theta: Jackal defaults (the paper's DEFAULT row) and the search bounds.
constexpr ParamField<DwaParams> kFields[] = {
    realParam("max_vel_x", &DwaParams::max_vel_x, 0.5, 0.1, 2.0),
    realParam("max_vel_theta", &DwaParams::max_vel_theta, 1.57, 0.314, 3.14),
    intParam("vx_samples", &DwaParams::vx_samples, 6, 3, 20),
    intParam("vtheta_samples", &DwaParams::vtheta_samples, 20, 3, 60),
    realParam("occdist_scale", &DwaParams::occdist_scale, 0.1, 0.0, 1.0),
    realParam("pdist_scale", &DwaParams::pdist_scale, 0.75, 0.0, 1.0),
    realParam("gdist_scale", &DwaParams::gdist_scale, 1.0, 0.0, 1.0),
    realParam("inflation_radius", &DwaParams::inflation_radius, 0.30, 0.1, 0.6),
};

}  // namespace

DwaParams::DwaParams() { assignDefaults(*this, kFields); }

const std::vector<ParamSpec>& dwaParamSpec() {
  static const std::vector<ParamSpec> spec = specOf(kFields);
  return spec;
}

DwaParams DwaParams::fromVector(const std::vector<double>& values) {
  return fromValues(kFields, dwaParamSpec(), values);
}

DwaParams DwaParams::fromVector(const std::vector<double>& values,
                                const std::vector<ParamSpec>& spec) {
  return fromValues(kFields, spec, values);
}

std::vector<double> DwaParams::toVector() const { return fieldValues(*this, kFields); }

}  // namespace appld::dwa
