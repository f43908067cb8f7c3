#include "appld/eband/eband_config.hpp"

namespace appld::eband {

const std::vector<ParamSpec>& ebandParamSpec() {
  static const std::vector<ParamSpec> spec = {
      {"max_vel_lin", 0.75, 0.1, 2.0, false},
      {"max_vel_th", 1.0, 0.1, 3.14, false},
      {"eband_internal_force_gain", 1.0, 0.1, 4.0, false},
      {"eband_external_force_gain", 2.0, 0.01, 4.0, false},
      {"costmap_weight", 10.0, 1.0, 20.0, false},
  };
  return spec;
}

EbandParams EbandParams::fromVector(const std::vector<double>& v) {
  validateParams(ebandParamSpec(), v);
  EbandParams p;
  p.max_vel_lin = v[0];
  p.max_vel_th = v[1];
  p.eband_internal_force_gain = v[2];
  p.eband_external_force_gain = v[3];
  p.costmap_weight = v[4];
  return p;
}

std::vector<double> EbandParams::toVector() const {
  return {max_vel_lin, max_vel_th, eband_internal_force_gain, eband_external_force_gain,
          costmap_weight};
}

EbandParams expertParams() {
  EbandParams p;
  p.max_vel_lin = 0.5;
  p.max_vel_th = 0.5;
  p.eband_internal_force_gain = 3.0;
  p.eband_external_force_gain = 2.0;
  p.costmap_weight = 15.0;
  return p;
}

}  // namespace appld::eband
