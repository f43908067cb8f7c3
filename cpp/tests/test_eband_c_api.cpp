#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "appld/appld.h"

namespace {

// A free 100 x 100 grid at 0.05 m centred on the origin and a straight plan along x
// whose yaws the band's end takes over.
struct Cycle {
  std::vector<uint8_t> lethal = std::vector<uint8_t>(100 * 100, 0);
  std::vector<double> path = {0.0, 0.0, 0.0, 1.5, 0.0, 0.5};
  int run(appld_planner* p, double x, appld_plan_result* r) {
    const double pose[3] = {x, 0.0, 0.0}, vel[2] = {0.0, 0.0};
    return appld_planner_plan_costmap(p, lethal.data(), 100, 100, 0.05, -2.5, -2.5, pose, vel,
                                      path.data(), 2, 3, r);
  }
};

}  // namespace

TEST(EbandCApi, BandAfterEachCycleAndReset) {
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("eband", &p), APPLD_OK);
  int64_t n = -1;
  ASSERT_EQ(appld_planner_band(p, nullptr, 0, &n), APPLD_OK) << appld_last_error();
  EXPECT_EQ(n, 0);

  Cycle c;
  appld_plan_result r;
  ASSERT_EQ(c.run(p, 0.0, &r), APPLD_OK) << appld_last_error();
  ASSERT_EQ(r.valid, 1) << r.reason;
  ASSERT_EQ(appld_planner_band(p, nullptr, 0, &n), APPLD_OK);
  ASSERT_EQ(n, 3);  // robot, the midpoint setPlan inserted, the plan's end
  std::vector<double> band(4 * 3, NAN);
  ASSERT_EQ(appld_planner_band(p, band.data(), 3, &n), APPLD_OK);
  const double e = std::log(252.0) / 10.0;
  const std::vector<double> want = {0.0, 0.0, 0.0, e, 0.75, 0.0, 0.25, e, 1.5, 0.0, 0.5, e};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(band[i], want[i], 1e-12) << i;
  // A short buffer gets the first rows and still the full count.
  std::vector<double> one(4, NAN);
  ASSERT_EQ(appld_planner_band(p, one.data(), 1, &n), APPLD_OK);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(one[3], band[3]);

  ASSERT_EQ(appld_planner_reset(p), APPLD_OK);
  ASSERT_EQ(appld_planner_band(p, nullptr, 0, &n), APPLD_OK);
  EXPECT_EQ(n, 0);

  EXPECT_EQ(appld_planner_band(p, nullptr, 2, &n), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("out"), std::string::npos);
  EXPECT_EQ(appld_planner_band(p, band.data(), -1, &n), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("capacity"), std::string::npos);
  EXPECT_EQ(appld_planner_band(nullptr, nullptr, 0, &n), APPLD_ERR_INVALID);
  appld_planner_destroy(p);
}

TEST(EbandCApi, OtherPlannersHaveNoBand) {
  appld_planner* p = nullptr;
  ASSERT_EQ(appld_planner_create("dwa", &p), APPLD_OK);
  int64_t n = 0;
  EXPECT_EQ(appld_planner_band(p, nullptr, 0, &n), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("'dwa' has no band"), std::string::npos)
      << appld_last_error();
  EXPECT_EQ(appld_planner_reset(p), APPLD_OK);
  appld_planner_destroy(p);
}
