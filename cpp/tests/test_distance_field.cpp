#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "appld/distance_field.hpp"
#include "reference_distance_field.hpp"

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

TEST(DistanceField, BitIdenticalToOpenCvExactTransform) {
  std::mt19937 rng(11);
  const double densities[] = {0.0002, 0.002, 0.02, 0.2, 0.7};
  for (int trial = 0; trial < 40; ++trial) {
    const int w = trial < 20 ? 200 : 1 + static_cast<int>(rng() % 300);
    const int h = trial < 20 ? 200 : 1 + static_cast<int>(rng() % 300);
    std::vector<std::uint8_t> lethal(static_cast<std::size_t>(w) * h, 0);
    std::bernoulli_distribution occ(densities[trial % 5]);
    for (auto& c : lethal) c = occ(rng) ? 1 : 0;
    lethal[rng() % lethal.size()] = 1;
    const double res = trial % 2 ? 0.05 : 0.1;
    const auto mine = appld::distanceField(lethal, w, h, res);
    const auto ref = appld_reference::openCvField(lethal, w, h, res);
    for (std::size_t i = 0; i < mine.size(); ++i) {
      std::uint32_t a, b;
      std::memcpy(&a, &mine[i], sizeof a);
      std::memcpy(&b, &ref[i], sizeof b);
      ASSERT_EQ(a, b) << "trial " << trial << " cell " << i << ": " << mine[i] << " vs " << ref[i];
    }
  }
}

TEST(DistanceField, ObstaclesInABandOfColumnsAsInARollingWindow) {
  // Lethal cells only within obstacle range of the window's centre: most columns hold none
  // and are left out of the row pass; the field must still be OpenCV's, bit for bit, also
  // beside the band and with a single live column.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 12; ++trial) {
    const int w = 200, h = 120 + 7 * trial;
    const int lo = trial == 0 ? 99 : 100 - 4 * trial, hi = trial == 0 ? 99 : 100 + 3 * trial;
    std::vector<std::uint8_t> lethal(static_cast<std::size_t>(w) * h, 0);
    std::bernoulli_distribution occ(0.03);
    for (int y = 0; y < h; ++y)
      for (int x = lo; x <= hi; ++x) lethal[static_cast<std::size_t>(y) * w + x] = occ(rng);
    lethal[static_cast<std::size_t>(h / 2) * w + lo] = 1;
    const auto mine = appld::distanceField(lethal, w, h, 0.05);
    const auto ref = appld_reference::openCvField(lethal, w, h, 0.05);
    for (std::size_t i = 0; i < mine.size(); ++i) {
      std::uint32_t a, b;
      std::memcpy(&a, &mine[i], sizeof a);
      std::memcpy(&b, &ref[i], sizeof b);
      ASSERT_EQ(a, b) << "trial " << trial << " cell " << i << ": " << mine[i] << " vs " << ref[i];
    }
  }
}
