#include "appld/dwa/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>

namespace appld::dwa {

int TrajectoryGenerator::stepCount(double vx, double vtheta) const {
  const double linear = std::fabs(vx) * config_.sim_time / config_.sim_granularity;
  const double angular = std::fabs(vtheta) / config_.angular_sim_granularity;
  const int n = static_cast<int>(std::max(linear, angular) + 0.5);
  return n == 0 ? 1 : n;
}

}  // namespace appld::dwa
