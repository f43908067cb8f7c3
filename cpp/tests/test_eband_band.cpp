#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "appld/eband/elastic_band.hpp"
#include "appld/footprint.hpp"
#include "scenes.hpp"

using appld::Point2;
using appld::eband::BandOptimizer;
using appld::eband::Bubble;
using appld::eband::BubbleSizer;
using appld::eband::EbandFixedConfig;

namespace {

const double kCircumscribed = appld::Footprint::circle(0.3).circumscribedRadius();

BubbleSizer sizerFor(double weight = 10.0) {
  const EbandFixedConfig c;
  const appld::InflationModel infl(
      {appld::Footprint::circle(0.3).inscribedRadius(), c.inflation_radius, c.cost_scaling_factor},
      0.05);
  return BubbleSizer(infl, weight);
}

std::vector<Bubble> bubblesAlong(const std::vector<Point2>& pts, const BandOptimizer& opt) {
  std::vector<Bubble> band;
  for (const Point2& p : pts) band.push_back({p, opt.expansion(p)});
  return band;
}

// Dense polyline through the corners, 0.05 m apart, like a grid planner's path.
std::vector<Point2> polyline(const std::vector<Point2>& corners) {
  std::vector<Point2> out;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    const Point2 a = corners[i], b = corners[i + 1];
    const int n = static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / 0.05));
    for (int k = 0; k < n; ++k)
      out.push_back({a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n});
  }
  out.push_back(corners.back());
  return out;
}

}  // namespace

TEST(BubbleSizer, CostToExpansion) {
  const BubbleSizer s = sizerFor(10.0);
  EXPECT_NEAR(s.expansionForCost(0), std::log(252.0) / 10.0, 1e-12);  // free: clamped to cost 1
  EXPECT_NEAR(s.maxExpansion(), std::log(252.0) / 10.0, 1e-12);
  EXPECT_EQ(s.expansionForCost(253), 0.0);
  EXPECT_EQ(s.expansionForCost(254), 0.0);
  EXPECT_NEAR(s.expansionForCost(100), -std::log(100.0 / 252.0) / 10.0, 1e-12);
  const BubbleSizer s20 = sizerFor(20.0);
  EXPECT_NEAR(s20.expansionForCost(100), s.expansionForCost(100) / 2.0, 1e-12);

  // With costmap_weight = cost_scaling_factor the expansion is the clearance beyond the
  // inscribed radius, up to the uint8 rounding of the cost.
  const auto map = scenes::costmap([](double x, double) { return x > 1.0; });
  const double r_in = appld::Footprint::circle(0.3).inscribedRadius();
  const double e = s.expansion(map, {0.575, 0.025});  // cell centre 0.45 m from the wall cells
  EXPECT_NEAR(e, 0.45 - r_in, 0.01);
  EXPECT_EQ(s.expansion(map, {0.9, 0.0}), 0.0);                // inscribed
  EXPECT_EQ(s.expansion(map, {50.0, 0.0}), s.maxExpansion());  // outside the grid: cost 1
}

TEST(EbandBand, RefineThinsDensePathAndFillsSparseOne) {
  const auto map = scenes::costmap([](double, double) { return false; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  auto dense = bubblesAlong(polyline({{-2, 0}, {2, 0}}), opt);
  ASSERT_TRUE(opt.refine(dense));
  EXPECT_LT(dense.size(), 20u);
  for (std::size_t i = 1; i < dense.size(); ++i) EXPECT_TRUE(opt.overlap(dense[i - 1], dense[i]));

  auto sparse = bubblesAlong({{-2, 0}, {2, 0}}, opt);
  ASSERT_TRUE(opt.refine(sparse));
  EXPECT_GT(sparse.size(), 2u);
  for (std::size_t i = 1; i < sparse.size(); ++i)
    EXPECT_TRUE(opt.overlap(sparse[i - 1], sparse[i]));
}

TEST(EbandBand, GapThroughWallCannotBeFilled) {
  const auto map = scenes::costmap([](double x, double) { return std::fabs(x) < 0.05; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  auto band = bubblesAlong({{-2, 0}, {2, 0}}, opt);
  EXPECT_FALSE(opt.refine(band));
  EXPECT_NE(std::string(opt.failure()).find("gap"), std::string::npos);
}

TEST(EbandBand, OptimisationPushesBubbleAwayFromObstacle) {
  // A post just left of a straight path; the band should bend right, away from it.
  const Point2 post{0.0, 0.5};
  const auto map =
      scenes::costmap([&](double x, double y) { return std::hypot(x - post.x, y - post.y) < 0.1; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  auto band = bubblesAlong(polyline({{-2, 0}, {2, 0}}), opt);
  ASSERT_TRUE(opt.refine(band));
  auto closest = [&](const std::vector<Bubble>& b) {
    double best = 1e9;
    for (const Bubble& q : b)
      best = std::min(best, std::hypot(q.center.x - post.x, q.center.y - post.y));
    return best;
  };
  const double before = closest(band);
  for (int cycle = 0; cycle < 3; ++cycle) ASSERT_TRUE(opt.optimize(band)) << opt.failure();
  const double after = closest(band);
  EXPECT_GT(after, before + 0.02) << "before " << before << " after " << after;
  // The bubbles near the post moved to negative y, and every bubble is in free space.
  double min_y = 0.0;
  for (const Bubble& q : band) {
    if (std::fabs(q.center.x) < 0.4) min_y = std::min(min_y, q.center.y);
    EXPECT_GT(q.expansion, config.eband_tiny_bubble_expansion);
    EXPECT_GT(opt.expansion(q.center), 0.0);
  }
  EXPECT_LT(min_y, -0.02);
  EXPECT_GT(opt.work().passes, 0);
  EXPECT_GT(opt.work().bubble_updates, 0);
}

TEST(EbandBand, ContractsDetourInFreeSpace) {
  const auto map = scenes::costmap([](double, double) { return false; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  auto band = bubblesAlong(polyline({{-2, 0}, {0, 1.2}, {2, 0}}), opt);
  ASSERT_TRUE(opt.refine(band));
  auto height = [](const std::vector<Bubble>& b) {
    double h = 0.0;
    for (const Bubble& q : b) h = std::max(h, std::fabs(q.center.y));
    return h;
  };
  const double before = height(band);
  ASSERT_GT(before, 1.0);
  for (int cycle = 0; cycle < 3; ++cycle) ASSERT_TRUE(opt.optimize(band)) << opt.failure();
  const double after = height(band);
  EXPECT_LT(after, 0.6 * before) << "before " << before << " after " << after;
  // The fixed ends stay put.
  EXPECT_NEAR(band.front().center.x, -2.0, 1e-12);
  EXPECT_NEAR(band.back().center.x, 2.0, 1e-12);
}

TEST(EbandBand, ConnectFrontPrunesPassedBubbles) {
  const auto map = scenes::costmap([](double, double) { return false; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  auto band = bubblesAlong(polyline({{-2, 0}, {2, 0}}), opt);
  ASSERT_TRUE(opt.refine(band));
  const std::size_t n = band.size();
  const Bubble robot{{0.0, 0.05}, opt.expansion({0.0, 0.05}), 0.0};
  ASSERT_TRUE(opt.connectFront(band, robot));
  EXPECT_NEAR(band.front().center.x, 0.0, 1e-12);
  EXPECT_LT(band.size(), n);
  for (std::size_t i = 1; i < band.size(); ++i) EXPECT_GT(band[i].center.x, -0.8);
}
