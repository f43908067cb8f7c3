#include "appld/inflation.hpp"

#include <cmath>

namespace appld {

InflationModel::InflationModel(const InflationParams& params, double resolution) : params_(params) {
  if (!(resolution > 0.0)) throw Error("inflation: resolution must be positive");
  if (!(params.inflation_radius >= 0.0) || !std::isfinite(params.inflation_radius)) {
    throw Error("inflation: inflation_radius must be a finite number >= 0");
  }
  // costmap_2d inflates every cell within cellDistance(inflation_radius), which
  // rounds up to whole cells; the epsilon keeps 0.30 / 0.05 at 6 cells, not 7.
  cutoff_ = std::ceil(params.inflation_radius / resolution - 1e-9) * resolution;
}

std::uint8_t InflationModel::decayCost(double d) const {
  const double factor = std::exp(-params_.cost_scaling_factor * (d - params_.inscribed_radius));
  return static_cast<std::uint8_t>((kInscribedCost - 1) * factor);
}

}  // namespace appld
