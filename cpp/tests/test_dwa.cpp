#include <gtest/gtest.h>

#include <cmath>

#include "appld/dwa/dwa_planner.hpp"
#include "appld/dwa/goal_approach.hpp"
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

// A dead end around the robot at the origin facing +x: side walls 0.30 m from the centre
// line (the padded footprint is +-0.31 x +-0.265) running back to x = -4, a front wall
// 0.35 m ahead. Every forward rollout runs into the front wall and every rotation
// swings a corner (0.41 m out) into a side wall; backing up along the corridor is free,
// and so is MapGrid's search along its centre row (0.30 m from both walls).
bool deadEnd(double x, double y) {
  const bool side = std::fabs(y) >= 0.30 && std::fabs(y) < 0.36 && x > -4.0 && x < 0.40;
  const bool front = x >= 0.35 && x < 0.40 && std::fabs(y) < 0.36;
  return side || front;
}

TEST(Dwa, NoLegalRolloutBacksUpAtEscapeVel) {
  scenes::Frame f(scenes::costmap(deadEnd), {0, 0}, {-3.0, 0.0, M_PI});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cmd.v, -0.5);
  EXPECT_EQ(r.cmd.omega, 0.0);
  EXPECT_STREQ(r.reason, "no legal rollout: backing up");
  EXPECT_EQ(r.work.rollouts, 6 * 20 + 20 + 1);  // every sample, then the escape rollout
  EXPECT_TRUE(dwa.state().escaping());
  // While escaping no forward sample is tried: the rotations and the escape again.
  const auto again = dwa.plan(f.view(), {-0.05, 0, 0}, {-0.5, 0.0});
  EXPECT_EQ(again.work.rollouts, 20 + 1);
  EXPECT_EQ(again.cmd.v, -0.5);
  EXPECT_TRUE(dwa.state().escaping());
  // reset() forgets the escape; a parameter change does not.
  dwa.setParams(DwaParams().toVector());
  EXPECT_TRUE(dwa.state().escaping());
  dwa.reset();
  EXPECT_FALSE(dwa.state().escaping());
}

TEST(Dwa, EscapeBacksUpEvenWhenTheFootprintHits) {
  // A post beside the corridor 0.78 m behind: the escape rollout's footprint touches it
  // after 0.5 m (ROS's cost -1, which it turns into 1), and the robot still backs up.
  // MapGrid's search passes the post along the row below the centre line.
  scenes::Frame f(scenes::costmap([](double x, double y) {
                    const bool post = std::fabs(x + 0.775) < 0.025 && std::fabs(y - 0.275) < 0.025;
                    return deadEnd(x, y) || post;
                  }),
                  {0, 0}, {-3.0, 0.0, M_PI});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.cmd.v, -0.5);
}

TEST(Dwa, BoxedInAwayFromThePlanGivesZero) {
  // A closed box hugging the footprint: the goal's search cannot enter it, so every
  // rollout, the escape one too, cannot reach the goal (cost -2): zero, and no escape.
  scenes::Frame f(scenes::costmap([](double x, double y) {
                    const bool inside = std::fabs(x) < 0.34 && std::fabs(y) < 0.30;
                    const bool ring = std::fabs(x) < 0.40 && std::fabs(y) < 0.36;
                    return ring && !inside;
                  }),
                  {0, 0}, {3.0, 0.0, 0.0});
  DwaPlanner dwa;
  const auto r = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_EQ(r.cmd.omega, 0.0);
  EXPECT_STREQ(r.reason, "no legal rollout, and backing up cannot reach the plan");
  EXPECT_FALSE(dwa.state().escaping());
}

TEST(Dwa, EscapeEndsPastEscapeResetDistOrTheta) {
  scenes::Frame f(scenes::costmap(deadEnd), {0, 0}, {-3.0, 0.0, M_PI});
  DwaPlanner dwa;
  dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  ASSERT_TRUE(dwa.state().escaping());
  // 0.09 m from where the escape began: still escaping.
  EXPECT_EQ(dwa.plan(f.view(), {-0.09, 0, 0}, {-0.5, 0.0}).work.rollouts, 20 + 1);
  EXPECT_TRUE(dwa.state().escaping());
  // More than escape_reset_dist (0.1 m) away: this cycle still skips the forward samples
  // (the reset comes at its end), the next one tries them all and starts a new escape.
  EXPECT_EQ(dwa.plan(f.view(), {-0.11, 0, 0}, {-0.5, 0.0}).work.rollouts, 20 + 1);
  EXPECT_FALSE(dwa.state().escaping());
  EXPECT_EQ(dwa.plan(f.view(), {-0.11, 0, 0}, {-0.5, 0.0}).work.rollouts, 6 * 20 + 20 + 1);
  EXPECT_TRUE(dwa.state().escaping());
  // Turned by more than escape_reset_theta (0.1 rad): the escape ends too.
  dwa.reset();
  dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  dwa.plan(f.view(), {-0.05, 0, 0.09}, {-0.5, 0.0});
  EXPECT_TRUE(dwa.state().escaping());
  dwa.plan(f.view(), {-0.05, 0, 0.11}, {-0.5, 0.0});
  EXPECT_FALSE(dwa.state().escaping());
}

TEST(Dwa, MoreSamplesNeverReduceRolloutsScored) {
  scenes::Frame f(scenes::costmap([](double x, double y) {
                    return std::fmod(std::fabs(x * 3.1 + y * 1.7), 1.3) < 0.05 &&
                           std::hypot(x, y) > 0.8;
                  }),
                  {0, 0}, {0.6, 0.2, 0.0});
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

TEST(Dwa, AtTheGoalPositionItStopsThenTurnsToTheGoalHeading) {
  // 0.2 m from the plan's end (within xy_goal_tolerance 0.25), facing 90 degrees off.
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {0, 0},
                  {0.2, 0.0, M_PI / 2});
  DwaPlanner dwa;
  // Still moving: stopWithAccLimits, 0.3 - 10 * 0.05 clipped at 0, same for omega.
  const auto stop = dwa.plan(f.view(), {0, 0, 0}, {0.3, 0.2});
  ASSERT_TRUE(stop.valid) << stop.reason;
  EXPECT_FALSE(stop.goal_reached);
  EXPECT_EQ(stop.cmd.v, 0.0);
  EXPECT_EQ(stop.cmd.omega, 0.0);
  // findBestPath ran for its grids (6 x 20 + 20 rollouts), then the stop's own rollout.
  EXPECT_EQ(stop.work.rollouts, 6 * 20 + 20 + 1);
  // Standing: rotateToGoal, min(max_vel_theta, 1.57) limited by 0 + 20 * 0.05 = 1.0.
  const auto turn = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  ASSERT_TRUE(turn.valid);
  EXPECT_EQ(turn.cmd.v, 0.0);
  EXPECT_EQ(turn.cmd.omega, 1.0);
  // Once turning it keeps turning even though the odometry no longer says standing.
  EXPECT_NEAR(dwa.plan(f.view(), {0, 0, 0.5}, {0.0, 1.0}).cmd.omega, M_PI / 2 - 0.5, 1e-12);
  // Within yaw_goal_tolerance (0.157) of the heading: reached.
  const auto done = dwa.plan(f.view(), {0, 0, M_PI / 2 - 0.15}, {0.0, 0.3});
  EXPECT_TRUE(done.goal_reached);
  EXPECT_EQ(done.cmd.omega, 0.0);
}

TEST(GoalApproach, RotationWithinLimits) {
  const appld::dwa::DwaFixedConfig c;
  // Far off: the acceleration limit from rest (20 rad/s^2 over 0.05 s).
  EXPECT_EQ(appld::dwa::goalRotation(0.0, 0.0, 1.5, 1.57, c), 1.0);
  // Near: min_in_place_vel_theta, in the direction of the goal heading.
  EXPECT_EQ(appld::dwa::goalRotation(0.0, 0.0, -0.05, 1.57, c), -0.314);
  // The shortest way round: from 3 rad to -3 rad is +0.28 rad.
  EXPECT_GT(appld::dwa::goalRotation(3.0, 0.0, -3.0, 1.57, c), 0.0);
  // Stopping: one period of deceleration, never past zero.
  const auto v = appld::dwa::stoppingCommand({0.8, -1.5}, c);
  EXPECT_NEAR(v.v, 0.3, 1e-12);
  EXPECT_NEAR(v.omega, -0.5, 1e-12);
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

TEST(LocalPlan, SpanEndsAtTheFirstPointPastHalfTheCostmap) {
  // 10 m costmap: transformGlobalPlan keeps points within 5 m, plus the first one past.
  const appld::Costmap map = scenes::costmap([](double, double) { return false; });
  std::vector<appld::Point2> path;
  for (int i = 0; i <= 10; ++i) path.push_back({1.0 * i, 0.0});
  appld::PlanSpan span;
  using appld::dwa::localPlanSpan;
  ASSERT_TRUE(localPlanSpan(path, 0.0, 0.0, map, span));
  EXPECT_EQ(span.first, 0u);
  EXPECT_EQ(span.last, 6u);
  // A plan that ends inside: its last point.
  path.resize(4);
  ASSERT_TRUE(localPlanSpan(path, 0.0, 0.0, map, span));
  EXPECT_EQ(span.last, 3u);
  // Leading points beyond 5 m are skipped and prunePlan drops those 1 m or more away;
  // the end is where the plan leaves again.
  const std::vector<appld::Point2> loop = {{0, 7}, {0, 4}, {0, 0.5}, {4, 0}, {6, 0}, {0, 0}};
  ASSERT_TRUE(localPlanSpan(loop, 0.0, 0.0, map, span));
  EXPECT_EQ(span.first, 2u);
  EXPECT_EQ(span.last, 4u);
  // prunePlan drops every kept point 1 m or more away: nothing is left.
  const std::vector<appld::Point2> far = {{1.5, 0}, {3, 0}};
  EXPECT_FALSE(localPlanSpan(far, 0.0, 0.0, map, span));
  EXPECT_FALSE(localPlanSpan({{0, 7}, {0, 8}}, 0.0, 0.0, map, span));
  EXPECT_FALSE(localPlanSpan({}, 0.0, 0.0, map, span));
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
  // turns by more than one step, so ROS takes none, though all three are legal, and
  // backs up into the corridor behind instead.
  DwaParams coarse;
  coarse.vtheta_samples = 3;
  dwa.setParams(coarse.toVector());
  dwa.reset();
  const auto none = dwa.plan(f.view(), {0, 0, 0}, {0.0, 0.0});
  EXPECT_TRUE(none.valid);
  EXPECT_EQ(none.cmd.v, -0.5);
  EXPECT_EQ(none.cmd.omega, 0.0);
  EXPECT_EQ(none.work.rollouts, 6 * 3 + 3 + 1);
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

TEST(Dwa, SharedGridsGiveTheSameCommandsAsOwnGrids) {
  // Posts every ~0.9 m: the footprint often covers cells MapGrid blocks, so both the
  // cached grids and the per-cycle within_robot path grid are exercised.
  scenes::Frame f(scenes::costmap([](double x, double y) {
                    const double px = std::remainder(x, 0.9), py = std::remainder(y, 0.9);
                    return std::hypot(px, py) < 0.08 && std::hypot(x, y) > 0.3;
                  }),
                  {0, 0}, {3.0, 1.0, 0.0});
  f.path = {{0, 0}, {0.4, 0.45}, {1.35, 0.45}, {3.0, 1.0}};
  const appld::MapGridCache cache;
  appld::PlanningFrame shared = f.view();
  shared.map_grids = &cache;
  for (double r : {0.15, 0.30, 0.55}) {
    DwaParams p;
    p.inflation_radius = r;
    DwaPlanner own, cached;
    own.setParams(p.toVector());
    cached.setParams(p.toVector());
    for (int k = 0; k < 12; ++k) {
      const appld::Pose2D pose{0.05 * k, 0.04 * k, 0.1 * k - 0.4};
      const appld::Velocity vel{0.05 * (k % 5), 0.3 - 0.05 * k};
      const auto a = own.plan(f.view(), pose, vel);
      const auto b = cached.plan(shared, pose, vel);
      EXPECT_EQ(a.valid, b.valid);
      EXPECT_EQ(a.cmd.v, b.cmd.v);
      EXPECT_EQ(a.cmd.omega, b.cmd.omega);
      EXPECT_EQ(a.work.steps, b.work.steps);
    }
  }
  EXPECT_GT(cache.memoryBytes(), 0u);
}
