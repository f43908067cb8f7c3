#include "appld/dwa/velocity_window.hpp"

#include <algorithm>

namespace appld::dwa {

VelocityWindow computeWindow(const Velocity& current, const DwaParams& params,
                             const DwaFixedConfig& config, double plan_end_distance) {
  // TrajectoryPlannerROS falls back to 20 Hz for a frequency that is not positive.
  const double period =
      config.controller_frequency > 0.0 ? 1.0 / config.controller_frequency : 0.05;
  const double max_vel_x = std::min(params.max_vel_x, plan_end_distance / config.sim_time);
  VelocityWindow w;
  w.max_vx = std::max(std::min(max_vel_x, current.v + config.acc_lim_x * period), config.min_vel_x);
  w.min_vx = std::max(config.min_vel_x, current.v - config.acc_lim_x * period);
  w.max_vtheta = std::min(params.max_vel_theta, current.omega + config.acc_lim_theta * period);
  w.min_vtheta = std::max(-params.max_vel_theta, current.omega - config.acc_lim_theta * period);
  // ROS divides by samples - 1 unguarded; the parameter bounds keep both >= 3.
  w.dvx = params.vx_samples > 1 ? (w.max_vx - w.min_vx) / (params.vx_samples - 1) : 0.0;
  w.dvtheta =
      params.vtheta_samples > 1 ? (w.max_vtheta - w.min_vtheta) / (params.vtheta_samples - 1) : 0.0;
  return w;
}

void sampleVelocities(const VelocityWindow& w, const DwaParams& params,
                      const DwaFixedConfig& config, std::vector<VelocitySample>& out) {
  out.clear();
  const int turns = params.vtheta_samples - 1;
  const bool full = config.sampling == DwaSampling::kFullWindow;
  const double full_step = turns > 1 ? (w.max_vtheta - w.min_vtheta) / (turns - 1) : 0.0;
  double vx = w.min_vx;
  for (int i = 0; i < params.vx_samples; ++i) {
    out.push_back({vx, 0.0, false, 0.0});
    double vth = w.min_vtheta;
    for (int j = 0; j < turns; ++j) {
      if (full) vth = w.min_vtheta + j * full_step;
      out.push_back({vx, vth, false, vth});
      vth += w.dvtheta;
    }
    vx += w.dvx;
  }
  double vth = w.min_vtheta;
  for (int i = 0; i < params.vtheta_samples; ++i) {
    const double limited = vth > 0 ? std::max(vth, config.min_in_place_vel_theta)
                                   : std::min(vth, -config.min_in_place_vel_theta);
    out.push_back({0.0, limited, true, vth});
    vth += w.dvtheta;
  }
}

}  // namespace appld::dwa
