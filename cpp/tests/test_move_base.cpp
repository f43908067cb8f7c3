#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "appld/closed_loop.hpp"
#include "appld/dwa/dwa_planner.hpp"
#include "appld/move_base.hpp"
#include "appld/rotate_recovery.hpp"

namespace {

appld::Costmap emptyMap() {
  return appld::Costmap(std::vector<std::uint8_t>(100 * 100, 0), 100, 100, 0.05, {0.0, 0.0});
}

}  // namespace

TEST(MoveBase, ControllerPatienceThenTheDefaultRecoveriesThenAbort) {
  appld::MoveBase mb;  // move_base's defaults: patience 15 s, no oscillation timeout
  mb.start(0.0, {0.0, 0.0, 0.0});
  EXPECT_EQ(mb.state(), appld::MoveBaseState::Planning);
  mb.planned(0.0, true);
  ASSERT_EQ(mb.state(), appld::MoveBaseState::Controlling);
  mb.controlled(1.0, true);
  // Invalid before the patience runs out: back to planning, no recovery.
  mb.controlled(10.0, false);
  EXPECT_EQ(mb.state(), appld::MoveBaseState::Planning);
  mb.planned(10.0, true);
  mb.controlled(16.5, false);  // over 15 s since the last valid command at t = 1: clear
  ASSERT_EQ(mb.state(), appld::MoveBaseState::Clearing);
  EXPECT_EQ(mb.trigger(), appld::RecoveryTrigger::Controlling);
  const std::vector<appld::RecoveryBehavior> expected = {
      appld::RecoveryBehavior::ConservativeReset, appld::RecoveryBehavior::RotateRecovery,
      appld::RecoveryBehavior::AggressiveReset, appld::RecoveryBehavior::RotateRecovery};
  double t = 16.5;
  for (const appld::RecoveryBehavior want : expected) {
    appld::RecoveryBehavior b;
    ASSERT_TRUE(mb.nextRecovery(b));
    EXPECT_EQ(b, want);
    mb.recovered(t);
    EXPECT_EQ(mb.state(), appld::MoveBaseState::Planning);
    mb.planned(t, true);
    // Still no valid command long after the last one: the next behaviour.
    mb.controlled(t += 0.05, false);
    ASSERT_EQ(mb.state(), appld::MoveBaseState::Clearing);
  }
  appld::RecoveryBehavior b;
  EXPECT_FALSE(mb.nextRecovery(b));
  EXPECT_EQ(mb.state(), appld::MoveBaseState::Aborted);
  EXPECT_NE(mb.reason().find("no valid control"), std::string::npos);
  EXPECT_DOUBLE_EQ(mb.resetDistance(appld::RecoveryBehavior::ConservativeReset), 3.0);
  EXPECT_DOUBLE_EQ(mb.resetDistance(appld::RecoveryBehavior::AggressiveReset), 1.84);
}

TEST(MoveBase, AValidCommandStartsTheRecoveriesOver) {
  appld::MoveBase mb;
  mb.start(0.0, {0.0, 0.0, 0.0});
  mb.planned(0.0, true);
  mb.controlled(20.0, false);
  appld::RecoveryBehavior b;
  ASSERT_TRUE(mb.nextRecovery(b));
  mb.recovered(20.0);
  mb.planned(20.0, true);
  mb.controlled(20.05, true);  // progress: the list starts over
  mb.controlled(40.0, false);
  ASSERT_TRUE(mb.nextRecovery(b));
  EXPECT_EQ(b, appld::RecoveryBehavior::ConservativeReset);
}

TEST(MoveBase, OscillationTimeoutClearsUnlessTheRobotMoves) {
  appld::MoveBaseConfig c;
  c.oscillation_timeout = 5.0;
  appld::MoveBase mb(c);
  mb.start(0.0, {0.0, 0.0, 0.0});
  mb.planned(0.0, true);
  mb.observe(4.0, {0.6, 0.0, 0.0});  // moved oscillation_distance 0.5: clock restarts
  mb.controlled(8.0, true);
  EXPECT_EQ(mb.state(), appld::MoveBaseState::Controlling);
  mb.observe(9.5, {0.7, 0.0, 0.0});
  mb.controlled(9.5, true);
  EXPECT_EQ(mb.state(), appld::MoveBaseState::Clearing);
  EXPECT_EQ(mb.trigger(), appld::RecoveryTrigger::Oscillation);
  appld::MoveBaseConfig bad;
  bad.controller_patience = -1.0;
  EXPECT_THROW(appld::MoveBase{bad}, appld::Error);
}

TEST(RotateRecovery, TurnsAFullCircleAtItsVelocityLaw) {
  const appld::Costmap map = emptyMap();
  const appld::Footprint fp = appld::Footprint::jackal();
  appld::RotateRecovery rot(appld::RotateRecoveryConfig{}, 0.0);
  appld::Velocity cmd;
  // 2 pi left: sqrt(2 * 3.2 * 2 pi) > 1.0, clamped to max_rotational_vel.
  ASSERT_EQ(rot.step({2.5, 2.5, 0.0}, map, fp, cmd), appld::RotateRecovery::Step::Turning);
  EXPECT_DOUBLE_EQ(cmd.v, 0.0);
  EXPECT_DOUBLE_EQ(cmd.omega, 1.0);
  // Past the half turn, 0.05 rad short of the start: sqrt(2 * 3.2 * 0.05) = 0.566.
  ASSERT_EQ(rot.step({2.5, 2.5, M_PI}, map, fp, cmd), appld::RotateRecovery::Step::Turning);
  ASSERT_EQ(rot.step({2.5, 2.5, -0.05}, map, fp, cmd), appld::RotateRecovery::Step::Turning);
  EXPECT_NEAR(cmd.omega, std::sqrt(2 * 3.2 * 0.05), 1e-12);
  // Within tolerance (0.1) of the start: done on the next iteration.
  EXPECT_EQ(rot.step({2.5, 2.5, -0.05}, map, fp, cmd), appld::RotateRecovery::Step::Done);
}

TEST(RotateRecovery, GivesUpWhenTheTurnWouldTouchAnObstacle) {
  std::vector<std::uint8_t> lethal(100 * 100, 0);
  lethal[50 * 100 + 58] = 1;  // 0.42 m to the right of (2.5, 2.525): inside the swept circle
  const appld::Costmap map(lethal, 100, 100, 0.05, {0.0, 0.0});
  const appld::Footprint fp = appld::Footprint::jackal();
  EXPECT_FALSE(appld::footprintBlocked(map, fp, {2.5, 2.525, M_PI / 2}));
  appld::RotateRecovery rot(appld::RotateRecoveryConfig{}, M_PI / 2);
  appld::Velocity cmd{1.0, 1.0};
  EXPECT_EQ(rot.step({2.5, 2.525, M_PI / 2}, map, fp, cmd), appld::RotateRecovery::Step::Blocked);
  EXPECT_DOUBLE_EQ(cmd.omega, 0.0);
}

TEST(ClosedLoop, RobotWedgedFacingAWallRecoversAndReachesTheGoalBehindIt) {
  // 6 m x 6 m room; a wall x in [3.0, 3.05) for y in [1, 5]; the robot 0.09 m from it,
  // facing it, too close to turn in place (its padded corners sweep 0.41 m); the goal
  // lies behind it.
  const int n = 120;
  std::vector<std::uint8_t> cells(n * n, 0);
  for (int y = 20; y < 100; ++y) cells[y * n + 60] = 1;
  appld::Simulator sim(appld::World(cells, n, n, 0.05, {0.0, 0.0}),
                       appld::RobotModel::byName("jackal"));
  appld::dwa::DwaPlanner dwa;
  appld::ClosedLoopConfig config;
  config.time_limit = 60.0;
  config.stuck_window = 0.0;
  const auto r = appld::runClosedLoop(sim, dwa, {2.6, 3.0, 0.0}, {0.8, 3.0, 0.0}, config);
  EXPECT_EQ(r.outcome, appld::Outcome::Success) << r.reason << " at " << r.time;
  // It got free by backing up (the escape) or by a recovery rotation.
  bool freed = !r.recoveries.empty();
  for (const int k : r.cycle_reason) freed |= r.reasons[k] == "no legal rollout: backing up";
  EXPECT_TRUE(freed);
}

TEST(ClosedLoop, SensedGlobalMapPlansOnlyAroundWhatTheScansHaveShown) {
  // 8 m x 6 m; a wall x in [4.5, 4.55), y in [1.5, 4.5) between start and goal, 3.5 m
  // ahead of the start: beyond obstacle_range (2.5 m), so the sensed map starts empty.
  const int w = 160, h = 120;
  std::vector<std::uint8_t> cells(w * h, 0);
  for (int y = 30; y < 90; ++y) cells[y * w + 90] = 1;
  const appld::World world(cells, w, h, 0.05, {0.0, 0.0});
  auto lateral = [&](appld::GlobalMap map, appld::Outcome& outcome) {
    appld::Simulator sim(world, appld::RobotModel::byName("jackal"));
    appld::dwa::DwaPlanner dwa;
    appld::ClosedLoopConfig config;
    config.time_limit = 60.0;
    config.global_map = map;
    const auto r = appld::runClosedLoop(sim, dwa, {1.0, 3.0, 0.0}, {7.0, 3.0, 0.0}, config);
    outcome = r.outcome;
    double off = 0.0;  // how far it strayed from y = 3 over its first metre
    for (std::size_t i = 0; i < r.odom_times.size(); ++i)
      if (r.poses[3 * i] < 2.0) off = std::max(off, std::fabs(r.poses[3 * i + 1] - 3.0));
    return off;
  };
  appld::Outcome known_outcome, sensed_outcome;
  const double known = lateral(appld::GlobalMap::Known, known_outcome);
  const double sensed = lateral(appld::GlobalMap::Sensed, sensed_outcome);
  EXPECT_EQ(known_outcome, appld::Outcome::Success);
  EXPECT_EQ(sensed_outcome, appld::Outcome::Success);
  EXPECT_GT(known, 0.2);   // the known map's plan bends round the wall from the start
  EXPECT_LT(sensed, 0.1);  // the sensed map's goes straight at it until the wall is seen
}
