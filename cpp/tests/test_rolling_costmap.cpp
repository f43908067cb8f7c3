#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "appld/ray_caster.hpp"
#include "appld/rolling_costmap.hpp"

namespace {

// A scan whose every beam reports `r`, except beam `hit` which reports `hit_range`.
appld::LaserScan uniformScan(int beams, double r, int hit = -1, double hit_range = 0.0) {
  appld::LaserScan s;
  s.angle_min = -M_PI;
  s.angle_increment = 2 * M_PI / beams;
  s.range_min = 0.1;
  s.range_max = 30.0;
  s.ranges.assign(beams, r);
  if (hit >= 0) s.ranges[hit] = hit_range;
  return s;
}

bool lethalAt(const appld::Costmap& m, double x, double y) {
  int cx, cy;
  if (!m.worldToCell(x, y, cx, cy)) return false;
  return m.lethalAt(m.index(cx, cy));
}

}  // namespace

TEST(RollingCostmap, MarksWithinObstacleRangeOnly) {
  const double inf = std::numeric_limits<double>::infinity();
  // Beam 180 of 360 points along +x (angle 0).
  appld::RollingCostmap map;
  map.update(uniformScan(360, inf, 180, 2.0), {0.0, 0.0, 0.0});
  EXPECT_TRUE(lethalAt(map.snapshot(), 2.01, 0.01));
  map.reset();
  map.update(uniformScan(360, inf, 180, 2.7), {0.0, 0.0, 0.0});
  EXPECT_FALSE(lethalAt(map.snapshot(), 2.71, 0.01));
}

TEST(RollingCostmap, InfAndNanNeverMark) {
  appld::RollingCostmap map;
  map.update(uniformScan(360, std::nan("")), {0.0, 0.0, 0.0});
  map.update(uniformScan(360, std::numeric_limits<double>::infinity()), {0.0, 0.0, 0.0});
  const appld::Costmap snap = map.snapshot();
  for (std::uint8_t c : snap.lethal()) ASSERT_EQ(c, 0);
}

TEST(RollingCostmap, ObstaclesPersistAndAreClearedByLaterRays) {
  const double inf = std::numeric_limits<double>::infinity();
  appld::RollingCostmap map;
  map.update(uniformScan(360, inf, 180, 2.0), {0.0, 0.0, 0.0});
  // A later scan with no return on that beam: inf clears up to raytrace_range 3 m.
  map.update(uniformScan(360, inf), {0.0, 0.0, 0.0});
  EXPECT_FALSE(lethalAt(map.snapshot(), 2.01, 0.01));
  // A mark survives when the robot moves and no later ray passes over it.
  map.update(uniformScan(360, std::nan(""), 180, 2.0), {0.0, 0.0, 0.0});
  map.update(uniformScan(360, std::nan("")), {1.0, 0.0, 0.0});
  const appld::Costmap snap = map.snapshot();
  EXPECT_TRUE(lethalAt(snap, 2.01, 0.01));
  // The window follows the robot: centred on x = 1 now.
  EXPECT_NEAR(snap.origin().x, 1.0 - 5.0, 0.051);
}

TEST(RollingCostmap, DistanceFieldOfSnapshot) {
  const double inf = std::numeric_limits<double>::infinity();
  const appld::LaserScan scan = uniformScan(360, inf, 180, 2.0);
  const appld::Costmap m = appld::costmapFromScan(scan, {0.0, 0.0, 0.0});
  int cx, cy;
  ASSERT_TRUE(m.worldToCell(1.52, 0.01, cx, cy));
  // The mark is in the cell whose centre is (2.025, 0.025); this cell's centre is (1.525, 0.025).
  EXPECT_NEAR(m.distanceAt(cx, cy), 0.5, 1e-4);
}

TEST(RollingCostmap, BeamHittingAWallAtACellBoundaryMarksTheWallsCell) {
  // A wall column x in [2.0, 2.05) seen from both sides: from the left the beam enters
  // at x = 2.0, from the right at x = 2.05, both exactly on cell boundaries.
  const int w = 120, h = 120;
  std::vector<std::uint8_t> cells(w * h, 0);
  for (int y = 0; y < h; ++y) cells[y * w + 40] = 1;
  const appld::World world(cells, w, h, 0.05, {0.0, 0.0});
  appld::LidarConfig lidar;
  lidar.noise_std = 0.0;
  for (const appld::Pose2D pose : {appld::Pose2D{1.0, 3.0, 0.0}, appld::Pose2D{3.0, 3.0, M_PI}}) {
    const appld::LaserScan scan = appld::castScan(world, pose, lidar, 0);
    const appld::Costmap map = appld::costmapFromScan(scan, pose);
    int marked = 0;
    for (int cy = 0; cy < map.height(); ++cy) {
      for (int cx = 0; cx < map.width(); ++cx) {
        if (!map.lethalAt(map.index(cx, cy))) continue;
        const appld::Point2 c = map.cellCenter(cx, cy);
        ++marked;
        EXPECT_TRUE(world.occupiedAt(c.x, c.y)) << "marked free cell at " << c.x << ", " << c.y;
      }
    }
    EXPECT_GT(marked, 20);
    // The beam straight at the wall marks the wall's own cell.
    EXPECT_TRUE(lethalAt(map, 2.025, 3.025));
    EXPECT_FALSE(lethalAt(map, pose.x < 2.0 ? 1.975 : 2.075, 3.025));
  }
}
