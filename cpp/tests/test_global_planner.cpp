#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "appld/global_planner.hpp"
#include "reference_navigation.hpp"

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

TEST(GlobalPlanner, NavigationFunctionIsTheStraightforwardDijkstra) {
  // Random maps (posts and walls, some cells on the inflation thresholds): every start's
  // traced path is the reference search's chain of parents, point for point.
  std::mt19937 rng(11);
  const appld::GlobalPlannerConfig config = appld::globalPlannerFor(0.2);
  int maps = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 20 + static_cast<int>(rng() % 40), h = 20 + static_cast<int>(rng() % 40);
    std::vector<std::uint8_t> lethal(static_cast<std::size_t>(w) * h, 0);
    const int posts = static_cast<int>(rng() % 12);
    for (int k = 0; k < posts; ++k) lethal[rng() % lethal.size()] = 1;
    const int gx = static_cast<int>(rng() % w), gy = static_cast<int>(rng() % h);
    lethal[static_cast<std::size_t>(gy) * w + gx] = 0;
    const appld::Costmap map(lethal, w, h, 0.05, {0.0, 0.0});
    // A goal in a free cell, so that neither search moves it.
    if (map.distanceAt(gx, gy) <= config.inflation.inscribed_radius + appld::kDistanceTolerance)
      continue;
    const appld::Point2 goal = map.cellCenter(gx, gy);
    const appld::NavigationFunction nav(map, goal, config);
    const int goal_cell = static_cast<int>(map.index(gx, gy));
    const appld_reference::Navigation ref = appld_reference::navigation(map, goal_cell, config);
    int compared = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = map.index(x, y);
        if (!std::isfinite(ref.potential[i]) || static_cast<int>(i) == goal_cell) continue;
        const appld::Point2 start = map.cellCenter(x, y);
        const std::vector<appld::Point2> path = nav.pathFrom(start);
        std::vector<appld::Point2> expected{start};
        for (int c = static_cast<int>(i); c != goal_cell; c = ref.next[c])
          expected.push_back(map.cellCenter(c % w, c / w));
        expected.push_back(goal);
        ASSERT_EQ(path.size(), expected.size()) << "trial " << trial << " cell " << x << "," << y;
        for (std::size_t k = 0; k < path.size(); ++k) {
          ASSERT_EQ(path[k].x, expected[k].x);
          ASSERT_EQ(path[k].y, expected[k].y);
        }
        ++compared;
      }
    }
    EXPECT_GT(compared, 0);
    ++maps;
  }
  EXPECT_GE(maps, 20);
}
