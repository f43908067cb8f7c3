#include "appld/dwa/dwa_config.hpp"

namespace appld::dwa {

const std::vector<ParamSpec>& dwaParamSpec() {
  static const std::vector<ParamSpec> spec = {
      {"max_vel_x", 0.5, 0.1, 2.0, false},
      {"max_vel_theta", 1.57, 0.314, 3.14, false},
      {"vx_samples", 6, 3, 20, true},
      {"vtheta_samples", 20, 3, 60, true},
      {"occdist_scale", 0.1, 0.0, 1.0, false},
      {"pdist_scale", 0.75, 0.0, 1.0, false},
      {"gdist_scale", 1.0, 0.0, 1.0, false},
      {"inflation_radius", 0.30, 0.1, 0.6, false},
  };
  return spec;
}

DwaParams DwaParams::fromVector(const std::vector<double>& v) {
  validateParams(dwaParamSpec(), v);
  DwaParams p;
  p.max_vel_x = v[0];
  p.max_vel_theta = v[1];
  p.vx_samples = static_cast<int>(v[2]);
  p.vtheta_samples = static_cast<int>(v[3]);
  p.occdist_scale = v[4];
  p.pdist_scale = v[5];
  p.gdist_scale = v[6];
  p.inflation_radius = v[7];
  return p;
}

std::vector<double> DwaParams::toVector() const {
  return {max_vel_x,     max_vel_theta, static_cast<double>(vx_samples),
          static_cast<double>(vtheta_samples), occdist_scale, pdist_scale,
          gdist_scale,   inflation_radius};
}

}  // namespace appld::dwa
