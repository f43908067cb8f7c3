#include "appld/dwb/dwb_config.hpp"

#include "../param_table.hpp"

namespace appld::dwb {

namespace {

// Defaults: nav2_params.yaml's FollowPath block and local costmap. Bounds: speeds from a
// creeping to a fast indoor base; sample counts from DWB's least useful grid (3) to
// about three times the defaults; horizons of 0.5-4 s. BaseObstacle.scale stays above
// 0 because DWBLocalPlanner skips a critic of scale 0 entirely, its legality check
// included, so 0 would let a tuned robot drive through obstacles. The other scales may
// reach 0 (that critic then has no say); 100 is about three times the defaults.
constexpr ParamField<DwbParams> kFields[] = {
    realParam("max_vel_x", &DwbParams::max_vel_x, 0.26, 0.1, 2.0),
    realParam("max_vel_theta", &DwbParams::max_vel_theta, 1.0, 0.3, 3.14),
    intParam("vx_samples", &DwbParams::vx_samples, 20, 3, 40),
    intParam("vtheta_samples", &DwbParams::vtheta_samples, 20, 3, 60),
    realParam("sim_time", &DwbParams::sim_time, 1.7, 0.5, 4.0),
    realParam("BaseObstacle.scale", &DwbParams::base_obstacle_scale, 0.02, 0.001, 1.0),
    realParam("PathAlign.scale", &DwbParams::path_align_scale, 32.0, 0.0, 100.0),
    realParam("PathDist.scale", &DwbParams::path_dist_scale, 32.0, 0.0, 100.0),
    realParam("GoalAlign.scale", &DwbParams::goal_align_scale, 24.0, 0.0, 100.0),
    realParam("GoalDist.scale", &DwbParams::goal_dist_scale, 24.0, 0.0, 100.0),
    realParam("inflation_radius", &DwbParams::inflation_radius, 0.70, 0.1, 1.5),
};

}  // namespace

DwbParams::DwbParams() { assignDefaults(*this, kFields); }

const std::vector<ParamSpec>& dwbParamSpec() {
  static const std::vector<ParamSpec> spec = specOf(kFields);
  return spec;
}

DwbParams DwbParams::fromVector(const std::vector<double>& values) {
  return fromValues(kFields, dwbParamSpec(), values);
}

DwbParams DwbParams::fromVector(const std::vector<double>& values,
                                const std::vector<ParamSpec>& spec) {
  return fromValues(kFields, spec, values);
}

std::vector<double> DwbParams::toVector() const { return fieldValues(*this, kFields); }

}  // namespace appld::dwb
