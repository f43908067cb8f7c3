#include "appld/eband/bubble_sizer.hpp"

#include <cmath>

namespace appld::eband {

BubbleSizer::BubbleSizer(const InflationModel& inflation, double costmap_weight)
    : inflation_(inflation) {
  if (!(costmap_weight > 0.0) || !std::isfinite(costmap_weight)) {
    throw Error("bubble sizer: costmap_weight must be a positive finite number");
  }
  constexpr double kTop = kInscribedCost - 1;  // 252
  for (int c = 0; c < 256; ++c) {
    if (c == kInscribedCost || c == kLethalCost) {
      table_[static_cast<std::size_t>(c)] = 0.0;
    } else {
      // Free (0) and unknown (255, never produced here) count as the lowest cost, 1.
      const double cost = (c == 0 || c == 255) ? 1.0 : static_cast<double>(c);
      table_[static_cast<std::size_t>(c)] = -std::log(cost / kTop) / costmap_weight;
    }
  }
}

}  // namespace appld::eband
