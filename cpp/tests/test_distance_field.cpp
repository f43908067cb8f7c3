#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "appld/distance_field.hpp"

TEST(DistanceField, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const int w = 23 + trial * 3, h = 17 + trial;
    std::vector<std::uint8_t> lethal(w * h, 0);
    std::bernoulli_distribution occ(0.04 + 0.03 * trial);
    for (auto& c : lethal) c = occ(rng) ? 1 : 0;
    lethal[5] = 1;
    const double res = 0.05;
    const auto d = appld::distanceField(lethal, w, h, res);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        double best = std::numeric_limits<double>::infinity();
        for (int yy = 0; yy < h; ++yy)
          for (int xx = 0; xx < w; ++xx)
            if (lethal[yy * w + xx]) best = std::min(best, std::hypot(x - xx, y - yy) * res);
        ASSERT_NEAR(d[y * w + x], best, 1e-4) << "cell " << x << "," << y;
      }
    }
  }
}

TEST(DistanceField, NoObstacleIsInfinite) {
  std::vector<std::uint8_t> lethal(100, 0);
  const auto d = appld::distanceField(lethal, 10, 10, 0.05);
  for (float v : d) EXPECT_TRUE(std::isinf(v));
}

TEST(DistanceField, SizeMismatchIsAnError) {
  std::vector<std::uint8_t> lethal(99, 0);
  EXPECT_THROW(appld::distanceField(lethal, 10, 10, 0.05), appld::Error);
}
