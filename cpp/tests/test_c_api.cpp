#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "appld/appld.h"

TEST(CApi, SpecOfDwa) {
  int32_t n = 0;
  ASSERT_EQ(appld_planner_spec_size("dwa", &n), APPLD_OK);
  ASSERT_EQ(n, 8);
  appld_param_spec s;
  ASSERT_EQ(appld_planner_spec_get("dwa", 2, &s), APPLD_OK);
  EXPECT_STREQ(s.name, "vx_samples");
  EXPECT_EQ(s.integer, 1);
  EXPECT_EQ(s.lower, 3);
  EXPECT_EQ(s.upper, 20);
}

TEST(CApi, ErrorsBecomeCodesAndMessages) {
  int32_t n = 0;
  EXPECT_EQ(appld_planner_spec_size("teb", &n), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("unknown planner"), std::string::npos);
  appld_planner* p = nullptr;
  EXPECT_EQ(appld_planner_create(nullptr, &p), APPLD_ERR_INVALID);
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  const double bad[8] = {0.5, 1.57, 6, 20, 0.1, 0.75, 1.0, 0.9};
  EXPECT_EQ(appld_planner_set_params(p, bad, 8), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("inflation_radius"), std::string::npos);
  appld_planner_destroy(p);
}

TEST(CApi, PlanFromScanOpenSpace) {
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  std::vector<double> ranges(720, INFINITY);
  appld_scan scan{-2.356, 4.712 / 719, 0.1, 30.0, ranges.data(), 720};
  const double pose[3] = {0, 0, 0}, vel[2] = {0.5, 0}, goal[3] = {8, 0, 0};
  appld_plan_result r;
  ASSERT_EQ(appld_planner_plan_scan(p, &scan, pose, vel, goal, nullptr, 0, &r), APPLD_OK)
      << appld_last_error();
  EXPECT_EQ(r.valid, 1);
  EXPECT_NEAR(r.v, 0.5, 1e-9);
  const double nan_pose[3] = {NAN, 0, 0};
  EXPECT_EQ(appld_planner_plan_scan(p, &scan, nan_pose, vel, goal, nullptr, 0, &r), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("pose"), std::string::npos);
  appld_planner_destroy(p);
}

TEST(CApi, UnreachableGoalIsInvalidNamingTheProblem) {
  // A closed ring around the robot, inside the costmap's marking range.
  const int n = 200;
  std::vector<uint8_t> cells(n * n, 0);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double r = std::hypot((x + 0.5) * 0.05 - 5.0, (y + 0.5) * 0.05 - 5.0);
      if (r > 1.5 && r < 1.6) cells[y * n + x] = 1;
    }
  appld_world* world = nullptr;
  ASSERT_EQ(appld_world_create(cells.data(), n, n, 0.05, -5.0, -5.0, &world), APPLD_OK);
  appld_lidar_config lidar;
  appld_lidar_default(&lidar);
  lidar.fov = 2 * M_PI * 0.999;
  lidar.noise_std = 0.0;
  std::vector<double> ranges(lidar.beams);
  const double pose[3] = {0, 0, 0}, vel[2] = {0, 0}, goal[3] = {4, 0, 0};
  ASSERT_EQ(appld_world_scan(world, pose, &lidar, 0, ranges.data(), lidar.beams), APPLD_OK);
  appld_scan scan{-0.5 * lidar.fov, lidar.fov / (lidar.beams - 1), lidar.range_min, lidar.range_max,
                  ranges.data(), lidar.beams};
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  appld_plan_result r;
  EXPECT_EQ(appld_planner_plan_scan(p, &scan, pose, vel, goal, nullptr, 0, &r), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("unreachable"), std::string::npos) << appld_last_error();
  appld_planner_destroy(p);
  appld_world_destroy(world);
}
