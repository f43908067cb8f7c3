#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "appld/appld.h"
#include "appld/cycle.hpp"
#include "appld/rolling_costmap.hpp"
#include "scenes.hpp"

namespace {

// A wall 2 m ahead across the robot's way, seen by a 720-beam scan from the origin.
appld::LaserScan wallScan() {
  appld::LaserScan s;
  s.angle_min = -0.75 * M_PI;
  s.angle_increment = 1.5 * M_PI / 719;
  s.range_min = 0.1;
  s.range_max = 30.0;
  for (int i = 0; i < 720; ++i) {
    const double a = s.angle_min + i * s.angle_increment;
    const double c = std::cos(a);
    s.ranges.push_back(c > 0.2 ? 2.0 / c : INFINITY);
  }
  return s;
}

}  // namespace

TEST(Cycle, CostmapInputPlansLikeTheScanCycleOnTheSameCostmap) {
  // The costmap the scan cycle builds, handed to the costmap cycle with the same plan,
  // gives the same command: the two entry points share everything after the costmap.
  const appld::LaserScan scan = wallScan();
  const appld::Pose2D pose{0.0, 0.0, 0.0};
  const appld::Velocity vel{0.3, 0.0};
  const std::vector<appld::Point2> path = {{0.0, 0.0}, {0.5, 0.3}, {1.0, 0.6}, {1.5, 0.8}};
  const appld::Pose2D goal{1.5, 0.8, 0.0};
  for (const char* kind : {"dwa", "eband"}) {
    auto a = appld::makePlanner(kind);
    auto b = appld::makePlanner(kind);
    const appld::PlanResult from_scan = appld::planFromScan(*a, scan, pose, vel, goal, &path);
    const appld::Costmap map = appld::costmapFromScan(scan, pose);
    const appld::PlanResult from_map = appld::planFromCostmap(*b, map, pose, vel, path);
    EXPECT_EQ(from_scan.cmd.v, from_map.cmd.v) << kind;
    EXPECT_EQ(from_scan.cmd.omega, from_map.cmd.omega) << kind;
    EXPECT_EQ(from_scan.work.rollouts, from_map.work.rollouts) << kind;
    EXPECT_TRUE(from_map.valid) << kind << ": " << from_map.reason;
  }
}

TEST(Cycle, CostmapInputRejectsBadInput) {
  auto p = appld::makePlanner("dwa");
  const appld::Costmap map = scenes::costmap([](double, double) { return false; });
  const appld::Pose2D pose{0.0, 0.0, 0.0};
  EXPECT_THROW(appld::planFromCostmap(*p, map, pose, {0, 0}, {{20.0, 20.0}}), appld::Error);
  EXPECT_THROW(appld::planFromCostmap(*p, map, pose, {0, 0}, {{1.0, NAN}}), appld::Error);
  EXPECT_THROW(appld::planFromCostmap(*p, map, {NAN, 0, 0}, {0, 0}, {{1.0, 0.0}}), appld::Error);
  EXPECT_THROW(appld::planFromCostmap(*p, map, pose, {0, 0}, {{1.0, 0.0}}, {0.0, 1.0}),
               appld::Error);
}

TEST(Cycle, CostmapInputThroughTheCAbi) {
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  std::vector<std::uint8_t> lethal(100 * 100, 0);
  for (int y = 0; y < 100; ++y) lethal[y * 100 + 80] = 254;  // a wall 1.5 m ahead
  const double pose[3] = {0.0, 0.0, 0.0}, vel[2] = {0.0, 0.0};
  const double path3[] = {0.0, 0.0, 0.0, 1.0, 0.0, 0.0};  // x, y, yaw
  appld_plan_result r;
  ASSERT_EQ(appld_planner_plan_costmap(p, lethal.data(), 100, 100, 0.05, -2.5, -2.5, pose, vel,
                                       path3, 2, 3, &r),
            APPLD_OK)
      << appld_last_error();
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_GT(r.v, 0.0);  // free straight ahead up to the goal: drive forward
  EXPECT_EQ(appld_planner_plan_costmap(p, lethal.data(), 100, 100, 0.05, -2.5, -2.5, pose, vel,
                                       path3, 2, 4, &r),
            APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("columns"), std::string::npos);
  EXPECT_EQ(appld_planner_plan_costmap(p, lethal.data(), 100, 100, 0.0, -2.5, -2.5, pose, vel,
                                       path3, 2, 3, &r),
            APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("resolution"), std::string::npos);
  EXPECT_EQ(appld_planner_plan_costmap(p, nullptr, 100, 100, 0.05, -2.5, -2.5, pose, vel, path3, 2,
                                       3, &r),
            APPLD_ERR_INVALID);
  appld_planner_destroy(p);
}
