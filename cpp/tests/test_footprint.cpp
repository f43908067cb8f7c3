#include <gtest/gtest.h>

#include <cmath>

#include "appld/footprint.hpp"

TEST(Footprint, JackalPaddedRadii) {
  const appld::Footprint fp = appld::Footprint::jackal();
  EXPECT_NEAR(fp.inscribedRadius(), 0.265, 1e-12);
  EXPECT_NEAR(fp.circumscribedRadius(), std::hypot(0.31, 0.265), 1e-12);
  EXPECT_TRUE(fp.contains({0.30, 0.26}));
  EXPECT_FALSE(fp.contains({0.32, 0.0}));
}

TEST(Footprint, PlacedAtPose) {
  const appld::Footprint fp = appld::Footprint::jackal();
  const auto v = fp.at({1.0, 2.0, M_PI / 2});
  // (0.31, 0.265) rotated by 90 degrees is (-0.265, 0.31).
  EXPECT_NEAR(v[0].x, 1.0 - 0.265, 1e-12);
  EXPECT_NEAR(v[0].y, 2.0 + 0.31, 1e-12);
}

TEST(Footprint, RejectsDegeneratePolygons) {
  EXPECT_THROW(appld::Footprint({{0, 0}, {1, 0}}), appld::Error);
  EXPECT_THROW(appld::Footprint({{1, 1}, {2, 1}, {2, 2}}), appld::Error);  // centre outside
}
