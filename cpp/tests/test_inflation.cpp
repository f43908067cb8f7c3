#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/footprint.hpp"
#include "appld/inflation.hpp"

using appld::InflationModel;

namespace {

// A 32 x 32 grid at 0.05 m with one lethal cell at (1, 1): every other cell's distance
// field value is an exact grid distance from it, in the field's float rounding.
appld::Costmap oneLethalCell() {
  std::vector<std::uint8_t> cells(32 * 32, 0);
  cells[1 * 32 + 1] = 1;
  return appld::Costmap(cells, 32, 32, 0.05, {0.0, 0.0});
}

// costmap_2d's rule, written from InflationLayer: a cell (dx, dy) cells from its
// source obstacle is inflated when hypot(dx, dy) <= ceil(inflation_radius / res), and
// then costs computeCost(hypot(dx, dy)).
int costmap2dCost(int dx, int dy, double inscribed, double inflation, double res) {
  const double cells = std::hypot(dx, dy);
  if (cells == 0) return 254;
  if (cells > std::ceil(inflation / res)) return 0;
  if (cells * res <= inscribed) return 253;
  return static_cast<unsigned char>(252 * std::exp(-10.0 * (cells * res - inscribed)));
}

}  // namespace

TEST(Inflation, HandWorkedCosts) {
  const InflationModel m({0.265, 0.30, 10.0}, 0.05);
  EXPECT_EQ(m.cost(0.0), 254);
  EXPECT_EQ(m.cost(0.05), 253);
  EXPECT_EQ(m.cost(0.265), 253);
  // 252 * exp(-10 * (0.30 - 0.265)) = 177.58 -> 177 (truncated like costmap_2d)
  EXPECT_EQ(m.cost(0.30), 177);
  // 252 * exp(-10 * (0.2828 - 0.265)) = 210.7 -> 210
  EXPECT_EQ(m.cost(0.28284271), 210);
  EXPECT_EQ(m.cost(0.35), 0);
  EXPECT_EQ(m.cost(5.0), 0);
}

TEST(Inflation, RadiusRoundsUpToWholeCellsLikeCostmap2d) {
  const InflationModel m({0.265, 0.33, 10.0}, 0.05);
  EXPECT_EQ(m.cellRadius(), 7);
  // 252 * exp(-10 * 0.085) = 107.7 -> 107
  EXPECT_EQ(m.cost(0.35), 107);
  EXPECT_EQ(m.cost(0.40), 0);
}

TEST(Inflation, RadiusBelowInscribedLeavesOuterCellsFree) {
  const InflationModel m({0.265, 0.10, 10.0}, 0.05);
  EXPECT_EQ(m.cost(0.05), 253);
  EXPECT_EQ(m.cost(0.10), 253);
  EXPECT_EQ(m.cost(0.15), 0);
}

TEST(Inflation, MonotoneInDistance) {
  const InflationModel m({0.2, 0.6, 10.0}, 0.05);
  int prev = 255;
  for (double d = 0.0; d < 1.0; d += 0.01) {
    const int c = m.cost(d);
    EXPECT_LE(c, prev);
    prev = c;
  }
}

TEST(Inflation, RejectsBadRadius) {
  EXPECT_THROW(InflationModel({0.2, -1.0, 10.0}, 0.05), appld::Error);
  EXPECT_THROW(InflationModel({0.2, 0.3, 10.0}, 0.0), appld::Error);
  // 0.3 m at 1e-300 m per cell: the radius in cells overflowed int and the blocked-cell
  // search that follows never ended.
  EXPECT_THROW(InflationModel({0.2, 0.3, 10.0}, 1e-300), appld::Error);
  EXPECT_EQ(InflationModel({0.2, 0.3, 10.0}, 1e-4).cellRadius(), 3000);
}

TEST(Inflation, RingAtTheRadiusIsInflatedLikeCostmap2d) {
  // The Jackal's padded footprint (+-0.31 m x +-0.265 m) has an inscribed radius of
  // 0.265 m; by hand, 252 * exp(-10 * (0.30 - 0.265)) = 252 * 0.70469 = 177.58 -> 177.
  const double r_in = appld::Footprint::jackal().inscribedRadius();
  EXPECT_NEAR(r_in, 0.265, 1e-12);
  const appld::Costmap map = oneLethalCell();
  const InflationModel m({r_in, 0.30, 10.0}, 0.05);
  EXPECT_EQ(m.cellRadius(), 6);
  // The ring 6 cells out along either axis: the float field holds 6 * 0.05f, which is
  // above the double 0.30, yet costmap_2d inflates that cell.
  EXPECT_GT(map.distanceAt(7, 1), 0.30);
  EXPECT_EQ(m.cost(map.distanceAt(7, 1)), 177);
  EXPECT_EQ(m.cost(map.distanceAt(1, 7)), 177);
  // sqrt(37) cells is past the 6-cell radius.
  EXPECT_EQ(m.cost(map.distanceAt(7, 2)), 0);
  EXPECT_EQ(m.cost(map.distanceAt(8, 1)), 0);
}

TEST(Inflation, RingAtASmallRadiusIsInscribed) {
  // With inflation_radius <= 0.25 the last ring lies inside the inscribed radius, so
  // it costs 253 (k cells out, k * 0.05 <= 0.265).
  const appld::Costmap map = oneLethalCell();
  const double radii[] = {0.10, 0.15, 0.20, 0.25};
  for (int k = 2; k <= 5; ++k) {
    const InflationModel m({0.265, radii[k - 2], 10.0}, 0.05);
    EXPECT_EQ(m.cellRadius(), k);
    EXPECT_EQ(m.cost(map.distanceAt(1 + k, 1)), 253) << k << " cells";
    EXPECT_EQ(m.cost(map.distanceAt(1, 1 + k)), 253) << k << " cells";
    EXPECT_EQ(m.cost(map.distanceAt(2 + k, 1)), 0) << k << " cells";
  }
  // By hand: 8 cells 252 e^-1.35 = 65.3, 9 cells 252 e^-1.85 = 39.6, 11 cells
  // 252 e^-2.85 = 14.6, 12 cells 252 e^-3.35 = 8.8.
  const struct {
    double radius;
    int cells, cost;
  } expected[] = {{0.40, 8, 65}, {0.45, 9, 39}, {0.55, 11, 14}, {0.60, 12, 8}};
  for (const auto& e : expected) {
    const InflationModel m({0.265, e.radius, 10.0}, 0.05);
    EXPECT_EQ(m.cellRadius(), e.cells);
    EXPECT_EQ(m.cost(map.distanceAt(1 + e.cells, 1)), e.cost) << e.cells << " cells";
  }
}

TEST(Inflation, CellRadiusIsCeilWithoutTolerance) {
  // cellDistance takes ceil(r / res) as it comes: 3 * 0.05 is 0.15000000000000002 in
  // doubles, 3.0000000000000004 cells, so 4; the literal 0.15 is 2.9999999999999996, so 3.
  EXPECT_EQ(InflationModel({0.265, 3 * 0.05, 10.0}, 0.05).cellRadius(), 4);
  EXPECT_EQ(InflationModel({0.265, 0.15, 10.0}, 0.05).cellRadius(), 3);
  EXPECT_EQ(InflationModel({0.265, 0.0, 10.0}, 0.05).cellRadius(), 0);
}

TEST(Inflation, EveryOffsetMatchesCostmap2d) {
  const appld::Costmap map = oneLethalCell();
  int inflated = 0;
  for (double radius :
       {0.0, 0.1, 0.15, 0.2, 0.25, 0.3, 0.33, 0.35, 0.4, 0.42, 0.45, 0.5, 0.55, 0.6}) {
    const InflationModel m({0.265, radius, 10.0}, 0.05);
    for (int dy = 0; dy <= 14; ++dy) {
      for (int dx = 0; dx <= 14; ++dx) {
        const float d = map.distanceAt(1 + dx, 1 + dy);
        const int want = costmap2dCost(dx, dy, 0.265, radius, 0.05);
        // Radius 0: costmap_2d skips inflation altogether.
        EXPECT_EQ(m.cost(d), radius == 0.0 && want != 254 ? 0 : want)
            << "radius " << radius << " offset " << dx << "," << dy;
        if (want != 0 && want != 254) {
          EXPECT_LE(d, m.cutoff());
          ++inflated;
        }
      }
    }
  }
  EXPECT_GT(inflated, 500);
}
