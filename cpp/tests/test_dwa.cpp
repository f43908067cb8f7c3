#include <gtest/gtest.h>

#include <cmath>

#include "appld/dwa/dwa_planner.hpp"
#include "scenes.hpp"

using appld::dwa::DwaFixedConfig;
using appld::dwa::DwaParams;
using appld::dwa::DwaPlanner;

TEST(TrajectoryGenerator, StepCountKeepsRosQuirk) {
  const appld::dwa::TrajectoryGenerator gen{DwaFixedConfig()};
  EXPECT_EQ(gen.stepCount(0.5, 0.0), 50);   // 0.5 * 2.0 / 0.02
  EXPECT_EQ(gen.stepCount(0.1, 1.57), 79);  // 1.57 / 0.02 = 78.5, no sim_time on this term
  EXPECT_EQ(gen.stepCount(0.0, 0.0), 1);
}

TEST(TrajectoryGenerator, RolloutEndPose) {
  const appld::dwa::TrajectoryGenerator gen{DwaFixedConfig()};
  appld::Pose2D last;
  const int n =
      gen.rollout({0, 0, 0}, {0.5, 0.0}, 0.5, 0.0, [&](const appld::Pose2D& p, double, double) {
        last = p;
        return true;
      });
  EXPECT_EQ(n, 50);
  // Poses are recorded before each move: 49 moves of 0.5 m/s * 0.04 s.
  EXPECT_NEAR(last.x, 0.98, 1e-9);
  // From rest the first step ramps to 0.4 m/s (acc 10 * dt 0.04).
  gen.rollout({0, 0, 0}, {0.0, 0.0}, 0.5, 0.0, [&](const appld::Pose2D& p, double, double) {
    last = p;
    return true;
  });
  EXPECT_NEAR(last.x, 0.4 * 0.04 + 48 * 0.5 * 0.04, 1e-9);
}

TEST(VelocityWindow, JackalWindow) {
  const auto w = appld::dwa::computeWindow({0.3, 0.0}, DwaParams(), DwaFixedConfig());
  EXPECT_NEAR(w.min_vx, 0.1, 1e-12);
  EXPECT_NEAR(w.max_vx, 0.5, 1e-12);
  EXPECT_NEAR(w.min_vtheta, -1.0, 1e-12);  // acc_lim_theta 20 * 0.05 s
  EXPECT_NEAR(w.max_vtheta, 1.0, 1e-12);
  std::vector<appld::dwa::VelocitySample> samples;
  appld::dwa::sampleVelocities(w, DwaParams(), DwaFixedConfig(), samples);
  EXPECT_EQ(samples.size(), 6u * 20u + 20u);
  // Per vx: 0 first, then 19 values spanning the window symmetrically.
  EXPECT_EQ(samples[0].vtheta, 0.0);
  EXPECT_NEAR(samples[1].vtheta, -1.0, 1e-12);
  EXPECT_NEAR(samples[19].vtheta, 1.0, 1e-12);
  EXPECT_NEAR(samples[10].vtheta, 0.0, 1e-12);
  // With 3 samples: straight, full left and full right (ROS would offer no left turn).
  DwaParams coarse;
  coarse.vtheta_samples = 3;
  appld::dwa::sampleVelocities(w, coarse, DwaFixedConfig(), samples);
  EXPECT_EQ(samples[0].vtheta, 0.0);
  EXPECT_NEAR(samples[1].vtheta, -1.0, 1e-12);
  EXPECT_NEAR(samples[2].vtheta, 1.0, 1e-12);
}

TEST(Dwa, OpenSpaceGoesForwardAtTopOfWindow) {
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {0, 0}, {4.0, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.5, 0.0});
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.cmd.v, 0.5, 1e-9);
  EXPECT_NEAR(r.cmd.omega, 0.0, 1e-9);
  EXPECT_EQ(r.work.rollouts, 6 * 20 + 20);
  EXPECT_GT(r.work.steps, r.work.rollouts);
}

TEST(Dwa, WallAheadTurnsAwayOrStops) {
  // A wall 0.8 m ahead across the whole window, a path that bends left around... no:
  // the path leads into the wall, so only turning or stopping is legal.
  scenes::Frame f(scenes::costmap([](double x, double) { return x > 0.8 && x < 0.9; }), {0, 0},
                  {0.6, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.5, 0.0});
  const bool stops = !r.valid || r.cmd.v < 0.2;
  const bool turns = std::fabs(r.cmd.omega) > 0.3;
  EXPECT_TRUE(stops || turns) << "v=" << r.cmd.v << " omega=" << r.cmd.omega;
}

TEST(Dwa, ObstacleOnPathIsAvoided) {
  // A post 1 m ahead on the path; the goal 3 m ahead.
  scenes::Frame f(scenes::costmap([](double x, double y) { return std::hypot(x - 1.0, y) < 0.15; }),
                  {0, 0}, {3.0, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.5, 0.0});
  ASSERT_TRUE(r.valid);
  EXPECT_GT(std::fabs(r.cmd.omega), 0.05);
}

TEST(Dwa, BoxedInGivesZeroCommand) {
  // Lethal cells hug the padded footprint (+-0.31 x +-0.265) on every side.
  scenes::Frame f(scenes::costmap([](double x, double y) {
                    const bool inside = std::fabs(x) < 0.34 && std::fabs(y) < 0.30;
                    const bool ring = std::fabs(x) < 0.40 && std::fabs(y) < 0.36;
                    return ring && !inside;
                  }),
                  {0, 0}, {3.0, 0.0, 0.0}, 0.05);
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_EQ(r.cmd.omega, 0.0);
  EXPECT_STREQ(r.reason, "no legal rollout");
}

TEST(Dwa, MoreSamplesNeverReduceRolloutsScored) {
  scenes::Frame f(scenes::costmap([](double x, double y) {
                    return std::fmod(std::fabs(x * 3.1 + y * 1.7), 1.3) < 0.05 &&
                           std::hypot(x, y) > 0.8;
                  }),
                  {0, 0}, {3.0, 1.0, 0.0});
  DwaPlanner dwa;
  std::int64_t prev = 0;
  for (int vx = 3; vx <= 20; vx += 1) {
    for (int vt = 3; vt <= 60; vt += 19) {
      DwaParams p;
      p.vx_samples = vx;
      p.vtheta_samples = vt;
      dwa.setParams(p.toVector());
      const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.3, 0.0});
      EXPECT_EQ(r.work.rollouts, vx * vt + vt);
      if (vt == 3) {
        EXPECT_GE(r.work.rollouts, prev);
        prev = r.work.rollouts;
      }
    }
  }
}

TEST(Dwa, GoalReachedStops) {
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {0, 0}, {0.1, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.5, 0.0});
  EXPECT_TRUE(r.goal_reached);
  EXPECT_EQ(r.cmd.v, 0.0);
}

TEST(Dwa, ParametersOutOfBoundsAreErrors) {
  DwaPlanner dwa;
  auto p = DwaParams().toVector();
  p[0] = 2.5;  // max_vel_x above 2.0
  try {
    dwa.setParams(p);
    FAIL() << "expected an error";
  } catch (const appld::Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_vel_x"), std::string::npos);
  }
  p = DwaParams().toVector();
  p[2] = 6.5;  // vx_samples must be an integer
  EXPECT_THROW(dwa.setParams(p), appld::Error);
  p.pop_back();
  EXPECT_THROW(dwa.setParams(p), appld::Error);
  // The old parameters survive a rejected update.
  EXPECT_EQ(dwa.params(), DwaParams().toVector());
}
