#include <gtest/gtest.h>

#include "appld/inflation.hpp"

using appld::InflationModel;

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
  EXPECT_NEAR(m.cutoff(), 0.35, 1e-12);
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
}
