#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "appld/appld.h"
#include "appld/deploy/adaptive_planner.hpp"
#include "deploy_fixtures.hpp"

namespace {

// 8 beams over 180 degrees; `near` puts a return at 1 m in the first sector (beams 0-3),
// which the small model's classifier calls context 1.
appld::LaserScan scan8(bool near) {
  appld::LaserScan s;
  s.angle_min = -1.5707963267948966;
  s.angle_increment = 0.4487989505128276;
  s.range_min = 0.1;
  s.range_max = 30.0;
  s.ranges.assign(8, INFINITY);
  if (near) s.ranges[1] = 1.0;
  return s;
}

appld::Model small() { return appld::parseModel(deploy_test::smallModel().dump()); }

}  // namespace

TEST(DeployAdaptive, SwitchesThetaWhenTheFilteredContextChanges) {
  appld::AdaptivePlanner p(small());
  EXPECT_EQ(p.kind(), "dwa");
  EXPECT_EQ(p.context(), -1);
  EXPECT_DOUBLE_EQ(p.params()[0], 0.5);
  EXPECT_EQ(p.update(scan8(false)), 0);
  EXPECT_EQ(p.update(scan8(true)), 0);  // one spurious frame (window 3)
  EXPECT_EQ(p.rawContext(), 1);
  EXPECT_DOUBLE_EQ(p.params()[0], 0.5);
  EXPECT_EQ(p.update(scan8(true)), 1);  // 2 of 3
  EXPECT_DOUBLE_EQ(p.params()[0], 0.3);
  EXPECT_EQ(p.switches(), 1);
  for (int i = 0; i < 3; ++i) p.update(scan8(false));
  EXPECT_EQ(p.context(), 0);
  EXPECT_DOUBLE_EQ(p.params()[0], 0.5);
  EXPECT_EQ(p.switches(), 2);
  p.reset();
  EXPECT_EQ(p.context(), -1);
  EXPECT_EQ(p.switches(), 0);
}

TEST(DeployAdaptive, WrongBeamCountIsAnError) {
  appld::AdaptivePlanner p(small());
  appld::LaserScan s = scan8(false);
  s.ranges.resize(720, INFINITY);
  try {
    p.update(s);
    FAIL() << "expected an error";
  } catch (const appld::Error& e) {
    EXPECT_NE(std::string(e.what()).find("720 beams"), std::string::npos) << e.what();
  }
}

TEST(DeployAdaptive, PlansWithTheContextsTheta) {
  appld::AdaptivePlanner p(small());
  for (int i = 0; i < 3; ++i) p.update(scan8(true));
  ASSERT_EQ(p.context(), 1);
  const appld::PlanResult r = p.planScan(scan8(true), {0, 0, 0}, {0.2, 0}, {3, 0, 0});
  EXPECT_TRUE(r.valid) << r.reason;
  EXPECT_LE(r.cmd.v, 0.3 + 1e-12);
  // The same cycle through a plain planner with context 1's theta gives the same command.
  auto plain = appld::makePlanner("dwa");
  plain->setParams(p.model().contexts[1].params);
  const appld::PlanResult q =
      appld::planFromScan(*plain, scan8(true), {0, 0, 0}, {0.2, 0}, {3, 0, 0});
  EXPECT_EQ(r.cmd.v, q.cmd.v);
  EXPECT_EQ(r.cmd.omega, q.cmd.omega);
}

TEST(DeployCApi, ModelAccessorsClassifyAndErrors) {
  const std::string text = deploy_test::smallModel().dump();
  appld_model* m = nullptr;
  ASSERT_EQ(appld_model_parse(text.c_str(), &m), APPLD_OK) << appld_last_error();
  const char* kind = nullptr;
  int32_t n = 0, window = 0, beams = 0;
  ASSERT_EQ(appld_model_planner_kind(m, &kind), APPLD_OK);
  EXPECT_STREQ(kind, "dwa");
  ASSERT_EQ(appld_model_context_count(m, &n), APPLD_OK);
  EXPECT_EQ(n, 2);
  ASSERT_EQ(appld_model_window(m, &window), APPLD_OK);
  EXPECT_EQ(window, 3);
  ASSERT_EQ(appld_model_beams(m, &beams), APPLD_OK);
  EXPECT_EQ(beams, 8);
  double theta[8];
  ASSERT_EQ(appld_model_context_params(m, 1, theta, 8), APPLD_OK);
  EXPECT_DOUBLE_EQ(theta[0], 0.3);
  EXPECT_EQ(appld_model_context_params(m, 2, theta, 8), APPLD_ERR_INVALID);
  EXPECT_EQ(appld_model_context_params(m, 0, theta, 7), APPLD_ERR_INVALID);

  appld_adaptive* a = nullptr;
  ASSERT_EQ(appld_adaptive_create(m, &a), APPLD_OK);
  appld_model_destroy(m);  // the planner keeps the model alive
  const appld::LaserScan near = scan8(true);
  int32_t raw = -5, filtered = -5;
  ASSERT_EQ(appld_adaptive_classify(a, near.ranges.data(), 8, &raw, &filtered), APPLD_OK);
  EXPECT_EQ(raw, 1);
  EXPECT_EQ(filtered, 1);
  std::vector<double> wide(720, INFINITY);
  EXPECT_EQ(appld_adaptive_classify(a, wide.data(), 720, &raw, &filtered), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("8-beam"), std::string::npos);

  appld_scan s{near.angle_min, near.angle_increment, near.range_min,
               near.range_max, near.ranges.data(),   8};
  const double pose[3] = {0, 0, 0}, vel[2] = {0.2, 0}, goal[3] = {3, 0, 0};
  appld_plan_result r;
  int32_t ctx = -1;
  ASSERT_EQ(appld_adaptive_plan_scan(a, &s, pose, vel, goal, nullptr, 0, &r, &ctx), APPLD_OK)
      << appld_last_error();
  EXPECT_EQ(ctx, 1);
  int64_t switches = -1;
  ASSERT_EQ(appld_adaptive_state(a, &ctx, &switches), APPLD_OK);
  EXPECT_EQ(switches, 0);
  appld_adaptive_destroy(a);

  EXPECT_EQ(appld_model_load("/nonexistent.json", &m), APPLD_ERR_INVALID);
  EXPECT_EQ(appld_model_parse("{\"format\": \"appld.model\"", &m), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("not valid JSON"), std::string::npos);
}
