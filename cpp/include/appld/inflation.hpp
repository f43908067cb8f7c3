// costmap_2d's inflation cost as a function of the distance to the nearest lethal
// cell. The cost is monotone in that distance, so a frame's distance field can be
// computed once and priced for any inflation_radius.
#pragma once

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

  // Cost of a cell whose centre is `d` metres from the nearest lethal cell's centre:
  // 254 at d = 0; 0 beyond the inflation radius (rounded up to whole cells, as
  // costmap_2d does); within it, 253 up to the inscribed radius and
  // 252*exp(-k(d - r_in)) beyond. An inflation radius below the inscribed radius
  // leaves cells past it at 0, as costmap_2d's inflation never reaches them.
  std::uint8_t cost(double d) const {
    if (d <= 0.0) return kLethalCost;
    if (d > cutoff_) return kFreeCost;
    if (d <= params_.inscribed_radius + kDistanceTolerance) return kInscribedCost;
    return decayCost(d);
  }
  // Distance beyond which every cost is zero.
  double cutoff() const { return cutoff_; }
  const InflationParams& params() const { return params_; }

 private:
  std::uint8_t decayCost(double d) const;

  InflationParams params_;
  double cutoff_;
};

}  // namespace appld
