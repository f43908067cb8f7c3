#include <gtest/gtest.h>

#include <cmath>

#include "appld/dwa/dwa_planner.hpp"
#include "appld/dwa/local_plan.hpp"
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
  EXPECT_NEAR(w.max_vx, 0.5, 1e-12);       // min(0.5, 0.3 + 10 * 0.05)
  EXPECT_NEAR(w.min_vtheta, -1.0, 1e-12);  // acc_lim_theta 20 * 0.05 s
  EXPECT_NEAR(w.max_vtheta, 1.0, 1e-12);
  EXPECT_NEAR(w.dvx, 0.4 / 5, 1e-12);
  EXPECT_NEAR(w.dvtheta, 2.0 / 19, 1e-12);
}

TEST(VelocityWindow, RosSamplesTwentyVthetaValues) {
  // createTrajectories: per vx, 0 then vtheta_samples - 1 = 19 values from the minimum
  // in steps of (max - min) / (vtheta_samples - 1) = 2/19: -19/19, -17/19, ..., 17/19,
  // so the window's maximum (19/19) is never sampled.
  const auto w = appld::dwa::computeWindow({0.3, 0.0}, DwaParams(), DwaFixedConfig());
  std::vector<appld::dwa::VelocitySample> samples;
  appld::dwa::sampleVelocities(w, DwaParams(), DwaFixedConfig(), samples);
  ASSERT_EQ(samples.size(), 6u * 20u + 20u);
  for (int i = 0; i < 6; ++i) {
    const auto* row = &samples[20 * i];
    EXPECT_NEAR(row[0].vx, 0.1 + 0.08 * i, 1e-12);
    EXPECT_EQ(row[0].vtheta, 0.0);
    for (int j = 0; j < 19; ++j) {
      EXPECT_FALSE(row[1 + j].in_place);
      EXPECT_NEAR(row[1 + j].vtheta, (2.0 * j - 19.0) / 19.0, 1e-12) << i << "," << j;
    }
  }
  EXPECT_EQ(samples[1].vtheta, -1.0);
  // In-place rotations: 20 values from the minimum, reaching the maximum, each at least
  // min_in_place_vel_theta 0.314 in magnitude (-1/19 -> -0.314, 1/19 -> 0.314).
  const auto* spin = &samples[120];
  for (int j = 0; j < 20; ++j) {
    EXPECT_TRUE(spin[j].in_place);
    EXPECT_EQ(spin[j].vx, 0.0);
    EXPECT_NEAR(spin[j].sampled_vtheta, (2.0 * j - 19.0) / 19.0, 1e-12);
  }
  EXPECT_NEAR(spin[19].vtheta, 1.0, 1e-12);
  EXPECT_NEAR(spin[9].vtheta, -0.314, 1e-12);
  EXPECT_NEAR(spin[10].vtheta, 0.314, 1e-12);
}

TEST(VelocityWindow, RosThreeVthetaSamplesOfferNoLeftTurn) {
  // Step (1 - (-1)) / 2 = 1: the forward values are 0, then -1 and -1 + 1 = 0.
  DwaParams coarse;
  coarse.vtheta_samples = 3;
  const auto w = appld::dwa::computeWindow({0.3, 0.0}, coarse, DwaFixedConfig());
  std::vector<appld::dwa::VelocitySample> samples;
  appld::dwa::sampleVelocities(w, coarse, DwaFixedConfig(), samples);
  ASSERT_EQ(samples.size(), 6u * 3u + 3u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(samples[3 * i].vtheta, 0.0);
    EXPECT_EQ(samples[3 * i + 1].vtheta, -1.0);
    EXPECT_EQ(samples[3 * i + 2].vtheta, 0.0);
  }
  // In place: -1, 0 (limited to -0.314), 1.
  EXPECT_EQ(samples[18].vtheta, -1.0);
  EXPECT_EQ(samples[19].vtheta, -0.314);
  EXPECT_EQ(samples[20].vtheta, 1.0);
}

TEST(VelocityWindow, FullWindowOptionSpansTheWindow) {
  // The non-default option: the vtheta_samples - 1 forward values span [min, max].
  DwaFixedConfig config;
  config.sampling = appld::dwa::DwaSampling::kFullWindow;
  DwaParams coarse;
  coarse.vtheta_samples = 3;
  std::vector<appld::dwa::VelocitySample> samples;
  appld::dwa::sampleVelocities(appld::dwa::computeWindow({0.3, 0.0}, coarse, config), coarse,
                               config, samples);
  EXPECT_EQ(samples[0].vtheta, 0.0);
  EXPECT_NEAR(samples[1].vtheta, -1.0, 1e-12);
  EXPECT_NEAR(samples[2].vtheta, 1.0, 1e-12);
  appld::dwa::sampleVelocities(appld::dwa::computeWindow({0.3, 0.0}, DwaParams(), config),
                               DwaParams(), config, samples);
  EXPECT_NEAR(samples[1].vtheta, -1.0, 1e-12);
  EXPECT_NEAR(samples[10].vtheta, 0.0, 1e-12);
  EXPECT_NEAR(samples[19].vtheta, 1.0, 1e-12);
  // In-place rotations are ROS's either way.
  EXPECT_NEAR(samples[120 + 19].vtheta, 1.0, 1e-12);
}

TEST(VelocityWindow, PlanEndCapsMaxVelX) {
  // createTrajectories: max_vel_x = min(max_vel_x, dist(pose, plan end) / sim_time)
  // before the window; min_vel_x still bounds the top from below.
  const DwaParams p;
  auto w = appld::dwa::computeWindow({0.3, 0.0}, p, DwaFixedConfig(), 0.6);
  EXPECT_NEAR(w.max_vx, 0.3, 1e-12);  // min(0.5, 0.6 / 2.0)
  EXPECT_NEAR(w.min_vx, 0.1, 1e-12);
  w = appld::dwa::computeWindow({0.3, 0.0}, p, DwaFixedConfig(), 0.1);
  EXPECT_NEAR(w.max_vx, 0.1, 1e-12);  // max(min(0.05, 0.8), 0.1)
  EXPECT_NEAR(w.dvx, 0.0, 1e-12);
  w = appld::dwa::computeWindow({0.3, 0.0}, p, DwaFixedConfig(), 5.0);
  EXPECT_NEAR(w.max_vx, 0.5, 1e-12);
}

TEST(VelocityWindow, FasterThanTheLimitSamplesDownwards) {
  // Robot at 1.5 m/s and -3 rad/s with max_vel_x 0.5: ROS does not reorder the bounds.
  const auto w = appld::dwa::computeWindow({1.5, -3.0}, DwaParams(), DwaFixedConfig());
  EXPECT_NEAR(w.min_vx, 1.0, 1e-12);        // max(0.1, 1.5 - 0.5)
  EXPECT_NEAR(w.max_vx, 0.5, 1e-12);        // max(min(0.5, 2.0), 0.1)
  EXPECT_NEAR(w.dvx, -0.1, 1e-12);          // (0.5 - 1.0) / 5
  EXPECT_NEAR(w.min_vtheta, -1.57, 1e-12);  // max(-1.57, -4)
  EXPECT_NEAR(w.max_vtheta, -2.0, 1e-12);   // min(1.57, -2)
  std::vector<appld::dwa::VelocitySample> samples;
  appld::dwa::sampleVelocities(w, DwaParams(), DwaFixedConfig(), samples);
  EXPECT_NEAR(samples[0].vx, 1.0, 1e-12);
  EXPECT_NEAR(samples[20 * 5].vx, 0.5, 1e-12);
  EXPECT_NEAR(samples[1].vtheta, -1.57, 1e-12);
  EXPECT_LT(samples[2].vtheta, -1.57);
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

TEST(LocalPlan, EndIsTheFirstPointPastHalfTheCostmap) {
  // 10 m costmap: transformGlobalPlan keeps points within 5 m, plus the first one past.
  const appld::Costmap map = scenes::costmap([](double, double) { return false; });
  std::vector<appld::Point2> path;
  for (int i = 0; i <= 10; ++i) path.push_back({1.0 * i, 0.0});
  appld::Point2 end;
  ASSERT_TRUE(appld::dwa::localPlanEnd(path, 0.0, 0.0, map, end));
  EXPECT_EQ(end.x, 6.0);
  // A plan that ends inside: its last point.
  path.resize(4);
  ASSERT_TRUE(appld::dwa::localPlanEnd(path, 0.0, 0.0, map, end));
  EXPECT_EQ(end.x, 3.0);
  // Leading points beyond 5 m are skipped; the end is where the plan leaves again.
  const std::vector<appld::Point2> loop = {{0, 7}, {0, 4}, {0, 0.5}, {4, 0}, {6, 0}, {0, 0}};
  ASSERT_TRUE(appld::dwa::localPlanEnd(loop, 0.0, 0.0, map, end));
  EXPECT_EQ(end.x, 6.0);
  EXPECT_EQ(end.y, 0.0);
  // prunePlan drops every kept point 1 m or more away: nothing is left.
  const std::vector<appld::Point2> far = {{1.5, 0}, {3, 0}};
  EXPECT_FALSE(appld::dwa::localPlanEnd(far, 0.0, 0.0, map, end));
  EXPECT_FALSE(appld::dwa::localPlanEnd({{0, 7}, {0, 8}}, 0.0, 0.0, map, end));
  EXPECT_FALSE(appld::dwa::localPlanEnd({}, 0.0, 0.0, map, end));
}

TEST(Dwa, PlanEndCapsTheCommand) {
  // The plan ends 0.9 m ahead: max_vel_x becomes min(0.5, 0.9 / 2.0) = 0.45 and the
  // vx samples 0.1, 0.17, ..., 0.45; the top one ends nearest the goal.
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {0, 0}, {0.9, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.3, 0.0});
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.cmd.v, 0.45, 1e-9);
  EXPECT_EQ(r.cmd.omega, 0.0);
}

TEST(Dwa, PathFartherThanOneMetreIsNoPlan) {
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {1.5, 0}, {4.0, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.3, 0.0});
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.reason, "global path does not pass within 1 m of the robot");
  EXPECT_EQ(r.work.rollouts, 0);
}

TEST(Dwa, RolloutsStartFromFloatOdometry) {
  // findBestPath keeps pose and twist in Eigen::Vector3f: with max_vel_x 1.0 and
  // v = 0.3 the window's top is float(0.3) + 10 * 0.05, not 0.8, and the top vx
  // sample is ROS's accumulated sum from min_vel_x.
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {0, 0}, {4.0, 0.0, 0.0});
  DwaParams p;
  p.max_vel_x = 1.0;
  DwaPlanner dwa;
  dwa.setParams(p.toVector());
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.3, 0.0});
  ASSERT_TRUE(r.valid);
  const double top = static_cast<double>(static_cast<float>(0.3)) + 10.0 * 0.05;
  const double dvx = (top - 0.1) / 5;
  double vx = 0.1;
  for (int i = 0; i < 5; ++i) vx += dvx;
  EXPECT_EQ(r.cmd.v, vx);
  EXPECT_NE(r.cmd.v, 0.8);
  // A heading off by a full turn is the same heading to ROS (quaternion yaw).
  const auto wrapped = dwa.plan(f.view(), {0, 0, 2 * M_PI}, {0.3, 0.0});
  EXPECT_EQ(wrapped.cmd.v, r.cmd.v);
  EXPECT_EQ(wrapped.cmd.omega, r.cmd.omega);
  EXPECT_EQ(wrapped.work.steps, r.work.steps);
}

TEST(Dwa, RotationLookingAtABlockedCellIsTaken) {
  // A round pocket (walls from 0.47 m) open behind the robot into a 0.70 m corridor
  // leading to the goal 3 m behind. Every forward rollout (>= 0.1 m/s for 2 s) hits a
  // wall, every in-place rotation is legal, and each ends (at most 1.95 rad away)
  // looking 0.325 m ahead into the walls' blocked band: MapGrid's goal distance there
  // is large but finite, so createTrajectories takes the first rotation, the window's
  // minimum (-1.0 rad/s), and later ones looking no nearer do not replace it.
  scenes::Frame f(scenes::costmap([](double x, double y) {
                    const double r = std::hypot(x, y);
                    const bool corridor = x < 0.0 && std::fabs(y) < 0.35;
                    const bool pocket = r < 0.47;
                    return !pocket && !corridor && r < 1.5;
                  }),
                  {0, 0}, {-3.0, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  EXPECT_EQ(r.work.rollouts, 6 * 20 + 20);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_EQ(r.cmd.omega, -1.0);
  // Its look-ahead cell is blocked (within the inscribed radius of a wall).
  const double heading = -(0.8 * 0.04 + 48 * 1.0 * 0.04);  // 49 steps, ramp from rest
  int cx, cy;
  ASSERT_TRUE(f.map.worldToCell(0.325 * std::cos(heading), 0.325 * std::sin(heading), cx, cy));
  EXPECT_LE(f.map.distanceAt(cx, cy), 0.265);

  // With 3 v_theta samples the rotations are -1, 0 and 1 rad/s and the step is 1: none
  // turns by more than one step, so ROS takes none, though all three are legal.
  DwaParams coarse;
  coarse.vtheta_samples = 3;
  dwa.setParams(coarse.toVector());
  const auto none = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.cmd.omega, 0.0);
  EXPECT_STREQ(none.reason, "only in-place rotations are legal, and none qualifies");
}

TEST(Dwa, EqualCostsKeepTheFirstSampleInRosOrder) {
  // With every scale 0 each legal rollout costs 0. Forward samples replace the best
  // only when strictly cheaper, so the first one, (min_vel_x, 0), stays; in-place
  // rotations need only be no worse, so with 20 samples a rotation takes over, and with
  // 3 (none qualifies) the first forward sample is the command.
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {0, 0}, {3.0, 0.0, 0.0});
  DwaParams p;
  p.occdist_scale = p.pdist_scale = p.gdist_scale = 0.0;
  p.vtheta_samples = 3;
  DwaPlanner dwa;
  dwa.setParams(p.toVector());
  auto r = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.cmd.v, 0.1);
  EXPECT_EQ(r.cmd.omega, 0.0);
  p.vtheta_samples = 20;
  dwa.setParams(p.toVector());
  r = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_GE(std::fabs(r.cmd.omega), 0.314);
}
