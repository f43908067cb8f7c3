#include <gtest/gtest.h>

#include <cmath>

#include "appld/eband/eband_planner.hpp"
#include "scenes.hpp"

using appld::Point2;
using appld::Pose2D;
using appld::eband::EbandParams;
using appld::eband::EbandPlanner;

namespace {

std::vector<Point2> line(Point2 a, Point2 b, double step = 0.05) {
  std::vector<Point2> out;
  const int n = static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / step));
  for (int k = 0; k <= n; ++k)
    out.push_back({a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n});
  return out;
}

// A 1.6 m wide hallway along x.
bool hallway(double, double y) { return std::fabs(y) > 0.8; }

struct Scene {
  appld::Costmap map;
  std::vector<Point2> path;
  appld::Pose2D goal;
  appld::PlanningFrame view() const {
    appld::PlanningFrame f;
    f.costmap = &map;
    f.path = &path;
    f.goal = goal;
    return f;
  }
};

}  // namespace

TEST(EbandPlanner, RegisteredWithSpecAndExpertPreset) {
  const auto& spec = appld::plannerSpec("eband");
  ASSERT_EQ(spec.size(), 5u);
  EXPECT_EQ(spec[0].name, "max_vel_lin");
  EXPECT_EQ(spec[4].name, "costmap_weight");
  EXPECT_EQ(appld::defaultParams(spec), (std::vector<double>{0.75, 1.0, 1.0, 2.0, 10.0}));
  EXPECT_EQ(appld::eband::expertParams().toVector(),
            (std::vector<double>{0.5, 0.5, 3.0, 2.0, 15.0}));
  auto p = appld::makePlanner("eband");
  EXPECT_EQ(p->kind(), "eband");
  EXPECT_NO_THROW(p->setParams(appld::eband::expertParams().toVector()));
  EXPECT_NEAR(p->footprint().circumscribedRadius(), 0.3, 1e-12);
  const auto kinds = appld::plannerKinds();
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "eband"), kinds.end());
}

TEST(EbandPlanner, ParametersOutOfBoundsNameTheParameter) {
  EbandPlanner planner;
  const auto& spec = appld::eband::ebandParamSpec();
  for (std::size_t i = 0; i < spec.size(); ++i) {
    for (double bad : {spec[i].lower - 0.01, spec[i].upper + 0.01, std::nan("")}) {
      auto v = EbandParams().toVector();
      v[i] = bad;
      try {
        planner.setParams(v);
        FAIL() << "expected an error for " << spec[i].name;
      } catch (const appld::Error& e) {
        EXPECT_NE(std::string(e.what()).find(spec[i].name), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_THROW(planner.setParams({0.5}), appld::Error);
  EXPECT_EQ(planner.params(), EbandParams().toVector());
}

TEST(EbandPlanner, BadInputGivesZeroCommandAndReason) {
  Scene s{scenes::costmap(hallway), {}, {3.0, 0.0, 0.0}};
  EbandPlanner planner;
  auto expectRejected = [&](const appld::PlanResult& r, const char* what) {
    EXPECT_FALSE(r.valid) << what;
    EXPECT_EQ(r.cmd.v, 0.0) << what;
    EXPECT_EQ(r.cmd.omega, 0.0) << what;
    EXPECT_GT(std::string(r.reason).size(), 0u) << what;
  };
  // Empty path.
  auto r = planner.plan(s.view(), {0, 0, 0}, {0, 0});
  expectRejected(r, "empty path");
  EXPECT_STREQ(r.reason, "empty global path");
  // No path pointer, no costmap.
  appld::PlanningFrame f = s.view();
  f.path = nullptr;
  expectRejected(planner.plan(f, {0, 0, 0}, {0, 0}), "null path");
  f = s.view();
  f.costmap = nullptr;
  expectRejected(planner.plan(f, {0, 0, 0}, {0, 0}), "null costmap");
  // A path entirely outside the costmap.
  s.path = line({20, 20}, {30, 25});
  r = planner.plan(s.view(), {0, 0, 0}, {0, 0});
  expectRejected(r, "path outside");
  EXPECT_STREQ(r.reason, "global path does not enter the local costmap");
  // A path through a wall.
  Scene wall{scenes::costmap([](double x, double) { return std::fabs(x - 1.0) < 0.1; }),
             line({0, 0}, {3, 0}),
             {3.0, 0.0, 0.0}};
  expectRejected(planner.plan(wall.view(), {0, 0, 0}, {0, 0}), "path through wall");
  // A robot standing in inscribed space.
  Scene tight{scenes::costmap([](double, double y) { return std::fabs(y - 0.2) < 0.05; }),
              line({0, 0}, {3, 0}),
              {3.0, 0.0, 0.0}};
  expectRejected(planner.plan(tight.view(), {0, 0, 0}, {0, 0}), "robot in collision");
  // Non-finite pose; then a good frame still works (no stale state).
  expectRejected(planner.plan(s.view(), {NAN, 0, 0}, {0, 0}), "nan pose");
  Scene good{scenes::costmap(hallway), line({0, 0}, {3, 0}), {3.0, 0.0, 0.0}};
  EXPECT_TRUE(planner.plan(good.view(), {0, 0, 0}, {0, 0}).valid);
}

TEST(EbandPlanner, HallwayDrivesForwardAndReportsWork) {
  Scene s{scenes::costmap(hallway), line({-3, 0}, {4, 0}), {4.0, 0.0, 0.0}};
  EbandPlanner planner;
  const auto r = planner.plan(s.view(), {-3, 0, 0}, {0, 0});
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_GT(r.cmd.v, 0.1);
  EXPECT_LE(r.cmd.v, 0.75);
  EXPECT_NEAR(r.cmd.omega, 0.0, 0.05);
  EXPECT_EQ(r.work.band_iterations, 6);  // setPlan's optimisation + this cycle's
  EXPECT_EQ(r.work.bubbles, static_cast<std::int64_t>(planner.band().size()));
  EXPECT_GT(r.work.steps, 0);
  EXPECT_GT(r.work.footprint_checks, r.work.steps);
  EXPECT_EQ(r.work.rollouts, 0);
  // Same path next cycle: the band persists, only this cycle's passes run.
  const auto r2 = planner.plan(s.view(), {-2.95, 0, 0}, {0.5, 0});
  ASSERT_TRUE(r2.valid) << r2.reason;
  EXPECT_EQ(r2.work.band_iterations, 3);
}

TEST(EbandPlanner, NewPathRebuildsBand) {
  const auto map = scenes::costmap([](double, double) { return false; });
  Scene a{map, line({0, 0}, {3, 0}), {3.0, 0.0, 0.0}};
  Scene b{map, line({0, 0}, {0, 3}), {0.0, 3.0, 0.0}};
  EbandPlanner planner;
  ASSERT_TRUE(planner.plan(a.view(), {0, 0, 0}, {0, 0}).valid);
  EXPECT_GT(planner.band().back().center.x, 2.9);
  const auto r = planner.plan(b.view(), {0, 0, 0}, {0, 0});
  ASSERT_TRUE(r.valid);
  EXPECT_GT(planner.band().back().center.y, 2.9);
  EXPECT_TRUE(r.cmd.v == 0.0 && r.cmd.omega > 0.0);  // new path to the left: turn in place
}

TEST(EbandPlanner, ResetGivesIdenticalOutputs) {
  Scene s{scenes::costmap([](double x, double y) {
            return std::fabs(y) > 1.0 || std::hypot(x - 1.0, y - 0.4) < 0.15;
          }),
          line({-2, 0}, {4, 0}),
          {4.0, 0.0, 0.0}};
  EbandPlanner planner;
  auto run = [&]() {
    std::vector<double> out;
    Pose2D pose{-2, 0, 0.3};
    for (int k = 0; k < 40; ++k) {
      const auto r = planner.plan(s.view(), pose, {0, 0});
      out.push_back(r.cmd.v);
      out.push_back(r.cmd.omega);
      out.push_back(static_cast<double>(r.work.bubbles));
      pose.x += r.cmd.v * std::cos(pose.theta) * 0.1;
      pose.y += r.cmd.v * std::sin(pose.theta) * 0.1;
      pose.theta += r.cmd.omega * 0.1;
    }
    return out;
  };
  const auto first = run();
  planner.reset();
  EXPECT_EQ(run(), first);
}

TEST(EbandPlanner, ClosedLoopPassesPostAndReachesGoal) {
  // A post 0.4 m off the path in a hallway; a unicycle follows the commands at 10 Hz.
  const Point2 post{1.0, 0.5};
  Scene s{scenes::costmap([&](double x, double y) {
            return std::fabs(y) > 1.2 || std::hypot(x - post.x, y - post.y) < 0.1;
          }),
          line({-3, 0}, {3, 0}),
          {3.0, 0.0, 0.0}};
  EbandPlanner planner;
  Pose2D pose{-3, 0, 0};
  bool reached = false;
  double closest = 1e9;
  for (int k = 0; k < 400 && !reached; ++k) {
    const auto r = planner.plan(s.view(), pose, {0, 0});
    ASSERT_TRUE(r.valid) << "cycle " << k << ": " << r.reason;
    reached = r.goal_reached;
    pose.x += r.cmd.v * std::cos(pose.theta) * 0.1;
    pose.y += r.cmd.v * std::sin(pose.theta) * 0.1;
    pose.theta = appld::normalizeAngle(pose.theta + r.cmd.omega * 0.1);
    closest = std::min(closest, std::hypot(pose.x - post.x, pose.y - post.y) - 0.1);
  }
  EXPECT_TRUE(reached) << "ended at " << pose.x << ", " << pose.y;
  EXPECT_GT(closest, 0.3);  // never touched the post with the 0.3 m body
  EXPECT_NEAR(pose.x, 3.0, 0.1);
  EXPECT_NEAR(pose.y, 0.0, 0.1);
}

// costmap_2d builds a round robot's footprint as a 16-gon of its radius, so its
// inscribed radius is 0.3 cos(pi / 16) = 0.29424 m. A robot whose cell centre lies 6
// cells (0.30 m) from the nearest lethal cell is therefore outside inscribed space: cost
// (uint8)(252 exp(-10 (0.30 - 0.29424))) = 237, expansion -ln(237 / 252) / 10. With an
// inscribed radius of 0.3 that cell would cost 253 and the robot would be in collision.
TEST(EbandPlanner, RoundRobotInscribedRadiusIsThe16gons) {
  EbandPlanner planner;
  EXPECT_NEAR(planner.footprint().inscribedRadius(), 0.3 * std::cos(M_PI / 16.0), 1e-12);
  EXPECT_NEAR(planner.footprint().circumscribedRadius(), 0.3, 1e-12);
  // Lethal cells from x = 1.025 (cell centres) on; the robot at the cell centre 0.725
  // facing -x, the path from 0.25 m behind it (beyond the inflation radius) to x = -2.
  Scene s{scenes::costmap([](double x, double) { return x > 1.0; }),
          line({0.475, 0.025}, {-2.0, 0.025}),
          {-2.0, 0.025, M_PI}};
  const auto r = planner.plan(s.view(), {0.725, 0.025, M_PI}, {0, 0});
  ASSERT_TRUE(r.valid) << r.reason;
  ASSERT_GE(planner.band().size(), 2u);
  EXPECT_NEAR(planner.band()[0].expansion, -std::log(237.0 / 252.0) / 10.0, 1e-12);
  EXPECT_GT(r.cmd.v, 0.0);
}

TEST(EbandPlanner, BubblesArePosesAndTheRobotHeadingShapesTheBand) {
  const auto map = scenes::costmap(
      [](double x, double y) { return std::fabs(y) > 1.0 || std::hypot(x - 1.0, y - 0.45) < 0.1; });
  Scene s{map, line({-1, 0}, {3, 0}), {3.0, 0.0, 0.7}};
  auto bandFor = [&](double heading) {
    EbandPlanner planner;
    const auto r = planner.plan(s.view(), {-1, 0, heading}, {0, 0});
    EXPECT_TRUE(r.valid) << r.reason;
    return planner.band();
  };
  const auto straight = bandFor(0.0);
  const auto turned = bandFor(0.8);
  // The robot's bubble carries its heading (and a real expansion); the plan of positions
  // only has navfn's headings: the goal's yaw at its end.
  EXPECT_NEAR(turned.front().theta, 0.8, 1e-12);
  EbandPlanner wound;  // a heading wound past pi is normalised, as PoseToPose2D does
  ASSERT_TRUE(wound.plan(s.view(), {-1, 0, 0.8 + 4.0 * M_PI}, {0, 0}).valid);
  EXPECT_NEAR(wound.band().front().theta, 0.8, 1e-12);
  EXPECT_GT(turned.front().expansion, 0.0);
  EXPECT_NEAR(straight.back().theta, 0.7, 1e-12);
  // The heading enters the force step: the bands differ beyond the robot's bubble.
  ASSERT_GE(straight.size(), 3u);
  double moved = 0.0;
  for (std::size_t i = 1; i < std::min(straight.size(), turned.size()); ++i)
    moved = std::max(moved, std::hypot(straight[i].center.x - turned[i].center.x,
                                       straight[i].center.y - turned[i].center.y));
  EXPECT_TRUE(straight.size() != turned.size() || moved > 1e-6);
  EXPECT_NE(straight[1].theta, turned[1].theta);
}

TEST(EbandPlanner, PlanHeadingsFromTheFrame) {
  const auto map = scenes::costmap([](double, double) { return false; });
  Scene s{map, {{0, 0}, {1.5, 0}}, {1.5, 0.0, 0.0}};
  const std::vector<double> headings = {0.0, 0.5};
  appld::PlanningFrame f = s.view();
  f.headings = &headings;
  EbandPlanner planner;
  const auto r = planner.plan(f, {0, 0, 0}, {0, 0});
  ASSERT_TRUE(r.valid) << r.reason;
  // setPlan fills the 1.5 m gap with one midpoint (heading 0.25); the robot's bubble then
  // replaces the first, and nothing moves: every force is zero in free space.
  const double e = std::log(252.0) / 10.0;
  ASSERT_EQ(planner.band().size(), 3u);
  EXPECT_NEAR(planner.band()[1].center.x, 0.75, 1e-12);
  EXPECT_NEAR(planner.band()[1].theta, 0.25, 1e-12);
  EXPECT_NEAR(planner.band()[2].theta, 0.5, 1e-12);
  EXPECT_NEAR(r.cmd.v, 2.0 * 0.7 * e * 0.75, 1e-12);
}
