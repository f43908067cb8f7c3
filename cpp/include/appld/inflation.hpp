// costmap_2d's inflation cost as a function of the distance to the nearest lethal
// cell. The cost is monotone in that distance, so a frame's distance field can be
// computed once and priced for any inflation_radius.
#pragma once

#include <cmath>
#include <cstdint>

#include "appld/types.hpp"

namespace appld {

constexpr std::uint8_t kLethalCost = 254;
constexpr std::uint8_t kInscribedCost = 253;
constexpr std::uint8_t kFreeCost = 0;
// Distances come from a float field: a cell exactly on the inscribed radius must
// count as inscribed despite float rounding.
constexpr double kDistanceTolerance = 1e-6;

struct InflationParams {
  double inscribed_radius = 0.265;
  double inflation_radius = 0.30;
  double cost_scaling_factor = 10.0;
};

class APPLD_API InflationModel {
 public:
  InflationModel(const InflationParams& params, double resolution);

  // Cost of a cell whose centre is `d` metres from the nearest lethal cell's centre,
  // as costmap_2d's InflationLayer prices it. Cell centres lie sqrt(n) cells apart
  // (n = dx^2 + dy^2, integers), and `d` is read as the nearest such distance, so a
  // float field's rounding never moves a cell across a threshold. A cell is inflated
  // when sqrt(n) <= the radius in whole cells, ceil(inflation_radius / resolution)
  // (Costmap2D::cellDistance); it then costs 253 while sqrt(n) * resolution <=
  // inscribed_radius, else (uint8) 252 * exp(-k (sqrt(n) * resolution - r_in))
  // (InflationLayer::computeCost). 254 at d = 0; 0 for cells beyond the radius, and
  // for every cell but the lethal ones when the radius is 0 cells.
  std::uint8_t cost(double d) const {
    if (d <= 0.0) return kLethalCost;
    const double cells = d * inv_resolution_;
    const double n = std::floor(cells * cells + 0.5);
    if (n > max_squared_cells_) return kFreeCost;
    return costAtCells(std::sqrt(n < 1.0 ? 1.0 : n));
  }
  // Distance beyond which every cost is zero: between the last inflated ring and the
  // next grid distance.
  double cutoff() const { return cutoff_; }
  // The inflation radius in whole cells, as costmap_2d rounds it.
  int cellRadius() const { return cell_radius_; }
  double resolution() const { return resolution_; }
  const InflationParams& params() const { return params_; }

 private:
  std::uint8_t costAtCells(double cells) const;

  InflationParams params_;
  double resolution_;
  double inv_resolution_;
  int cell_radius_;
  double max_squared_cells_;
  double cutoff_;
};

}  // namespace appld
