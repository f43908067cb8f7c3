#include <gtest/gtest.h>

#include <cmath>

#include "appld/simulator.hpp"

namespace {

appld::World box(bool wall) {
  const int n = 200;
  std::vector<std::uint8_t> cells(n * n, 0);
  if (wall)
    for (int y = 0; y < n; ++y) cells[y * n + 120] = 1;  // x in [6.0, 6.05)
  return appld::World(cells, n, n, 0.05, {0.0, 0.0});
}

}  // namespace

TEST(Simulator, StraightRunEndsWhereKinematicsSays) {
  appld::Simulator sim(box(false), appld::RobotModel::byName("jackal"));
  sim.reset({2.0, 5.0, 0.0}, {1.0, 0.0});
  sim.step({1.0, 0.0}, 2.0);
  EXPECT_NEAR(sim.pose().x, 4.0, 1e-9);
  EXPECT_NEAR(sim.pose().y, 5.0, 1e-9);
  // A constant turn: a quarter circle of radius 1 m.
  sim.reset({2.0, 5.0, 0.0}, {1.0, 1.0});
  sim.step({1.0, 1.0}, M_PI / 2);
  EXPECT_NEAR(sim.pose().x, 3.0, 1e-6);
  EXPECT_NEAR(sim.pose().y, 6.0, 1e-6);
  EXPECT_NEAR(sim.pose().theta, M_PI / 2, 1e-6);
}

TEST(Simulator, RunIntoAWallIsACollision) {
  appld::Simulator sim(box(true), appld::RobotModel::byName("jackal"));
  sim.reset({5.0, 5.0, 0.0}, {1.0, 0.0});
  sim.step({1.0, 0.0}, 2.0);
  EXPECT_TRUE(sim.collided());
  // Stopped where the body's front (0.21 m ahead; padding is no body) touched the wall
  // at x = 6.0.
  EXPECT_NEAR(sim.pose().x + 0.21, 6.0, 0.02);
  EXPECT_EQ(sim.velocity().v, 0.0);
}

TEST(Simulator, UnknownRobotIsAnError) {
  EXPECT_THROW(appld::RobotModel::byName("pr2"), appld::Error);
}

TEST(Simulator, BaseFollowsItsRobotsOwnLimits) {
  // The Jackal: 4 m/s^2 and 8 rad/s^2, capped at 2 m/s and 4 rad/s.
  appld::Simulator jackal(box(false), appld::RobotModel::byName("jackal"));
  jackal.reset({2.0, 5.0, 0.0});
  jackal.step({5.0, 9.0}, 0.1);
  EXPECT_NEAR(jackal.velocity().v, 0.4, 1e-9);
  EXPECT_NEAR(jackal.velocity().omega, 0.8, 1e-9);
  jackal.step({5.0, 9.0}, 1.0);
  EXPECT_NEAR(jackal.velocity().v, 2.0, 1e-9);
  EXPECT_NEAR(jackal.velocity().omega, 4.0, 1e-9);
  // The BWIBot: 1.5 m/s^2 and 3 rad/s^2, capped at 1 m/s and 2 rad/s.
  appld::Simulator bwibot(box(false), appld::RobotModel::byName("bwibot"));
  bwibot.reset({2.0, 5.0, 0.0});
  bwibot.step({5.0, 9.0}, 0.2);
  EXPECT_NEAR(bwibot.velocity().v, 0.3, 1e-9);
  EXPECT_NEAR(bwibot.velocity().omega, 0.6, 1e-9);
  bwibot.step({5.0, 9.0}, 2.0);
  EXPECT_NEAR(bwibot.velocity().v, 1.0, 1e-9);
  EXPECT_NEAR(bwibot.velocity().omega, 2.0, 1e-9);
}
