// MapGrid's critics (PathDist, PathAlign, GoalDist, GoalAlign): grid values, the seeds
// adjustPlanResolution gives, and scores worked by hand on a 10 x 10 map of 0.25 m cells
// with the origin at (0, 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "appld/dwb/goal_align_critic.hpp"
#include "appld/dwb/goal_dist_critic.hpp"
#include "appld/dwb/path_align_critic.hpp"
#include "appld/dwb/path_dist_critic.hpp"

using namespace appld;
using namespace appld::dwb;

namespace {

Costmap map10(int wall_x = -1) {
  std::vector<std::uint8_t> cells(100, 0);
  if (wall_x >= 0) {
    for (int y = 0; y < 10; ++y) cells[y * 10 + wall_x] = 1;
  }
  return Costmap(cells, 10, 10, 0.25, {0.0, 0.0});
}

Point2 centre(int cx, int cy) { return {(cx + 0.5) * 0.25, (cy + 0.5) * 0.25}; }

Trajectory endingAt(Pose2D p) {
  Trajectory t;
  t.poses = {{centre(0, 0).x, centre(0, 0).y, 0.0}, p};
  return t;
}

CriticInputs inputs(const Costmap& map, const std::vector<Point2>& plan, Pose2D pose = {},
                    Pose2D goal = {}) {
  CriticInputs in;
  in.costmap = &map;
  in.plan = &plan;
  in.pose = pose;
  in.goal = goal;
  return in;
}

}  // namespace

TEST(DwbMapGrid, AdjustPlanResolutionLeavesGapsOfOneCell) {
  // 2.25 m apart at 0.25 m: (2.25 - 0.5) / 0.25 - 1 = 6 intervals of 0.375 m, of which the
  // five inner points are inserted.
  const auto out = adjustPlanResolution({{0.125, 0.125}, {2.375, 0.125}}, 0.25);
  ASSERT_EQ(out.size(), 7u);
  EXPECT_DOUBLE_EQ(out[1].x, 0.5);
  EXPECT_DOUBLE_EQ(out[5].x, 2.0);
  // Up to two cells apart nothing is inserted.
  EXPECT_EQ(adjustPlanResolution({{0.0, 0.0}, {0.5, 0.0}}, 0.25).size(), 2u);
}

TEST(DwbMapGrid, PathDistIsManhattanToTheNearestPlanCellThroughObstacles) {
  const Costmap map = map10(/*wall_x=*/4);
  const std::vector<Point2> plan = {centre(0, 0), centre(9, 0)};
  PathDistCritic c(32.0);
  ASSERT_TRUE(c.prepare(inputs(map, plan)));
  // Seeds: x cells 0, 2, 3, 5, 6, 8, 9 of row 0 (the points at 0.5, 0.875, 1.25, 1.625, 2.0).
  EXPECT_EQ(c.cellValue(1, 0), 1.0);
  EXPECT_EQ(c.cellValue(2, 0), 0.0);
  EXPECT_EQ(c.cellValue(4, 0), 1.0);  // a lethal cell, reached all the same
  EXPECT_EQ(c.cellValue(4, 3), 4.0);
  EXPECT_EQ(c.cellValue(7, 9), 10.0);
  // DWB's scale for every MapGrid critic: resolution * 0.5 * scale.
  EXPECT_DOUBLE_EQ(c.scale(), 0.25 * 0.5 * 32.0);
  double s;
  ASSERT_TRUE(c.score(endingAt({centre(4, 3).x, centre(4, 3).y, 0.0}), s));
  EXPECT_EQ(s, 4.0);  // the last pose's value
  // A pose off the map is illegal.
  EXPECT_FALSE(c.score(endingAt({-0.1, 0.1, 0.0}), s));
}

TEST(DwbMapGrid, EveryCellHoldsTheSmallestManhattanDistanceToAPlanCell) {
  // A winding plan over a 10 x 10 map with walls: each value against the brute-force
  // minimum over the seeded cells.
  const Costmap map = map10(/*wall_x=*/6);
  const std::vector<Point2> plan = {centre(1, 8), centre(4, 2), centre(8, 5), centre(2, 1)};
  PathDistCritic c(32.0);
  ASSERT_TRUE(c.prepare(inputs(map, plan)));
  std::vector<std::pair<int, int>> seeds;
  for (const Point2& p : adjustPlanResolution(plan, 0.25)) {
    int cx, cy;
    ASSERT_TRUE(map.worldToCell(p.x, p.y, cx, cy));
    seeds.push_back({cx, cy});
  }
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) {
      int best = 1000;
      for (const auto& [sx, sy] : seeds) best = std::min(best, std::abs(sx - x) + std::abs(sy - y));
      EXPECT_EQ(c.cellValue(x, y), best) << x << ", " << y;
    }
  }
}

TEST(DwbMapGrid, PathDistWithoutPlanOnTheMapMakesEverythingIllegal) {
  const Costmap map = map10();
  const std::vector<Point2> plan = {{-5.0, -5.0}, {-4.0, -5.0}};
  PathDistCritic c(32.0);
  EXPECT_FALSE(c.prepare(inputs(map, plan)));
  EXPECT_EQ(c.unreachableScore(), 101.0);  // cells + 1
  EXPECT_EQ(c.cellValue(3, 3), 101.0);
  double s;
  EXPECT_FALSE(c.score(endingAt({1.0, 1.0, 0.0}), s));
  // PathAlign (no stop_on_failure) scores the unreachable value instead.
  PathAlignCritic a(32.0, 0.1);
  const std::vector<Point2> off = plan;
  EXPECT_FALSE(a.prepare(inputs(map, off, {1.0, 1.0, 0.0}, {2.0, 2.0, 0.0})));
  ASSERT_TRUE(a.score(endingAt({1.0, 1.0, 0.0}), s));
  EXPECT_EQ(s, 101.0);
}

TEST(DwbMapGrid, PathAlignLooksAheadOfTheLastPoseOnly) {
  const Costmap map = map10();
  const std::vector<Point2> plan = {centre(0, 5), centre(9, 5)};
  PathAlignCritic c(32.0, 0.5);  // two cells ahead
  ASSERT_TRUE(c.prepare(inputs(map, plan, {centre(0, 0).x, centre(0, 0).y, 0.0},
                               {centre(9, 5).x, centre(9, 5).y, 0.0})));
  double s;
  // Last pose at cell (3, 2) facing +y: read at (3, 4), one row from the path.
  ASSERT_TRUE(c.score(endingAt({centre(3, 2).x, centre(3, 2).y, M_PI / 2}), s));
  EXPECT_EQ(s, 1.0);
  // Facing -y: read at (3, 0), five rows away.
  ASSERT_TRUE(c.score(endingAt({centre(3, 2).x, centre(3, 2).y, -M_PI / 2}), s));
  EXPECT_EQ(s, 5.0);
  // Within forward_point_distance of the goal the critic's scale is 0 (skipped).
  EXPECT_GT(c.scale(), 0.0);
  ASSERT_TRUE(c.prepare(inputs(map, plan, {centre(9, 5).x - 0.4, centre(9, 5).y, 0.0},
                               {centre(9, 5).x, centre(9, 5).y, 0.0})));
  EXPECT_EQ(c.scale(), 0.0);
}

TEST(DwbMapGrid, GoalDistSeedsTheLastPointOfTheFirstStretchOnTheMap) {
  const Costmap map = map10();
  // On the map, off it, on again: the goal is the last point before leaving, counting
  // the densified points: from (0.625, 0.375) to (5, 0.3), 14 intervals of 0.3125 m, the
  // fifth inserted point (x = 2.1875, cell 8) is the last inside the 2.5 m map.
  const std::vector<Point2> plan = {centre(1, 1), centre(2, 1), {5.0, 0.3}, centre(8, 8)};
  GoalDistCritic c(24.0);
  ASSERT_TRUE(c.prepare(inputs(map, plan)));
  EXPECT_EQ(c.cellValue(8, 1), 0.0);
  EXPECT_EQ(c.cellValue(2, 1), 6.0);
  EXPECT_EQ(c.cellValue(8, 8), 7.0);
  // Without the detour, the goal is the plan's last point.
  const std::vector<Point2> straight = {centre(1, 1), centre(2, 1)};
  ASSERT_TRUE(c.prepare(inputs(map, straight)));
  EXPECT_EQ(c.cellValue(2, 1), 0.0);
  EXPECT_EQ(c.cellValue(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(c.scale(), 0.25 * 0.5 * 24.0);
}

TEST(DwbMapGrid, GoalAlignShiftsTheLocalGoalTowardTheGlobalGoal) {
  const Costmap map = map10();
  // The segment ends at cell (4, 2); the global goal lies straight up from the robot, so
  // the seed moves 0.3 m up, to cell (4, 3), not along the path (+x).
  const std::vector<Point2> plan = {centre(0, 2), centre(4, 2)};
  GoalAlignCritic c(24.0, 0.3);
  ASSERT_TRUE(c.prepare(inputs(map, plan, {centre(4, 0).x, centre(4, 0).y, 0.0},
                               {centre(4, 9).x, centre(4, 9).y, 0.0})));
  EXPECT_EQ(c.cellValue(4, 3), 0.0);
  EXPECT_EQ(c.cellValue(4, 2), 1.0);
  double s;
  // Read 0.3 m ahead of (4, 0) facing +x: cell (5, 0), 1 + 3 from the seed.
  ASSERT_TRUE(c.score(endingAt({centre(4, 0).x, centre(4, 0).y, 0.0}), s));
  EXPECT_EQ(s, 4.0);
}
