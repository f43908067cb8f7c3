#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "appld/appld.h"
#include "appld/closed_loop.hpp"
#include "appld/replay.hpp"
#include "appld/scan_features.hpp"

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
  EXPECT_EQ(appld_planner_plan_scan(p, &scan, nan_pose, vel, goal, nullptr, 0, &r),
            APPLD_ERR_INVALID);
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
  appld_scan scan{-0.5 * lidar.fov, lidar.fov / (lidar.beams - 1),
                  lidar.range_min,  lidar.range_max,
                  ranges.data(),    lidar.beams};
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  appld_plan_result r;
  EXPECT_EQ(appld_planner_plan_scan(p, &scan, pose, vel, goal, nullptr, 0, &r), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("unreachable"), std::string::npos)
      << appld_last_error();
  appld_planner_destroy(p);
  appld_world_destroy(world);
}

TEST(CApi, OutcomeNames) {
  EXPECT_EQ(APPLD_OUTCOME_SUCCESS, static_cast<int>(appld::Outcome::Success));
  EXPECT_EQ(APPLD_OUTCOME_TIMEOUT, static_cast<int>(appld::Outcome::Timeout));
  const char* names[] = {"success", "collision", "stuck", "timeout", "aborted"};
  for (int32_t i = 0; i < 5; ++i) EXPECT_STREQ(appld_outcome_name(i), names[i]);
  EXPECT_EQ(appld_outcome_name(-1), nullptr);
  EXPECT_EQ(appld_outcome_name(APPLD_OUTCOME_ABORTED + 1), nullptr);
  EXPECT_STREQ(appld_recovery_name(APPLD_RECOVERY_ROTATE), "rotate_recovery");
  EXPECT_EQ(appld_recovery_name(3), nullptr);
  EXPECT_STREQ(appld_trigger_name(APPLD_TRIGGER_OSCILLATION), "oscillation");
  EXPECT_EQ(appld_trigger_name(-1), nullptr);
}

TEST(CApi, DefaultsAreTheCppOnes) {
  int32_t bins = 0;
  double clip = 0.0;
  appld_feature_spec_default(&bins, &clip);
  EXPECT_EQ(bins, appld::ScanFeatureSpec().bins);
  EXPECT_EQ(clip, appld::ScanFeatureSpec().clip);
  EXPECT_EQ(bins, 36);
  EXPECT_EQ(clip, 2.0);
  appld_feature_spec_default(nullptr, nullptr);

  appld_lidar_config lidar;
  appld_lidar_default(&lidar);
  EXPECT_EQ(lidar.beams, 720);
  EXPECT_EQ(lidar.range_max, 30.0);
  double angle_min = 0.0, angle_increment = 0.0;
  ASSERT_EQ(appld_lidar_geometry(&lidar, &angle_min, &angle_increment), APPLD_OK);
  EXPECT_EQ(angle_min, -0.5 * lidar.fov);
  EXPECT_EQ(angle_increment, lidar.fov / 719);
  lidar.beams = 1;
  ASSERT_EQ(appld_lidar_geometry(&lidar, nullptr, &angle_increment), APPLD_OK);
  EXPECT_EQ(angle_increment, 0.0);
  EXPECT_EQ(appld_lidar_geometry(nullptr, &angle_min, &angle_increment), APPLD_ERR_INVALID);

  // Field by field, so a field list that pairs the wrong members shows.
  appld_run_config run;
  appld_run_config_default(&run);
  EXPECT_EQ((std::vector<double>{run.odom_rate, run.scan_rate, run.controller_frequency,
                                 run.epsilon, run.time_limit, run.goal_tolerance, run.stuck_window,
                                 run.stuck_distance, run.jitter}),
            (std::vector<double>{50.0, 10.0, 20.0, 0.25, 60.0, 0.35, 10.0, 0.15, 0.0}));
  EXPECT_EQ(run.seed, 0u);
  appld_replay_options replay;
  appld_replay_options_default(&replay);
  const appld::ReplayOptions r;
  EXPECT_EQ((std::vector<double>{replay.t0, replay.t1, replay.epsilon, replay.weight_v,
                                 replay.weight_omega, replay.controller_frequency, replay.jitter}),
            (std::vector<double>{r.t0, r.t1, 0.25, 1.0, 1.0, 20.0, 0.0}));
  EXPECT_EQ(replay.seed, 0u);
}

TEST(CApi, RunConfigIsReadFieldByField) {
  const int n = 100;
  std::vector<uint8_t> cells(n * n, 0);
  appld_world* world = nullptr;
  ASSERT_EQ(appld_world_create(cells.data(), n, n, 0.05, 0.0, 0.0, &world), APPLD_OK);
  appld_sim* sim = nullptr;
  ASSERT_EQ(appld_sim_create(world, "jackal", &sim), APPLD_OK);
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  appld_run_config c;
  appld_run_config_default(&c);
  c.time_limit = 0.5;
  const double start[3] = {1, 2.5, 0}, goal[3] = {4, 2.5, 0};
  appld_run* run = nullptr;
  ASSERT_EQ(appld_sim_run(sim, p, start, goal, &c, nullptr, nullptr, 0, &run), APPLD_OK)
      << appld_last_error();
  int32_t outcome = -1;
  double t = 0.0;
  ASSERT_EQ(appld_run_outcome(run, &outcome, &t), APPLD_OK);
  EXPECT_EQ(outcome, APPLD_OUTCOME_TIMEOUT);
  EXPECT_NEAR(t, 0.5, 0.021);  // the time limit, on a 50 Hz odometry tick
  appld_run_destroy(run);
  c.jitter = -1.0;
  EXPECT_EQ(appld_sim_run(sim, p, start, goal, &c, nullptr, nullptr, 0, &run), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("jitter"), std::string::npos);
  appld_planner_destroy(p);
  appld_sim_destroy(sim);
  appld_world_destroy(world);
}

TEST(CApi, GridsOutsideTheResolutionBoundsAreInvalidNotAHang) {
  // A 4 x 4 costmap at 1e-300 m per cell made plan_costmap run for ever (the inflation
  // radius in cells overflowed int); a world at that resolution was accepted.
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  const std::vector<uint8_t> cells(16, 0);
  const double pose[3] = {0, 0, 0}, vel[2] = {0, 0}, path[4] = {0, 0, 1, 1};
  appld_plan_result r;
  for (const double res : {1e-300, 1e-5, 1e300, double(NAN), -0.05}) {
    EXPECT_EQ(
        appld_planner_plan_costmap(p, cells.data(), 4, 4, res, 0, 0, pose, vel, path, 2, 2, &r),
        APPLD_ERR_INVALID)
        << res;
    EXPECT_NE(std::string(appld_last_error()).find("resolution"), std::string::npos);
    appld_world* world = nullptr;
    EXPECT_EQ(appld_world_create(cells.data(), 4, 4, res, 0, 0, &world), APPLD_ERR_INVALID);
    EXPECT_NE(std::string(appld_last_error()).find("resolution"), std::string::npos);
  }
  // The bounds themselves are usable grids.
  for (const double res : {1e-4, 1e3}) {
    EXPECT_EQ(
        appld_planner_plan_costmap(p, cells.data(), 4, 4, res, 0, 0, pose, vel, path, 2, 2, &r),
        APPLD_OK)
        << appld_last_error();
  }
  // More than 2^28 cells is refused before the mask is read (it is not that long).
  EXPECT_EQ(appld_planner_plan_costmap(p, cells.data(), 65536, 65536, 0.05, 0, 0, pose, vel, path,
                                       2, 2, &r),
            APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("2^28"), std::string::npos);
  appld_planner_destroy(p);
}
