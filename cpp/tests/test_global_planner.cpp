#include <gtest/gtest.h>

#include <cmath>

#include "appld/global_planner.hpp"

namespace {

// 4 m x 4 m at 0.05 m with a vertical wall at x = 2 m from y = 0 up to y = 3 m.
appld::Costmap wallMap(bool closed) {
  const int n = 80;
  std::vector<std::uint8_t> lethal(n * n, 0);
  for (int y = 0; y < (closed ? n : 60); ++y) lethal[y * n + 40] = 1;
  return appld::Costmap(lethal, n, n, 0.05, {0.0, 0.0});
}

}  // namespace

TEST(GlobalPlanner, GoesAroundTheWall) {
  appld::GlobalPlannerConfig config;
  const auto path = appld::planGlobalPath(wallMap(false), {1.0, 1.0}, {3.0, 1.0}, config);
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(path.front().x, 1.0, 1e-12);
  EXPECT_NEAR(path.back().x, 3.0, 1e-12);
  double top = 0.0, length = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    top = std::max(top, path[i].y);
    if (i) length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  // It must pass above the wall's end (3 m) plus the inscribed clearance.
  EXPECT_GT(top, 3.0 + 0.265);
  // Two legs of about hypot(1, 2.3) = 2.5 m each over the wall's end.
  EXPECT_GT(length, 5.0);
  EXPECT_LT(length, 6.5);
}

TEST(GlobalPlanner, UnreachableGoalIsAClearError) {
  appld::GlobalPlannerConfig config;
  try {
    appld::planGlobalPath(wallMap(true), {1.0, 1.0}, {3.0, 1.0}, config);
    FAIL() << "expected an error";
  } catch (const appld::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unreachable"), std::string::npos);
  }
  EXPECT_THROW(appld::planGlobalPath(wallMap(false), {1.0, 1.0}, {30.0, 1.0}, config),
               appld::Error);
}

TEST(GlobalPlanner, PrunePlanDropsTheFrontWhileOneMetreOrMoreAway) {
  // Points every 0.5 m along x from 0 to 3; the robot at x = 2.2: the points at 0, 0.5,
  // 1.0 lie >= 1 m away, 1.5 lies 0.7 m away and stops the pruning (the points past the
  // robot stay too).
  std::vector<appld::Point2> plan;
  for (int i = 0; i <= 6; ++i) plan.push_back({0.5 * i, 0.0});
  EXPECT_TRUE(appld::prunePlan({2.2, 0.0, 0.0}, plan));
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_DOUBLE_EQ(plan.front().x, 1.5);
  EXPECT_FALSE(appld::prunePlan({2.2, 0.0, 0.0}, plan));
  // Exactly 1 m counts as far (ROS compares distance_sq < 1).
  std::vector<appld::Point2> edge{{0.0, 0.0}, {0.5, 0.0}};
  EXPECT_TRUE(appld::prunePlan({1.0, 0.0, 0.0}, edge));
  ASSERT_EQ(edge.size(), 1u);
  // No point within 1 m: the plan is emptied.
  std::vector<appld::Point2> far{{0.0, 0.0}, {0.5, 0.0}};
  EXPECT_TRUE(appld::prunePlan({5.0, 0.0, 0.0}, far));
  EXPECT_TRUE(far.empty());
}
