#include <gtest/gtest.h>

#include <cmath>
#include <memory>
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
    appld::NavigationFunction nav(map, goal, config);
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

namespace {

// A random map of posts on w x h cells at 0.05 m, with the goal cell kept free.
std::vector<std::uint8_t> randomPosts(std::mt19937& rng, int w, int h, int posts) {
  std::vector<std::uint8_t> lethal(static_cast<std::size_t>(w) * h, 0);
  for (int k = 0; k < posts; ++k) lethal[rng() % lethal.size()] = 1;
  return lethal;
}

void expectSamePath(const std::vector<appld::Point2>& a, const std::vector<appld::Point2>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].x, b[k].x);
    ASSERT_EQ(a[k].y, b[k].y);
  }
}

}  // namespace

TEST(GlobalPlanner, StartsInAnyOrderGetTheWholeSearchsPaths) {
  // The search stops once a start is settled and resumes for the next: queried in a
  // random order, with a fresh function per first query, every path is the reference's.
  std::mt19937 rng(5);
  const appld::GlobalPlannerConfig config = appld::globalPlannerFor(0.2);
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int w = 30 + static_cast<int>(rng() % 20), h = 30 + static_cast<int>(rng() % 20);
    std::vector<std::uint8_t> lethal = randomPosts(rng, w, h, 8);
    lethal[static_cast<std::size_t>(h / 2) * w + w / 2] = 0;
    const appld::Costmap map(lethal, w, h, 0.05, {0.0, 0.0});
    if (map.distanceAt(w / 2, h / 2) <= config.inflation.inscribed_radius + 1e-6) continue;
    const appld::Point2 goal = map.cellCenter(w / 2, h / 2);
    const int goal_cell = static_cast<int>(map.index(w / 2, h / 2));
    const appld_reference::Navigation ref = appld_reference::navigation(map, goal_cell, config);
    appld::NavigationFunction shared(map, goal, config);
    for (int q = 0; q < 40; ++q) {
      const int x = static_cast<int>(rng() % w), y = static_cast<int>(rng() % h);
      const std::size_t i = map.index(x, y);
      if (!std::isfinite(ref.potential[i]) || static_cast<int>(i) == goal_cell) continue;
      const appld::Point2 start = map.cellCenter(x, y);
      std::vector<appld::Point2> expected{start};
      for (int c = static_cast<int>(i); c != goal_cell; c = ref.next[c])
        expected.push_back(map.cellCenter(c % w, c / w));
      expected.push_back(goal);
      expectSamePath(shared.pathFrom(start), expected);
      appld::NavigationFunction fresh(map, goal, config);
      expectSamePath(fresh.pathFrom(start), expected);
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
}

TEST(GlobalPlanner, UpdateKeepsThePopsBeforeTheFirstChangedCell) {
  // 4 m x 4 m, goal near the left edge, the robot 1 m to its right: the search settles
  // the cells up to about 1 m from the goal. A post at the far right is out of its
  // reach (all kept); one between robot and goal is read half-way (the pops before
  // kept); one next to the goal is read by its first pop (started over). Every path
  // equals a fresh function's on the new map.
  const appld::GlobalPlannerConfig config = appld::globalPlannerFor(0.2);
  const int n = 80;
  const std::vector<std::uint8_t> empty(n * n, 0);
  const appld::Costmap before(empty, n, n, 0.05, {0.0, 0.0});
  const appld::Point2 goal{0.5, 2.0}, robot{1.5, 2.0};
  appld::NavigationFunction nav(before, goal, config);
  ASSERT_EQ(nav.pathFrom(robot).size(), 22u);  // the start, 20 cells, the goal
  const std::size_t settled = nav.update(before);
  EXPECT_GT(settled, 400u);  // at least the disc of radius 20 cells around the goal
  const std::vector<appld::Point2> starts{robot, {3.0, 1.0}, {3.0, 3.5}, {0.6, 2.2}};

  std::vector<std::uint8_t> far = empty;
  far[40 * n + 75] = 1;  // (3.775, 2.025)
  const appld::Costmap far_map(far, n, n, 0.05, {0.0, 0.0});
  EXPECT_EQ(nav.update(far_map), settled);
  appld::NavigationFunction fresh_far(far_map, goal, config);
  for (const appld::Point2& start : starts)
    expectSamePath(nav.pathFrom(start), fresh_far.pathFrom(start));

  std::vector<std::uint8_t> near = far;
  near[40 * n + 25] = 1;  // (1.275, 2.025), on the straight path
  const appld::Costmap near_map(near, n, n, 0.05, {0.0, 0.0});
  appld::NavigationFunction again(far_map, goal, config);
  again.pathFrom(robot);
  const std::size_t kept = again.update(near_map);
  EXPECT_GT(kept, 0u);
  EXPECT_LT(kept, settled);
  appld::NavigationFunction fresh_near(near_map, goal, config);
  for (const appld::Point2& start : starts)
    expectSamePath(again.pathFrom(start), fresh_near.pathFrom(start));
  EXPECT_NE(again.pathFrom(robot).size(), 22u);

  std::vector<std::uint8_t> at_goal = empty;
  at_goal[40 * n + 7] = 1;  // (0.375, 2.025), beside the goal's cell
  const appld::Costmap goal_map(at_goal, n, n, 0.05, {0.0, 0.0});
  EXPECT_EQ(nav.update(goal_map), 0u);
  appld::NavigationFunction fresh_goal(goal_map, goal, config);
  for (const appld::Point2& start : starts)
    expectSamePath(nav.pathFrom(start), fresh_goal.pathFrom(start));

  const appld::Costmap other(std::vector<std::uint8_t>(n * (n + 1), 0), n, n + 1, 0.05, {0.0, 0.0});
  EXPECT_THROW(nav.update(other), appld::Error);
}

TEST(GlobalPlanner, UpdatedSearchesEqualFreshOnes) {
  // Random sequences of maps that differ by a few flipped cells, as a sensed costmap's
  // snapshots do: after each update the paths from random starts are a fresh search's,
  // and the search was kept whole, in part and not at all.
  std::mt19937 rng(23);
  const appld::GlobalPlannerConfig config = appld::globalPlannerFor(0.2);
  int kept = 0, partly = 0, restarted = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 60, h = 40;
    std::vector<std::uint8_t> lethal = randomPosts(rng, w, h, 10);
    const int gx = 5, gy = h / 2;
    const appld::Point2 goal{(gx + 0.5) * 0.05, (gy + 0.5) * 0.05};
    auto map = std::make_unique<appld::Costmap>(lethal, w, h, 0.05, appld::Point2{0.0, 0.0});
    if (map->distanceAt(gx, gy) <= config.inflation.inscribed_radius + 1e-6) continue;
    appld::NavigationFunction nav(*map, goal, config);
    for (int step = 0; step < 8; ++step) {
      // Mostly near the goal, so that the search often stops short of the flips.
      const int reach = step % 2 == 0 ? 12 : w - 5;
      const appld::Point2 start{0.05 * (5 + rng() % reach), 0.05 * (rng() % h)};
      try {
        nav.pathFrom(start);
      } catch (const appld::Error&) {
      }
      for (int k = 0; k < 2; ++k) {
        std::size_t c = rng() % lethal.size();
        if (c == static_cast<std::size_t>(gy) * w + gx) continue;
        lethal[c] ^= 1;
      }
      auto next = std::make_unique<appld::Costmap>(lethal, w, h, 0.05, appld::Point2{0.0, 0.0});
      std::size_t settled = 0;
      try {
        nav.pathFrom(goal);  // everything settled so far, without moving the search on
        settled = nav.update(*map);
        const std::size_t left = nav.update(*next);
        (left == settled ? kept : left == 0 ? restarted : partly) += 1;
      } catch (const appld::Error&) {
        break;  // the goal got walled in: nothing to compare
      }
      map = std::move(next);
      appld::NavigationFunction fresh(*map, goal, config);
      for (int q = 0; q < 6; ++q) {
        const appld::Point2 s{0.05 * (rng() % w) + 0.01, 0.05 * (rng() % h) + 0.01};
        std::vector<appld::Point2> a, b;
        bool a_ok = true, b_ok = true;
        try {
          a = nav.pathFrom(s);
        } catch (const appld::Error&) {
          a_ok = false;
        }
        try {
          b = fresh.pathFrom(s);
        } catch (const appld::Error&) {
          b_ok = false;
        }
        ASSERT_EQ(a_ok, b_ok);
        if (a_ok) expectSamePath(a, b);
      }
    }
  }
  EXPECT_GT(kept, 5);
  EXPECT_GT(partly, 5);
  EXPECT_GT(restarted, 0);
}
