#include <gtest/gtest.h>

#include "appld/dwa/map_grid_critic.hpp"
#include "appld/path_distance_map.hpp"

namespace {

// A 7 x 5 grid (0.1 m cells) with a lethal wall at column 3, rows 0..2:
//   y=4  . . . . . . .
//   y=3  . . . . . . .
//   y=2  . . . # . . .
//   y=1  . . . # . . .
//   y=0  . . . # . . .
appld::Costmap handDrawn() {
  std::vector<std::uint8_t> lethal(7 * 5, 0);
  for (int y = 0; y <= 2; ++y) lethal[y * 7 + 3] = 1;
  return appld::Costmap(lethal, 7, 5, 0.1, {0.0, 0.0});
}

}  // namespace

TEST(PathDistanceMaps, BfsDistancesOnHandDrawnGrid) {
  const appld::Costmap map = handDrawn();
  // Path along row 4 from x=0 to x=6 (cell centres).
  const std::vector<appld::Point2> path = {{0.05, 0.45}, {0.65, 0.45}};
  // Inscribed radius below one cell: only the lethal cells are blocked.
  const auto m = appld::computePathDistanceMaps(map, path, 0.05);
  ASSERT_TRUE(m.has_path);
  auto at = [&](const std::vector<std::uint16_t>& v, int x, int y) { return v[y * 7 + x]; };
  EXPECT_EQ(at(m.path_dist, 0, 4), 0);
  EXPECT_EQ(at(m.path_dist, 0, 0), 4);
  EXPECT_EQ(at(m.path_dist, 2, 1), 3);
  EXPECT_EQ(at(m.path_dist, 3, 1), appld::PathDistanceMaps::kUnreachable);  // wall
  // Goal is the last path cell, (6, 4).
  EXPECT_EQ(at(m.goal_dist, 6, 4), 0);
  EXPECT_EQ(at(m.goal_dist, 6, 0), 4);
  EXPECT_EQ(at(m.goal_dist, 0, 0), 10);  // 6 across + 4 up, the wall is not in the way
  // From (2,0) a monotone route up column 2 and along row 3 passes the wall's top:
  // 4 + 4 = 8 steps. From (4,0), right of the wall, also 2 + 4 = 6.
  EXPECT_EQ(at(m.goal_dist, 2, 0), 8);
  EXPECT_EQ(at(m.goal_dist, 4, 0), 6);
  // Path distance from (4,0): straight up to row 4, 4 steps.
  EXPECT_EQ(at(m.path_dist, 4, 0), 4);
}

TEST(PathDistanceMaps, InscribedCellsAreBlocked) {
  const appld::Costmap map = handDrawn();
  const std::vector<appld::Point2> path = {{0.05, 0.45}, {0.65, 0.45}};
  const auto m = appld::computePathDistanceMaps(map, path, 0.1);
  // (2,1) is 0.1 m from the wall: blocked at inscribed radius 0.1.
  EXPECT_EQ(m.path_dist[1 * 7 + 2], appld::PathDistanceMaps::kUnreachable);
  EXPECT_EQ(m.path_dist[1 * 7 + 1], 3);
}

TEST(PathDistanceMaps, PathOutsideWindowHasNoPath) {
  const appld::Costmap map = handDrawn();
  const std::vector<appld::Point2> path = {{5.0, 5.0}, {6.0, 6.0}};
  const auto m = appld::computePathDistanceMaps(map, path, 0.05);
  EXPECT_FALSE(m.has_path);
}

TEST(PathDistanceMaps, GoalDistanceAsMapGridHoldsIt) {
  // 7 x 5 at 0.1 m; path along row 4, so the local goal is (6, 4).
  //   y=4  . . . . . . .
  //   y=3  . # # # . . .
  //   y=2  . # o # . . .    o: free but walled in
  //   y=1  . # # # . # #
  //   y=0  . . . . . # #    a 2 x 2 block at the corner
  std::vector<std::uint8_t> lethal(7 * 5, 0);
  for (int x = 1; x <= 3; ++x) lethal[3 * 7 + x] = lethal[1 * 7 + x] = 1;
  lethal[2 * 7 + 1] = lethal[2 * 7 + 3] = 1;
  for (int y = 0; y <= 1; ++y) lethal[y * 7 + 5] = lethal[y * 7 + 6] = 1;
  const appld::Costmap map(lethal, 7, 5, 0.1, {0.0, 0.0});
  const auto m = appld::computePathDistanceMaps(map, {{0.05, 0.45}, {0.65, 0.45}}, 0.05);
  ASSERT_TRUE(m.has_path);
  using appld::dwa::mapGridGoalDistance;
  // Reached: the BFS distance, 6 across and 4 down.
  EXPECT_EQ(mapGridGoalDistance(m, map, 0, 0, 0.05), 10.0);
  // Blocked next to a reached cell: MapGrid's obstacleCosts(), the cell count.
  EXPECT_EQ(mapGridGoalDistance(m, map, 1, 3, 0.05), 35.0);
  EXPECT_EQ(mapGridGoalDistance(m, map, 5, 0, 0.05), 35.0);
  // Never met by the BFS: unreachableCellCosts(), one more, whether free or blocked.
  EXPECT_EQ(mapGridGoalDistance(m, map, 2, 2, 0.05), 36.0);
  EXPECT_EQ(mapGridGoalDistance(m, map, 6, 0, 0.05), 36.0);
}
