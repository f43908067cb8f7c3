// BaseObstacle, RotateToGoal and Oscillation, worked by hand from their DWB sources.
#include <gtest/gtest.h>

#include "appld/dwb/base_obstacle_critic.hpp"
#include "appld/dwb/oscillation_critic.hpp"
#include "appld/dwb/rotate_to_goal_critic.hpp"

using namespace appld;
using namespace appld::dwb;

namespace {

Trajectory rollout(Velocity twist, std::vector<Pose2D> poses) { return {twist, std::move(poses)}; }

}  // namespace

TEST(DwbBaseObstacle, LastPoseCostAndIllegalCells) {
  // One lethal cell at (5, 5) of a 10 x 10 map of 0.1 m cells.
  std::vector<std::uint8_t> cells(100, 0);
  cells[55] = 1;
  const Costmap map(cells, 10, 10, 0.1, {0.0, 0.0});
  const InflationModel inflation({0.1, 0.5, 3.0}, 0.1);
  CriticInputs in;
  in.costmap = &map;
  in.inflation = &inflation;
  BaseObstacleCritic c(0.02);
  c.prepare(in);
  double s;
  // Three cells away (0.3 m): 252 exp(-3 (0.3 - 0.1)) = 138.3, truncated to 138. The
  // cost of an earlier pose (two cells away, 252 exp(-0.3) = 186.7) does not count.
  ASSERT_TRUE(c.score(rollout({0.1, 0.0}, {{0.75, 0.55, 0.0}, {0.85, 0.55, 0.0}}), s));
  EXPECT_EQ(s, 138.0);
  EXPECT_EQ(c.checks(), 2);
  // One cell away is inscribed (253), the cell itself lethal: both illegal.
  EXPECT_FALSE(c.score(rollout({0.1, 0.0}, {{0.65, 0.55, 0.0}}), s));
  EXPECT_FALSE(c.score(rollout({0.1, 0.0}, {{0.95, 0.95, 0.0}, {0.55, 0.55, 0.0}}), s));
  // Off the map.
  EXPECT_FALSE(c.score(rollout({0.1, 0.0}, {{1.05, 0.55, 0.0}}), s));
}

TEST(DwbRotateToGoal, SlowDownThenRotateOnly) {
  RotateToGoalCritic c(32.0, 0.25, 1.0, 0.25, 5.0);
  const std::vector<Point2> plan = {{0.0, 0.0}, {0.1, 0.0}};
  CriticInputs in;
  in.plan = &plan;
  in.goal = {0.1, 0.0, 1.0};
  in.pose = {1.0, 0.0, 0.0};  // 0.9 m away: outside the window
  in.velocity = {0.5, 0.0};
  c.prepare(in);
  double s;
  ASSERT_TRUE(c.score(rollout({0.5, 0.0}, {{1.0, 0.0, 0.0}}), s));
  EXPECT_EQ(s, 0.0);
  // Within 0.25 m at 0.5 m/s: in the window, not yet rotating.
  in.pose = {0.0, 0.0, 0.0};
  c.prepare(in);
  EXPECT_TRUE(c.inWindow());
  EXPECT_FALSE(c.rotating());
  EXPECT_FALSE(c.score(rollout({0.5, 0.0}, {{0.0, 0.0, 0.4}}), s));  // not slower
  ASSERT_TRUE(c.score(rollout({0.2, 0.0}, {{0.0, 0.0, 0.4}}), s));
  EXPECT_NEAR(s, 0.04 * 5.0 + 0.6, 1e-12);
  // Slow enough: from now on rotations only, scored by the heading error at the end.
  in.velocity = {0.2, 0.0};
  in.pose = {3.0, 0.0, 0.0};  // the latches hold even far away
  c.prepare(in);
  EXPECT_TRUE(c.rotating());
  EXPECT_FALSE(c.score(rollout({0.05, 0.0}, {{0.0, 0.0, 0.4}}), s));
  ASSERT_TRUE(c.score(rollout({0.0, 0.5}, {{0.0, 0.0, 0.9}}), s));
  EXPECT_NEAR(s, 0.1, 1e-12);
  c.reset();
  c.prepare(in);
  EXPECT_FALSE(c.inWindow());
}

TEST(DwbRotateToGoal, LongPlanKeepsTheWindowClosed) {
  RotateToGoalCritic c(32.0, 0.25, 1.0, 0.25, 5.0);
  // The robot is at the goal, but the segment (a loop) is 1.2 m long.
  const std::vector<Point2> plan = {{0.0, 0.0}, {0.6, 0.0}, {0.0, 0.0}};
  CriticInputs in;
  in.plan = &plan;
  c.prepare(in);
  EXPECT_FALSE(c.inWindow());
}

TEST(DwbOscillation, FlipForbidsTheOldSignUntilTheRobotMoves) {
  OscillationCritic c(1.0, 0.05, 0.2, 0.05);
  CriticInputs in;
  in.pose = {0.0, 0.0, 0.0};
  double s;
  c.prepare(in);
  c.debrief({0.2, 0.0});
  c.prepare(in);
  c.debrief({-0.1, 0.0});  // forward, then backward: only backward from now on
  EXPECT_TRUE(c.xTrend().negative_only);
  EXPECT_FALSE(c.score(rollout({0.1, 0.0}, {}), s));
  ASSERT_TRUE(c.score(rollout({-0.1, 0.0}, {}), s));
  EXPECT_EQ(s, 0.0);
  // 0.04 m from where the flag was set: not yet; 0.06 m: reset.
  in.pose = {0.04, 0.0, 0.0};
  c.prepare(in);
  c.debrief({-0.1, 0.0});
  EXPECT_TRUE(c.xTrend().flipped());
  in.pose = {0.06, 0.0, 0.0};
  c.prepare(in);
  c.debrief({-0.1, 0.0});
  EXPECT_FALSE(c.xTrend().flipped());
  EXPECT_TRUE(c.score(rollout({0.1, 0.0}, {}), s));
}

TEST(DwbOscillation, RotationCountsOnlyWhenAlmostNotTranslating) {
  OscillationCritic c(1.0, 0.05, 0.2, 0.05);
  CriticInputs in;
  c.prepare(in);
  c.debrief({0.2, 0.5});
  c.debrief({0.2, -0.5});  // |v| > x_only_threshold: theta's sign is not tracked
  EXPECT_FALSE(c.thetaTrend().flipped());
  c.debrief({0.0, 0.5});
  c.debrief({0.0, -0.5});
  EXPECT_TRUE(c.thetaTrend().positive_only == false && c.thetaTrend().negative_only);
  double s;
  EXPECT_FALSE(c.score(rollout({0.0, 0.3}, {}), s));
  // Turning more than 0.2 rad away from the flag's pose resets it.
  in.pose = {0.0, 0.0, 0.25};
  c.prepare(in);
  c.debrief({0.0, -0.5});
  EXPECT_FALSE(c.thetaTrend().flipped());
}
