// Rollouts of StandardTrajectoryGenerator and LimitedAccelGenerator, worked by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "appld/dwb/trajectory_generator.hpp"

using namespace appld;
using namespace appld::dwb;

TEST(DwbTrajectoryGenerator, StepCountsByDistanceAndAngle) {
  TrajectoryGenerator g{DwbFixedConfig()};
  EXPECT_EQ(g.stepCount({0.2, 0.0}, 1.7), 7);   // ceil(0.34 / 0.05)
  EXPECT_EQ(g.stepCount({0.0, 1.0}, 1.7), 68);  // 1.7 / 0.025
  EXPECT_EQ(g.stepCount({0.0, 0.0}, 1.7), 1);
  DwbFixedConfig by_time;
  by_time.discretize_by_time = true;
  EXPECT_EQ(TrajectoryGenerator(by_time).stepCount({0.2, 0.0}, 1.7), 4);  // ceil(1.7 / 0.5)
}

TEST(DwbTrajectoryGenerator, StraightRolloutRampsThenHolds) {
  DwbFixedConfig c;
  c.acc_lim_x = 0.5;
  const KinematicParameters k = KinematicParameters::from(DwbParams(), c);
  Trajectory t;
  const int n = TrajectoryGenerator(c).generate({1.0, 2.0, 0.0}, {0.0, 0.0}, {0.2, 0.0}, k, 1.7, t);
  ASSERT_EQ(n, 7);
  // Start, 7 steps, the last pose again.
  ASSERT_EQ(t.poses.size(), 9u);
  EXPECT_EQ(t.poses[0].x, 1.0);
  const double dt = 1.7 / 7;
  // The first step moves at 0.5 * dt (the new velocity), the other six at 0.2.
  EXPECT_NEAR(t.poses[1].x, 1.0 + 0.5 * dt * dt, 1e-12);
  EXPECT_NEAR(t.poses[8].x, 1.0 + dt * (0.5 * dt + 6 * 0.2), 1e-12);
  EXPECT_EQ(t.poses[8].x, t.poses[7].x);
  EXPECT_NEAR(t.poses[8].y, 2.0, 1e-12);
}

TEST(DwbTrajectoryGenerator, RotationRampsAtAccLimTheta) {
  const DwbFixedConfig c;
  const KinematicParameters k = KinematicParameters::from(DwbParams(), c);
  Trajectory t;
  TrajectoryGenerator(c).generate({0.0, 0.0, 0.0}, {0.0, 0.0}, {0.0, 1.0}, k, 1.7, t);
  // 68 steps of 0.025 s: 0.08, 0.16, ... 0.96 rad/s (12 steps, 6.24 in sum), then 56 at 1.
  EXPECT_NEAR(t.poses.back().theta, 0.025 * (6.24 + 56.0), 1e-12);
  EXPECT_NEAR(t.poses.back().x, 0.0, 1e-15);
}

TEST(DwbTrajectoryGenerator, LimitedAccelHoldsTheTwistAndUsesSimPeriod) {
  DwbFixedConfig c;
  c.generator = DwbGenerator::kLimitedAccel;
  const TrajectoryGenerator g(c);
  EXPECT_EQ(g.windowTime(1.7), 0.05);
  EXPECT_EQ(TrajectoryGenerator(DwbFixedConfig()).windowTime(1.7), 1.7);
  Trajectory t;
  g.generate({0.0, 0.0, M_PI / 2}, {0.0, 0.0}, {0.2, 0.0},
             KinematicParameters::from(DwbParams(), c), 1.7, t);
  EXPECT_NEAR(t.poses.back().y, 0.34, 1e-12);
  EXPECT_NEAR(t.poses.back().x, 0.0, 1e-12);
}
