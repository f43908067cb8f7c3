#include <gtest/gtest.h>

#include <cmath>

#include "appld/ray_caster.hpp"

namespace {

appld::World wallWorld() {
  // 10 m x 10 m at 0.05 m; a wall filling column x in [7.0, 7.05).
  const int w = 200, h = 200;
  std::vector<std::uint8_t> cells(w * h, 0);
  for (int y = 0; y < h; ++y) cells[y * w + 140] = 1;
  return appld::World(cells, w, h, 0.05, {0.0, 0.0});
}

}  // namespace

TEST(RayCaster, WallAtKnownDistance) {
  const appld::World world = wallWorld();
  EXPECT_NEAR(appld::castRay(world, 5.0, 5.0, 0.0, 30.0), 2.0, 1e-5);
  // At 60 degrees the beam travels 2 / cos(60) = 4 m to the wall.
  EXPECT_NEAR(appld::castRay(world, 5.0, 5.0, M_PI / 3, 30.0), 4.0, 0.06);
}

TEST(RayCaster, BeamThatHitsNothingIsInfinite) {
  const appld::World world = wallWorld();
  EXPECT_TRUE(std::isinf(appld::castRay(world, 5.0, 5.0, 0.0, 1.5)));
}

TEST(RayCaster, ScanLayoutAndNoiseSeeded) {
  const appld::World world = wallWorld();
  appld::LidarConfig lidar;
  const auto a = appld::castScan(world, {5.0, 5.0, 0.0}, lidar, 3);
  const auto b = appld::castScan(world, {5.0, 5.0, 0.0}, lidar, 3);
  ASSERT_EQ(a.ranges.size(), 720u);
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_NEAR(a.angle_min, -0.75 * M_PI, 1e-12);
  EXPECT_NEAR(a.angle_min + 719 * a.angle_increment, 0.75 * M_PI, 1e-12);
  // The centre beam (between 359 and 360) sees the wall at 2 m.
  EXPECT_NEAR(a.ranges[360], 2.0, 0.06);
  lidar.noise_std = 0.0;
  const auto exact = appld::castScan(world, {5.0, 5.0, M_PI}, lidar, 3);
  // Facing away from the wall: the world boundary (outside the grid counts as
  // occupied) is 5 m behind.
  EXPECT_NEAR(exact.ranges[360], 5.0, 0.06);
}

TEST(RayCaster, BadInput) {
  const appld::World world = wallWorld();
  appld::LidarConfig lidar;
  EXPECT_THROW(appld::castScan(world, {NAN, 0.0, 0.0}, lidar, 1), appld::Error);
  lidar.beams = 0;
  EXPECT_THROW(appld::castScan(world, {1.0, 1.0, 0.0}, lidar, 1), appld::Error);
}
