#include <gtest/gtest.h>

#include <cmath>

#include "appld/eband/band_controller.hpp"

using appld::eband::Bubble;
using appld::eband::DiffDriveController;
using appld::eband::EbandFixedConfig;

TEST(EbandController, LargeHeadingErrorRotatesInPlace) {
  DiffDriveController ctrl{EbandFixedConfig()};
  // The next bubble is straight to the left of a robot facing +x.
  const std::vector<Bubble> band = {{{0, 0}, 0.4}, {{0, 0.5}, 0.4}, {{0, 3}, 0.5}};
  EXPECT_LT(ctrl.inPlaceThreshold(band), M_PI / 2);
  const auto out = ctrl.compute(band, 0.75, 1.0);
  ASSERT_TRUE(out.valid);
  EXPECT_TRUE(out.in_place);
  EXPECT_EQ(out.cmd.v, 0.0);
  EXPECT_NEAR(out.cmd.omega, 1.0, 1e-12);  // k_prop * pi/2 capped by max_vel_th
  // And to the right: negative rotation, capped by a different max_vel_th.
  const std::vector<Bubble> right = {{{0, 0}, 0.4}, {{0, -0.5}, 0.4}, {{0, -3}, 0.5}};
  const auto r = ctrl.compute(right, 0.75, 0.5);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_NEAR(r.cmd.omega, -0.5, 1e-12);
}

TEST(EbandController, SmallErrorDrivesBoundedByBubbleAndMaxSpeed) {
  DiffDriveController ctrl{EbandFixedConfig()};
  const double err = std::atan2(0.05, 1.0);
  // A small robot bubble: speed follows 2 * 0.7 * expansion * max_vel_lin * cos(error).
  const std::vector<Bubble> narrow = {{{0, 0}, 0.2}, {{1, 0.05}, 0.5}, {{3, 0}, 0.5}};
  const auto n = ctrl.compute(narrow, 0.75, 1.0);
  ASSERT_TRUE(n.valid);
  EXPECT_FALSE(n.in_place);
  EXPECT_NEAR(n.cmd.v, 2.0 * 0.7 * 0.2 * 0.75 * std::cos(err), 1e-12);
  EXPECT_LT(n.cmd.v, 0.75);
  EXPECT_LE(n.cmd.v, 2.0 * 0.7 * 0.2 * 0.75 + 1e-12);
  EXPECT_NEAR(n.cmd.omega, 4.0 * err, 1e-12);
  // A big robot bubble: capped at max_vel_lin. (At costmap_weight 10 the free-space
  // expansion is 0.553, so eband never reaches more than 0.77 max_vel_lin; weight 1 can.)
  const std::vector<Bubble> wide = {{{0, 0}, 1.0}, {{1, 0.05}, 0.5}, {{3, 0}, 0.5}};
  const auto w = ctrl.compute(wide, 0.75, 1.0);
  EXPECT_NEAR(w.cmd.v, 0.75, 1e-12);
  const auto slow = ctrl.compute(wide, 0.3, 1.0);
  EXPECT_NEAR(slow.cmd.v, 0.3, 1e-12);
  // A tiny bubble still moves at min_vel_lin.
  const std::vector<Bubble> tiny = {{{0, 0}, 0.02}, {{1, 0.0}, 0.5}, {{3, 0}, 0.5}};
  EXPECT_NEAR(ctrl.compute(tiny, 0.75, 1.0).cmd.v, 0.1, 1e-12);
}

TEST(EbandController, FinalTurnThenGoalReached) {
  DiffDriveController ctrl{EbandFixedConfig()};
  // The goal yaw is the last bubble's heading, the robot's the first bubble's.
  std::vector<Bubble> at_goal = {{{0, 0}, 0.5, 0.0}, {{0.03, 0.0}, 0.5, 1.0}};
  const auto turn = ctrl.compute(at_goal, 0.75, 1.0);
  EXPECT_TRUE(turn.in_place);
  EXPECT_FALSE(turn.goal_reached);
  EXPECT_NEAR(turn.cmd.omega, 1.0, 1e-12);
  EXPECT_TRUE(ctrl.inFinalGoalTurn());
  at_goal.back().theta = 0.01;
  const auto done = ctrl.compute(at_goal, 0.75, 1.0);
  EXPECT_TRUE(done.goal_reached);
  EXPECT_EQ(done.cmd.v, 0.0);
  EXPECT_EQ(done.cmd.omega, 0.0);
}

TEST(EbandController, OptionalGoalBraking) {
  EbandFixedConfig config;
  config.goal_braking = true;
  DiffDriveController ctrl{config};
  // 0.07 m from the end (beyond the final-turn box of 0.06 m): the near-goal slow-down
  // gives 2 * 0.7 * 0.55 * 0.375 = 0.289 m/s, above the braking cap sqrt(2 * 0.5 * 0.07).
  const std::vector<Bubble> band = {{{0, 0}, 0.55}, {{0.07, 0.0}, 0.5}};
  const auto out = ctrl.compute(band, 0.75, 1.0);
  EXPECT_NEAR(out.cmd.v, std::sqrt(2.0 * 0.5 * 0.07), 1e-12);
}

// getTwistDifferentialDrive within 0.75 m of the band's last bubble: max_vel_lin becomes
// 0.15 when below 0.3, else half of it, while the clamps keep the configured value.
TEST(EbandController, NearGoalSlowDown) {
  using appld::Point2;
  EXPECT_EQ(DiffDriveController::slowedMaxVelLin(0.25, Point2{0.7, 0.0}), 0.15);
  EXPECT_EQ(DiffDriveController::slowedMaxVelLin(0.75, Point2{0.0, -0.7}), 0.375);
  EXPECT_EQ(DiffDriveController::slowedMaxVelLin(0.3, Point2{0.7, 0.0}), 0.15);
  EXPECT_EQ(DiffDriveController::slowedMaxVelLin(0.75, Point2{0.76, 0.0}), 0.75);
  EXPECT_EQ(DiffDriveController::slowedMaxVelLin(0.75, Point2{0.6, 0.45}), 0.75);  // 0.75 m

  DiffDriveController ctrl{EbandFixedConfig()};
  // Straight ahead, 0.7 m to the last bubble, robot bubble 0.5: v = 2 * 0.7 * 0.5 * vmax.
  const std::vector<Bubble> near = {{{0, 0}, 0.5}, {{0.35, 0}, 0.5}, {{0.7, 0}, 0.5}};
  EXPECT_NEAR(ctrl.compute(near, 0.25, 1.0).cmd.v, 0.7 * 0.15, 1e-12);
  EXPECT_NEAR(ctrl.compute(near, 0.75, 1.0).cmd.v, 0.7 * 0.375, 1e-12);
  // 0.8 m away: no slow-down.
  const std::vector<Bubble> far = {{{0, 0}, 0.5}, {{0.4, 0}, 0.5}, {{0.8, 0}, 0.5}};
  EXPECT_NEAR(ctrl.compute(far, 0.25, 1.0).cmd.v, 0.7 * 0.25, 1e-12);
  EXPECT_NEAR(ctrl.compute(far, 0.75, 1.0).cmd.v, 0.7 * 0.75, 1e-12);
  // A robot bubble of 1 m: 1.4 * 0.15 = 0.21 is not clamped to 0.15 but to the unhalved
  // 0.25 (it stays 0.21); a tiny one is raised to min_vel_lin 0.1.
  const std::vector<Bubble> big = {{{0, 0}, 1.0}, {{0.35, 0}, 0.5}, {{0.7, 0}, 0.5}};
  EXPECT_NEAR(ctrl.compute(big, 0.25, 1.0).cmd.v, 1.4 * 0.15, 1e-12);
  const std::vector<Bubble> tiny = {{{0, 0}, 0.02}, {{0.35, 0}, 0.5}, {{0.7, 0}, 0.5}};
  EXPECT_NEAR(ctrl.compute(tiny, 0.75, 1.0).cmd.v, 0.1, 1e-12);
}
