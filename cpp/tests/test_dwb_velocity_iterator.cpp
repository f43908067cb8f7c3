// DWB's sample set, worked by hand from OneDVelocityIterator and XYThetaIterator.
#include <gtest/gtest.h>

#include "appld/dwb/velocity_iterator.hpp"

using namespace appld;
using namespace appld::dwb;

namespace {

KinematicParameters defaults() { return KinematicParameters::from(DwbParams(), DwbFixedConfig()); }

}  // namespace

TEST(DwbVelocityIterator, ThetaSamplesInsertAnExactZero) {
  // [-1, 1] in 20 samples steps by 2/19; the step from -1/19 to 1/19 crosses 0, which is
  // yielded first: 21 values.
  OneDVelocityIterator it(0.0, -1.0, 1.0, 3.2, -3.2, 1.7, 20);
  std::vector<double> v;
  for (; !it.finished(); it.next()) v.push_back(it.velocity());
  ASSERT_EQ(v.size(), 21u);
  EXPECT_DOUBLE_EQ(v[0], -1.0);
  EXPECT_NEAR(v[9], -1.0 + 9 * 2.0 / 19, 1e-12);
  EXPECT_EQ(v[10], 0.0);
  EXPECT_NEAR(v[11], -1.0 + 10 * 2.0 / 19, 1e-12);
  EXPECT_NEAR(v[20], 1.0, 1e-12);
}

TEST(DwbVelocityIterator, DefaultGridIs20By21WithoutStandingStill) {
  std::vector<Velocity> twists;
  // The standard generator's window step is sim_time: 2.5 m/s^2 * 1.7 s covers [0, 0.26].
  sampleTwists({0.0, 0.0}, defaults(), 1.7, 20, 20, twists);
  ASSERT_EQ(twists.size(), 20u * 21u - 1u);
  // x outer, theta inner; (0, 0) is skipped, so (0, 1/19) follows (0, -1/19).
  EXPECT_EQ(twists[0].v, 0.0);
  EXPECT_DOUBLE_EQ(twists[0].omega, -1.0);
  EXPECT_EQ(twists[10].v, 0.0);
  EXPECT_NEAR(twists[10].omega, 1.0 / 19, 1e-12);
  EXPECT_NEAR(twists[20].v, 0.26 / 19, 1e-12);
  EXPECT_DOUBLE_EQ(twists[20].omega, -1.0);
  EXPECT_NEAR(twists.back().v, 0.26, 1e-9);
  EXPECT_NEAR(twists.back().omega, 1.0, 1e-9);
}

TEST(DwbVelocityIterator, WindowIsWhatOneStepReaches) {
  // LimitedAccel's window: 0.05 s from (0.1, 0): x in [max(0, 0.1 - 2.5 * 0.05), min(0.26,
  // 0.1 + 0.125)] = [0, 0.225]; theta in [-0.16, 0.16].
  std::vector<Velocity> twists;
  sampleTwists({0.1, 0.0}, defaults(), 0.05, 3, 3, twists);
  ASSERT_EQ(twists.size(), 3u * 3u - 1u);
  EXPECT_EQ(twists[0].v, 0.0);
  EXPECT_NEAR(twists[0].omega, -0.16, 1e-12);
  EXPECT_NEAR(twists.back().v, 0.225, 1e-12);
  EXPECT_NEAR(twists.back().omega, 0.16, 1e-12);
  // Odometry beyond the limits is clamped into them first.
  OneDVelocityIterator fast(5.0, 0.0, 0.26, 2.5, -2.5, 0.05, 3);
  EXPECT_NEAR(fast.velocity(), 0.26 - 0.125, 1e-12);
}

TEST(DwbVelocityIterator, ValidSpeed) {
  KinematicParameters k = defaults();
  EXPECT_FALSE(k.isValidSpeed(0.0, 0.0));
  EXPECT_TRUE(k.isValidSpeed(0.26, 0.0));
  EXPECT_FALSE(k.isValidSpeed(0.27, 0.0));  // above max_speed_xy (= max_vel_x)
  k.min_speed_xy = 0.1;
  k.min_speed_theta = 0.2;
  EXPECT_FALSE(k.isValidSpeed(0.05, 0.1));  // too slow in both
  EXPECT_TRUE(k.isValidSpeed(0.05, 0.3));
  EXPECT_TRUE(k.isValidSpeed(0.15, 0.0));
}
