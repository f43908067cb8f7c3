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

// Hand-worked from eband's calcInternalForces / calcBubbleDifference /
// suppressTangentialForces, r_c = 0.3, internal gain 1, free space (no external force):
// prev (0, 0), bubble (1, 0.5), next (2, 0), planar distances sqrt(1.25).
// All headings 0: f = ((-1 + 1), (-0.5 - 0.5), 0) / sqrt(1.25) = (0, -0.894427, 0), normal
// to the neighbour difference (-2, 0, 0).
// Next bubble turned to 1 rad: its difference gains a torque 0.3 / sqrt(1.25) = 0.268328,
// and the neighbour difference becomes (-2, 0, -0.3); projecting removes
// (f . d / d . d) d = (-0.0804984 / 4.09) d, leaving (-0.0393635, -0.894427, 0.262424):
// the heading alone gives the force an x component.
TEST(EbandBand, BubbleHeadingsChangeTheNormalForce) {
  const auto map = scenes::costmap([](double, double) { return false; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  ASSERT_NEAR(kCircumscribed, 0.3, 1e-12);
  const double e = sizer.maxExpansion();
  std::vector<Bubble> band = {{{0, 0}, e, 0.0}, {{1, 0.5}, e, 0.0}, {{2, 0}, e, 0.0}};
  const auto ext = opt.externalForce(band[1]);
  ASSERT_EQ(ext.x, 0.0);
  ASSERT_EQ(ext.y, 0.0);
  EXPECT_EQ(ext.torque, 0.0);  // eband's external torque is always zero

  const auto flat = opt.forceAt(band, 1, band[1]);
  EXPECT_NEAR(flat.x, 0.0, 1e-12);
  EXPECT_NEAR(flat.y, -0.8944271910, 1e-9);
  EXPECT_NEAR(flat.torque, 0.0, 1e-12);

  band[2].theta = 1.0;
  const auto internal = opt.internalForce(band, 1, band[1]);
  EXPECT_NEAR(internal.torque, 0.3 / std::sqrt(1.25), 1e-12);
  const auto turned = opt.forceAt(band, 1, band[1]);
  EXPECT_NEAR(turned.x, -0.0393635439, 1e-9);
  EXPECT_NEAR(turned.y, -0.8944271910, 1e-9);
  EXPECT_NEAR(turned.torque, 0.2624236257, 1e-9);

  // The previous bubble at 0.4 rad as well: torque (0.4 * 0.3 + 0.3) / sqrt(1.25) before
  // the projection on (-2, 0, -0.18).
  band[0].theta = 0.4;
  const auto both = opt.forceAt(band, 1, band[1]);
  EXPECT_NEAR(both.x, -0.0335376925, 1e-9);
  EXPECT_NEAR(both.torque, 0.3726410279, 1e-9);
}

TEST(EbandBand, ForceStepTurnsTheBubbleTowardItsNeighbours) {
  const auto map = scenes::costmap([](double, double) { return false; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  const double e = sizer.maxExpansion();
  // A straight band whose middle bubble alone is turned: only the torque acts on it.
  std::vector<Bubble> band = {{{0, 0}, e, 0.0}, {{0.5, 0}, e, 0.6}, {{1.0, 0}, e, 0.0}};
  const auto f = opt.forceAt(band, 1, band[1]);
  EXPECT_NEAR(f.x, 0.0, 1e-12);
  EXPECT_NEAR(f.y, 0.0, 1e-12);
  EXPECT_NEAR(f.torque, 2.0 * -0.6 * 0.3 / 0.5, 1e-12);
  opt.modify(band);
  // The position stays; the heading turns. Torque -1.2 theta, step e / r_c = 1.8431 times
  // it. Forward visit: 0.6 - 1.3271 = -0.7271 reverses the torque with |0.8725| > 0.75 *
  // 0.72, so the equilibrium search starts at half the step: -0.06353, whose torque
  // 0.0762 points back too but is no overshoot (< 0.75 * 0.72), so it stays there.
  // Backward visit: -0.06353 + 1.8431 * 0.0762 = 0.07699, torque -0.0924 below the
  // significant force 0.15: accepted.
  EXPECT_NEAR(band[1].center.x, 0.5, 1e-12);
  EXPECT_NEAR(band[1].center.y, 0.0, 1e-12);
  EXPECT_NEAR(band[1].theta, 0.0769856581, 1e-9);
}

// The overshoot test of eband's applyForces / moveApproximateEquilibrium: the force
// after the move must point back (3-D dot product < 0) and exceed 0.75 of the old one
// and 0.15. eband measures the old force as sqrt(fx^2 + fx^2 + tz^2).
TEST(EbandBand, OvershootTestUsesEbandsOldForceNorm) {
  const auto map = scenes::costmap([](double, double) { return false; });
  const BubbleSizer sizer = sizerFor();
  EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  // |fy| != |fx|: eband's norm sqrt(0.02) = 0.1414 -> threshold 0.106 < 0.2: overshoot;
  // the true norm 0.5099 -> threshold 0.382 > 0.2: no overshoot.
  const appld::eband::BandForce before{0.1, 0.5, 0.0};
  const appld::eband::BandForce after{-0.2, 0.0, 0.0};
  EXPECT_NEAR(opt.oldForceNorm(before), std::sqrt(0.02), 1e-15);
  EXPECT_TRUE(opt.overshoots(before, after));
  // The torque counts in both the zero crossing and the norms: the planar parts agree in
  // sign (0.1 * 0.05 > 0) but the torques reverse, dot = 0.005 - 0.12 < 0; |after| =
  // 0.4031 > 0.75 * sqrt(0.01 + 0.01 + 0.09) = 0.2487.
  EXPECT_TRUE(opt.overshoots({0.1, 0.0, 0.3}, {0.05, 0.0, -0.4}));
  EXPECT_FALSE(opt.overshoots({0.1, 0.0, 0.3}, {0.05, 0.0, 0.4}));
  // Below the significant force 0.15 nothing counts as an overshoot.
  EXPECT_FALSE(opt.overshoots({0.1, 0.0, 0.0}, {-0.14, 0.0, 0.0}));

  config.true_overshoot_norm = true;
  BandOptimizer fixed(config, sizer, map, 1.0, 2.0, kCircumscribed);
  EXPECT_NEAR(fixed.oldForceNorm(before), std::sqrt(0.26), 1e-15);
  EXPECT_FALSE(fixed.overshoots(before, after));
}

// eband's optimizeBand writes each expansion into the band until a bubble is found in
// collision (that one keeps its old value), and refineBand hands back nothing on failure.
TEST(EbandBand, FailedOptimisationLeavesTheBandAsEbandDoes) {
  const auto map = scenes::costmap([](double x, double) { return std::fabs(x) < 0.05; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  std::vector<Bubble> band = {{{-2, 0}, 0.123, 0.0}, {{0, 0}, 0.123, 0.0}, {{2, 0}, 0.123, 0.0}};
  EXPECT_FALSE(opt.optimize(band));
  ASSERT_EQ(band.size(), 3u);
  EXPECT_NEAR(band[0].expansion, sizer.maxExpansion(), 1e-12);
  EXPECT_EQ(band[1].expansion, 0.123);
  EXPECT_EQ(band[2].expansion, 0.123);

  std::vector<Bubble> gap = {{{-2, 0}, opt.expansion({-2, 0}), 0.0},
                             {{2, 0}, opt.expansion({2, 0}), 0.0}};
  const auto copy = gap;
  EXPECT_FALSE(opt.refine(gap));
  ASSERT_EQ(gap.size(), copy.size());
  EXPECT_EQ(gap[1].center.x, copy[1].center.x);
}

TEST(EbandBand, GapFillingInterpolatesHeadings) {
  const auto map = scenes::costmap([](double, double) { return false; });
  const BubbleSizer sizer = sizerFor();
  const EbandFixedConfig config;
  BandOptimizer opt(config, sizer, map, 1.0, 2.0, kCircumscribed);
  const double e = sizer.maxExpansion();
  // 1.5 m apart (more than 0.7 * 2e = 0.774): one midpoint, its heading halfway round the
  // short way, from 3.0 to -3.0 rad through pi.
  std::vector<Bubble> band = {{{0, 0}, e, 3.0}, {{1.5, 0}, e, -3.0}};
  ASSERT_TRUE(opt.refine(band));
  ASSERT_EQ(band.size(), 3u);
  EXPECT_NEAR(band[1].center.x, 0.75, 1e-12);
  EXPECT_NEAR(std::fabs(band[1].theta), M_PI, 1e-12);
}
