#include <gtest/gtest.h>

#include <cmath>

#include "appld/dwa/dwa_planner.hpp"
#include "appld/dwa/oscillation_state.hpp"
#include "scenes.hpp"

using appld::dwa::DwaFixedConfig;
using appld::dwa::OscillationState;

TEST(OscillationState, TwoLeftRotationsForbidTheRightOnesAsRosChecksThem) {
  const DwaFixedConfig config;
  OscillationState s;
  EXPECT_TRUE(s.allowsRotation(-1.0));
  EXPECT_TRUE(s.allowsRotation(1.0));
  EXPECT_FALSE(s.allowsRotation(0.0));  // a zero sample is never taken
  s.afterLegal(0.0, 0.5, {1.0, 1.0, 0.0}, config);
  EXPECT_TRUE(s.rotatingLeft());
  EXPECT_FALSE(s.stuckLeft());
  s.afterLegal(0.0, 0.5, {1.0, 1.0, 0.2}, config);
  EXPECT_TRUE(s.stuckLeft());
  // createTrajectories refuses a right turn while stuck_left is set (and a left one
  // while stuck_right is): each direction tests the other's flag.
  EXPECT_FALSE(s.allowsRotation(-1.0));
  EXPECT_TRUE(s.allowsRotation(1.0));
}

TEST(OscillationState, FlagsClearPastOscillationResetDist) {
  const DwaFixedConfig config;  // oscillation_reset_dist 0.05
  OscillationState s;
  s.afterLegal(0.0, -0.5, {0.0, 0.0, 0.0}, config);
  s.afterLegal(0.0, -0.5, {0.0, 0.0, 0.0}, config);
  ASSERT_TRUE(s.stuckRight());
  // A forward command does not move the reference point; 0.04 m from it is not enough.
  s.afterLegal(0.3, 0.0, {0.04, 0.0, 0.0}, config);
  EXPECT_TRUE(s.stuckRight());
  s.afterLegal(0.3, 0.0, {0.06, 0.0, 0.0}, config);
  EXPECT_FALSE(s.stuckRight());
  EXPECT_FALSE(s.rotatingRight());
  EXPECT_TRUE(s.allowsRotation(1.0));
}

TEST(OscillationState, EscapeStartsOnlyWhenBackingUpCanReachThePlan) {
  const DwaFixedConfig config;
  OscillationState s;
  s.afterEscape(false, {0.0, 0.0, 0.0}, config);
  EXPECT_FALSE(s.escaping());
  s.afterEscape(true, {0.0, 0.0, 0.0}, config);
  EXPECT_TRUE(s.escaping());
  // A later escape cycle keeps the first reference pose.
  s.afterEscape(true, {-0.06, 0.0, 0.0}, config);
  EXPECT_TRUE(s.escaping());
  s.afterLegal(0.0, 0.5, {-0.101, 0.0, 0.0}, config);
  EXPECT_FALSE(s.escaping());
}

namespace {

// A round pocket (walls from 0.47 m) with one corridor out, 0.70 m wide, along `dir`.
appld::Costmap pocketOpenTo(double dir) {
  return scenes::costmap([dir](double x, double y) {
    const double along = x * std::cos(dir) + y * std::sin(dir);
    const double across = -x * std::sin(dir) + y * std::cos(dir);
    const bool corridor = along > 0.0 && std::fabs(across) < 0.35;
    const double r = std::hypot(x, y);
    return r >= 0.47 && !corridor && r < 1.5;
  });
}

}  // namespace

TEST(Dwa, OscillationFlagsForbidTurningBack) {
  // Open behind: the planner turns right twice in place (no forward rollout is legal),
  // which sets stuck_right.
  scenes::Frame behind(pocketOpenTo(M_PI), {0, 0}, {-3.0, 0.0, M_PI});
  // Open to the left: a fresh planner turns left toward the goal there.
  scenes::Frame left(pocketOpenTo(M_PI / 2), {0, 0}, {0.0, 3.0, M_PI / 2});
  appld::dwa::DwaPlanner fresh;
  const auto l = fresh.plan(left.view(), {0, 0, 0}, {0.0, 0.0});
  ASSERT_TRUE(l.valid) << l.reason;
  EXPECT_EQ(l.cmd.v, 0.0);
  EXPECT_GT(l.cmd.omega, 0.0);

  appld::dwa::DwaPlanner dwa;
  for (int k = 0; k < 2; ++k) {
    const auto r = dwa.plan(behind.view(), {0, 0, 0}, {0.0, 0.0});
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_LT(r.cmd.omega, 0.0);
  }
  ASSERT_TRUE(dwa.state().stuckRight());
  // Still at the same spot: the left turns are refused.
  const auto r = dwa.plan(left.view(), {0, 0, 0}, {0.0, 0.0});
  EXPECT_LE(r.cmd.omega, 0.0);
  // reset() forgets the flags.
  dwa.reset();
  EXPECT_EQ(dwa.plan(left.view(), {0, 0, 0}, {0.0, 0.0}).cmd.omega, l.cmd.omega);
}
