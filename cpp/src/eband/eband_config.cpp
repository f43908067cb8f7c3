#include "appld/eband/eband_config.hpp"

#include "../param_table.hpp"

namespace appld::eband {

namespace {

// The tuned theta: BWIBot defaults (the paper's DEFAULT row) and the search bounds.
constexpr ParamField<EbandParams> kFields[] = {
    realParam("max_vel_lin", &EbandParams::max_vel_lin, 0.75, 0.1, 2.0),
    realParam("max_vel_th", &EbandParams::max_vel_th, 1.0, 0.1, 3.14),
    realParam("eband_internal_force_gain", &EbandParams::eband_internal_force_gain, 1.0, 0.1, 4.0),
    realParam("eband_external_force_gain", &EbandParams::eband_external_force_gain, 2.0, 0.01, 4.0),
    realParam("costmap_weight", &EbandParams::costmap_weight, 10.0, 1.0, 20.0),
};

}  // namespace

EbandParams::EbandParams() { assignDefaults(*this, kFields); }

const std::vector<ParamSpec>& ebandParamSpec() {
  static const std::vector<ParamSpec> spec = specOf(kFields);
  return spec;
}

EbandParams EbandParams::fromVector(const std::vector<double>& values) {
  return fromValues(kFields, ebandParamSpec(), values);
}

EbandParams EbandParams::fromVector(const std::vector<double>& values,
                                    const std::vector<ParamSpec>& spec) {
  return fromValues(kFields, spec, values);
}

std::vector<double> EbandParams::toVector() const { return fieldValues(*this, kFields); }

EbandParams expertParams() { return EbandParams::fromVector({0.5, 0.5, 3.0, 2.0, 15.0}); }

}  // namespace appld::eband
