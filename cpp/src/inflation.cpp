#include "appld/inflation.hpp"

#include <cmath>
#include <string>

namespace appld {

namespace {
constexpr double kMaxRadiusCells = 65536.0;
}  // namespace

InflationModel::InflationModel(const InflationParams& params, double resolution)
    : params_(params), resolution_(resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw Error("inflation: resolution must be positive");
  }
  if (!(params.inflation_radius >= 0.0) || !std::isfinite(params.inflation_radius)) {
    throw Error("inflation: inflation_radius must be a finite number >= 0");
  }
  // The radius in cells becomes an int and the blocked-cell search walks its square: past
  // 2^16 cells the cast overflows or the walk takes for ever (a resolution of 1e-300).
  if (params.inflation_radius / resolution > kMaxRadiusCells) {
    throw Error("inflation: inflation_radius " + std::to_string(params.inflation_radius) +
                " m spans more than 65536 cells at resolution " + std::to_string(resolution));
  }
  inv_resolution_ = 1.0 / resolution;
  // Costmap2D::cellDistance: ceil of the radius in cells, no tolerance (0.30 / 0.05 is
  // 5.999999999999999 in doubles and still gives 6).
  cell_radius_ = static_cast<int>(std::ceil(params.inflation_radius / resolution));
  max_squared_cells_ = static_cast<double>(cell_radius_) * cell_radius_;
  // cost() rounds the squared cell distance, so every d past the rounding boundary
  // above the last inflated ring costs 0; the margin covers the rounding of d / res.
  cutoff_ = std::sqrt(max_squared_cells_ + 0.5) * resolution * (1.0 + 1e-9);
}

std::uint8_t InflationModel::costAtCells(double cells) const {
  const double d = cells * resolution_;
  if (d <= params_.inscribed_radius) return kInscribedCost;
  const double factor = std::exp(-params_.cost_scaling_factor * (d - params_.inscribed_radius));
  return static_cast<std::uint8_t>((kInscribedCost - 1) * factor);
}

}  // namespace appld
