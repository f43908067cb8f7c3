#include "appld/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "appld/appld.h"

namespace {

const float kFree = static_cast<float>(appld::OccupancyOptions().l_free);
const float kOcc = static_cast<float>(appld::OccupancyOptions().l_occ);

appld::LaserScan scanOf(std::vector<double> ranges, double angle_min = 0.0,
                        double increment = 0.01) {
  appld::LaserScan s;
  s.angle_min = angle_min;
  s.angle_increment = increment;
  s.range_min = 0.1;
  s.range_max = 2.0;
  s.ranges = std::move(ranges);
  return s;
}

float at(const appld::OccupancyGrid& g, int x, int y) {
  return g.logOdds()[static_cast<std::size_t>(y) * g.width() + x];
}

// Every cell of row `y` in [x0, x1] holds `value`, and every other cell of the grid 0.
void expectOnlyRow(const appld::OccupancyGrid& g, int y, int x0, int x1, float value) {
  for (int cy = 0; cy < g.height(); ++cy)
    for (int cx = 0; cx < g.width(); ++cx)
      ASSERT_EQ(at(g, cx, cy), cy == y && cx >= x0 && cx <= x1 ? value : 0.0f)
          << "cell (" << cx << ", " << cy << ")";
}

// A 3 m x 0.5 m grid of 0.05 m cells at the origin; the sensor sits at cell (5, 5)'s centre.
appld::OccupancyGrid strip(appld::OccupancyOptions options = {}) {
  return appld::OccupancyGrid(60, 10, {0.0, 0.0}, options);
}
const appld::Pose2D kCentre{0.275, 0.275, 0.0};

}  // namespace

TEST(OccupancyGrid, OneBeamClearsTheCellsBeforeItsHitAndMarksTheHit) {
  auto g = strip();
  g.integrate(scanOf({1.0}), kCentre);                               // ends at x = 1.275: cell 25
  for (int x = 5; x <= 24; ++x) EXPECT_EQ(at(g, x, 5), kFree) << x;  // sensor cell + 19 between
  EXPECT_EQ(at(g, 25, 5), kOcc);
  EXPECT_FLOAT_EQ(kOcc, 0.8472979f);    // log(0.7 / 0.3)
  EXPECT_FLOAT_EQ(kFree, -0.4054651f);  // log(0.4 / 0.6)
  float sum = 0.0f;
  for (float l : g.logOdds()) sum += l;
  EXPECT_FLOAT_EQ(sum, 20 * kFree + kOcc);  // nothing else changed
  const auto t = g.trinary();
  EXPECT_EQ(t[5 * 60 + 25], appld::kOccupancyOccupied);  // 0.70 > 0.65
  EXPECT_EQ(t[5 * 60 + 10], appld::kOccupancyUnknown);   // 0.40: undecided after one miss
  EXPECT_EQ(t[0], appld::kOccupancyUnknown);             // never observed
}

TEST(OccupancyGrid, RepeatedScansAccumulateAndClamp) {
  auto g = strip();
  for (int k = 0; k < 3; ++k) g.integrate(scanOf({1.0}), kCentre);
  EXPECT_NEAR(at(g, 10, 5), 3 * -0.4054651, 1e-5);
  EXPECT_NEAR(at(g, 25, 5), 3 * 0.8472979, 1e-5);
  // Three misses are p = 0.229 > free_thresh 0.196: still undecided; the fourth (0.165) frees.
  EXPECT_EQ(g.trinary()[5 * 60 + 10], appld::kOccupancyUnknown);
  g.integrate(scanOf({1.0}), kCentre);
  EXPECT_EQ(g.trinary()[5 * 60 + 10], appld::kOccupancyFree);
  // Four hits are 3.389; the fifth clamps at 3.5. Five misses clamp at -2.0.
  g.integrate(scanOf({1.0}), kCentre);
  EXPECT_EQ(at(g, 25, 5), 3.5f);
  EXPECT_EQ(at(g, 10, 5), -2.0f);
  for (int k = 0; k < 10; ++k) g.integrate(scanOf({1.0}), kCentre);
  EXPECT_EQ(at(g, 25, 5), 3.5f);
  EXPECT_EQ(at(g, 10, 5), -2.0f);
}

TEST(OccupancyGrid, AStrayReturnThatLaterScansSeeThroughStopsBeingOccupied) {
  auto g = strip();
  g.integrate(scanOf({1.0}), kCentre);  // a return in cell 25 (a person walking by)
  EXPECT_EQ(g.trinary()[5 * 60 + 25], appld::kOccupancyOccupied);
  g.integrate(scanOf({1.5}), kCentre);  // gone: the next scan's beam passes through
  EXPECT_NEAR(at(g, 25, 5), 0.8472979 - 0.4054651, 1e-6);  // p = 0.609: undecided
  EXPECT_EQ(g.trinary()[5 * 60 + 25], appld::kOccupancyUnknown);
  for (int k = 0; k < 5; ++k) g.integrate(scanOf({1.5}), kCentre);
  EXPECT_NEAR(at(g, 25, 5), 0.8472979 - 6 * 0.4054651, 1e-5);  // -1.585 < -1.411: free
  EXPECT_EQ(g.trinary()[5 * 60 + 25], appld::kOccupancyFree);
}

TEST(OccupancyGrid, ABeamWithoutReturnOnlyClears) {
  auto g = strip();
  g.integrate(scanOf({2.0}), kCentre);  // range_max: no return; ends in cell 45
  expectOnlyRow(g, 5, 5, 44, kFree);
  // Beyond range_max (some drivers report that), the same.
  auto beyond = strip();
  beyond.integrate(scanOf({2.4}), kCentre);
  expectOnlyRow(beyond, 5, 5, 52, kFree);  // min(2.4, margin 6) = 2.4: ends in cell 53
}

TEST(OccupancyGrid, AReturnBeyondTheMarginClearsUpToItAndMarksNothing) {
  appld::OccupancyOptions o;
  o.margin = 1.0;
  auto g = strip(o);
  g.integrate(scanOf({1.5}), kCentre);
  expectOnlyRow(g, 5, 5, 24, kFree);
}

TEST(OccupancyGrid, InvalidBeamsAndPosesAddNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto g = strip();
  g.integrate(scanOf({nan, inf, 0.05, -1.0}), kCentre);  // 0.05 and -1 are below range_min
  g.integrate(scanOf({1.0}), {-0.1, 0.275, 0.0});        // sensor left of the grid
  g.integrate(scanOf({1.0}), {3.0, 0.275, 0.0});         // sensor right of it (x = width)
  g.integrate(scanOf({1.0}), {nan, 0.275, 0.0});
  g.integrate(scanOf({1.0}), {0.275, 0.275, nan});
  g.integrate(scanOf({1.0}, nan), kCentre);  // angle_min
  for (float l : g.logOdds()) ASSERT_EQ(l, 0.0f);
}

TEST(OccupancyGrid, AHitBelongsToTheCellContainingIt) {
  // 0.25 m cells: every coordinate below is exact in binary.
  // Along +x from cell 0's centre, 1.125 m ends exactly on the boundary x = 1.25 between
  // cells 4 and 5: floor puts it in cell 5, on the far side, and cells 0..4 are cleared.
  appld::OccupancyOptions o;
  o.resolution = 0.25;
  appld::OccupancyGrid plus(12, 1, {0.0, 0.0}, o);
  plus.integrate(scanOf({1.125}), {0.125, 0.125, 0.0});
  EXPECT_EQ(at(plus, 5, 0), kOcc);
  for (int x = 0; x <= 4; ++x) EXPECT_EQ(at(plus, x, 0), kFree) << x;
  for (int x = 6; x < 12; ++x) EXPECT_EQ(at(plus, x, 0), 0.0f) << x;
  // Along -x from cell 8's centre, 1.125 m ends on x = 1.0 between cells 3 and 4: floor
  // puts it in cell 4, the near side, which that beam therefore does not clear.
  appld::OccupancyGrid minus(12, 1, {0.0, 0.0}, o);
  minus.integrate(scanOf({1.125}), {2.125, 0.125, M_PI});
  EXPECT_EQ(at(minus, 4, 0), kOcc);
  for (int x = 5; x <= 8; ++x) EXPECT_EQ(at(minus, x, 0), kFree) << x;
  for (int x : {0, 1, 2, 3, 9, 10, 11}) EXPECT_EQ(at(minus, x, 0), 0.0f) << x;
}

TEST(OccupancyGrid, AHitWinsOverAnotherBeamOfTheSameScanPassingThrough) {
  // 0.25 m cells, sensor at cell (0, 0)'s centre. Beam B ends at cell (12, 2)'s centre;
  // its Bresenham line runs (0,0) (1,0) (2,0) (3,1) .. (8,1) (9,2) (10,2) (11,2). Beam A
  // ends at cell (10, 2)'s centre, a cell on B's line: the thin wall's cell keeps A's hit.
  appld::OccupancyOptions o;
  o.resolution = 0.25;
  appld::OccupancyGrid g(16, 4, {0.0, 0.0}, o);
  const double a_b = std::atan2(0.5, 3.0), a_a = std::atan2(0.5, 2.5);
  auto scan = scanOf({std::hypot(3.0, 0.5), std::hypot(2.5, 0.5)}, a_b, a_a - a_b);
  scan.range_max = 10.0;
  g.integrate(scan, {0.125, 0.125, 0.0});
  EXPECT_EQ(at(g, 10, 2), kOcc);   // hit by A, passed by B: counts as hit only
  EXPECT_EQ(at(g, 12, 2), kOcc);   // B's hit
  EXPECT_EQ(at(g, 11, 2), kFree);  // passed by B only
  EXPECT_EQ(at(g, 9, 2), kFree);   // passed by both: cleared once
  EXPECT_EQ(at(g, 0, 0), kFree);
  EXPECT_EQ(at(g, 5, 1), kFree);
}

TEST(OccupancyGrid, AWallSeenAtGlancingAnglesStaysOccupied) {
  // A wall along y = 1.0 .. 1.05 (row 20) seen from a robot driving past 0.725 m below it,
  // with beams at 8..26 degrees: far beams' lines run along the wall row before they end.
  appld::OccupancyGrid g(160, 30, {0.0, 0.0}, {});
  for (int k = 0; k < 20; ++k) {
    const appld::Pose2D pose{0.275 + 0.1 * k, 0.275, 0.0};
    appld::LaserScan scan = scanOf({}, 0.14, 0.002);
    scan.range_max = 10.0;
    for (int b = 0; b < 160; ++b) {
      const double a = scan.angle_min + b * scan.angle_increment;
      scan.ranges.push_back((1.0 + 1e-6 - pose.y) / std::sin(a));
    }
    g.integrate(scan, pose);
  }
  // Where the beams land less than a cell apart (up to 4.2 m ahead of every pose, so up to
  // x = 4.45 m, cell 88) the wall is whole: every cell of it occupied.
  const auto t = g.trinary();
  for (int x = 40; x <= 88; ++x)
    EXPECT_EQ(t[20 * 160 + x], appld::kOccupancyOccupied) << "wall cell " << x << " eroded";
  for (int y = 21; y < 30; ++y)
    for (int x = 0; x < 160; ++x) ASSERT_EQ(at(g, x, y), 0.0f);  // nothing seen behind the wall
}

TEST(OccupancyGrid, CoversThePosesAndTheGoalPlusTheMargin) {
  const auto g =
      appld::OccupancyGrid::covering({{1.0, 2.0, 0.0}, {3.0, -1.0, 0.0}}, {4.0, 0.5}, {});
  EXPECT_DOUBLE_EQ(g.origin().x, -5.0);
  EXPECT_DOUBLE_EQ(g.origin().y, -7.0);
  EXPECT_EQ(g.width(), 300);   // (4 + 6) - (1 - 6) = 15 m
  EXPECT_EQ(g.height(), 300);  // (2 + 6) - (-1 - 6) = 15 m
}

TEST(OccupancyGrid, BadOptionsNameTheField) {
  const auto message = [](appld::OccupancyOptions o) {
    try {
      appld::OccupancyGrid(10, 10, {0.0, 0.0}, o);
    } catch (const appld::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  appld::OccupancyOptions o;
  o.resolution = 0.0;
  EXPECT_NE(message(o).find("resolution"), std::string::npos);
  o = {};
  o.l_free = 0.1;
  EXPECT_NE(message(o).find("l_free"), std::string::npos);
  o = {};
  o.free_thresh = 0.7;
  EXPECT_NE(message(o).find("free_thresh"), std::string::npos);
  o = {};
  o.margin = -1.0;
  EXPECT_NE(message(o).find("margin"), std::string::npos);
  EXPECT_THROW(appld::OccupancyGrid(0, 10, {0.0, 0.0}, {}), appld::Error);
}

TEST(OccupancyGridCApi, ADemonstrationOfOneScan) {
  // One 1 m beam along +x from the origin; the grid covers (0, 0) plus 6 m. At 0.25 m cells
  // the sensor is in cell (24, 24), the hit at x = 1.0 in cell 28.
  const double scan_time = 0.0, range = 1.0, pose[3] = {0.0, 0.0, 0.0}, velocity[2] = {0.0, 0.0};
  const double command[2] = {0.0, 0.0}, goal[3] = {0.0, 0.0, 0.0};
  appld_demo demo{};
  demo.scan_times = &scan_time;
  demo.n_scans = 1;
  demo.ranges = &range;
  demo.beams = 1;
  demo.angle_increment = 0.01;
  demo.range_min = 0.1;
  demo.range_max = 10.0;
  demo.odom_times = &scan_time;
  demo.n_odom = 1;
  demo.poses = pose;
  demo.velocities = velocity;
  demo.cmd_times = &scan_time;
  demo.n_cmds = 1;
  demo.commands = command;
  demo.goal3 = goal;

  appld_occupancy_options options;
  appld_occupancy_options_default(&options);
  EXPECT_EQ(options.resolution, 0.05);
  EXPECT_EQ(options.free_thresh, 0.196);
  options.resolution = 0.25;
  appld_occupancy* grid = nullptr;
  ASSERT_EQ(appld_occupancy_create(&demo, &options, &grid), APPLD_OK) << appld_last_error();
  int32_t w = 0, h = 0;
  double res = 0, ox = 0, oy = 0;
  ASSERT_EQ(appld_occupancy_geometry(grid, &w, &h, &res, &ox, &oy), APPLD_OK);
  EXPECT_EQ(w, 48);
  EXPECT_EQ(h, 48);
  EXPECT_EQ(res, 0.25);
  EXPECT_EQ(ox, -6.0);
  EXPECT_EQ(oy, -6.0);
  std::vector<std::uint8_t> cells(48 * 48);
  std::vector<float> log_odds(48 * 48);
  ASSERT_EQ(appld_occupancy_trinary(grid, cells.data(), 48 * 48), APPLD_OK);
  ASSERT_EQ(appld_occupancy_log_odds(grid, log_odds.data(), 48 * 48), APPLD_OK);
  for (int x = 24; x <= 27; ++x) EXPECT_EQ(log_odds[24 * 48 + x], kFree) << x;
  EXPECT_EQ(log_odds[24 * 48 + 28], kOcc);
  EXPECT_EQ(cells[24 * 48 + 28], 100);
  EXPECT_EQ(cells[24 * 48 + 25], 255);
  EXPECT_EQ(appld_occupancy_trinary(grid, cells.data(), 10), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("2304"), std::string::npos);
  EXPECT_EQ(appld_occupancy_log_odds(grid, nullptr, 48 * 48), APPLD_ERR_INVALID);
  appld_occupancy_destroy(grid);

  ASSERT_EQ(appld_occupancy_create(&demo, nullptr, &grid), APPLD_OK);  // the defaults
  ASSERT_EQ(appld_occupancy_geometry(grid, &w, nullptr, nullptr, nullptr, nullptr), APPLD_OK);
  EXPECT_EQ(w, 240);
  appld_occupancy_destroy(grid);

  options.resolution = 0.0;
  EXPECT_EQ(appld_occupancy_create(&demo, &options, &grid), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("resolution"), std::string::npos);
  EXPECT_EQ(appld_occupancy_create(nullptr, nullptr, &grid), APPLD_ERR_INVALID);
  demo.range_min = 20.0;  // above range_max: the demonstration is invalid
  EXPECT_EQ(appld_occupancy_create(&demo, nullptr, &grid), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("range_min"), std::string::npos);
}
