#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>

#include "appld/appld.h"
#include "appld/closed_loop.hpp"
#include "appld/dwa/dwa_planner.hpp"
#include "appld/replay.hpp"

namespace {

// A 12 m x 6 m room with a post in the middle; the robot drives from left to right.
appld::World room() {
  const int w = 240, h = 120;
  std::vector<std::uint8_t> cells(w * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double cx = (x + 0.5) * 0.05, cy = (y + 0.5) * 0.05;
      const bool wall = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      if (wall || std::hypot(cx - 6.0, cy - 3.2) < 0.3) cells[y * w + x] = 1;
    }
  return appld::World(cells, w, h, 0.05, {0.0, 0.0});
}

appld::DemonstrationData fromRun(const appld::ClosedLoopResult& r, const appld::World& world,
                                 const appld::Pose2D& goal) {
  appld::DemonstrationData d;
  d.scan_times = r.scan_times;
  d.ranges = r.ranges;
  d.beams = r.beams;
  d.angle_min = r.scan_geometry.angle_min;
  d.angle_increment = r.scan_geometry.angle_increment;
  d.range_min = r.scan_geometry.range_min;
  d.range_max = r.scan_geometry.range_max;
  d.odom_times = r.odom_times;
  d.poses = r.poses;
  d.velocities = r.velocities;
  d.cmd_times = r.cmd_times;
  d.commands = r.commands;
  d.goal = goal;
  d.map.assign(world.cells().begin(), world.cells().end());
  for (auto& c : d.map) c = c ? 100 : 0;
  d.map_width = world.width();
  d.map_height = world.height();
  d.map_resolution = world.resolution();
  d.map_origin = world.origin();
  return d;
}

struct RoomRun {
  appld::World world = room();
  appld::Pose2D start{1.0, 3.0, 0.0}, goal{11.0, 3.0, 0.0};
  appld::ClosedLoopResult result;
  RoomRun() {
    appld::Simulator sim(world, appld::RobotModel::byName("jackal"));
    appld::dwa::DwaPlanner dwa;
    appld::ClosedLoopConfig config;
    config.time_limit = 40.0;
    // Replay traces each frame's path from its scan pose; the run plans the same way.
    config.replan_every_scan = true;
    result = appld::runClosedLoop(sim, dwa, start, goal, config);
  }
};

const RoomRun& roomRun() {
  static const RoomRun run;
  return run;
}

}  // namespace

TEST(ActionMatching, HandBuiltTimeline) {
  // Outputs published at 0.125, 0.25, 0.75 (binary-exact times); epsilon 0.25.
  const std::vector<double> start = {0.0625, 0.1875, 0.6875};
  const std::vector<double> publish = {0.125, 0.25, 0.75};
  const std::vector<double> cmds = {0.0625, 0.125, 0.1875, 0.375, 0.5, 0.75, 0.9375, 1.0};
  const auto m = appld::matchOutputs(cmds, start, publish, 0.25);
  EXPECT_EQ(m[0], -1);  // before any output
  EXPECT_EQ(m[1], 0);   // published exactly at t: included
  EXPECT_EQ(m[2], 0);
  EXPECT_EQ(m[3], 1);   // the newest wins
  EXPECT_EQ(m[4], -1);  // 0.5 - 0.25 = epsilon exactly: too old, the robot has halted
  EXPECT_EQ(m[5], 2);
  EXPECT_EQ(m[6], 2);
  EXPECT_EQ(m[7], -1);
}

TEST(ActionMatching, StaleOutputsNeverMatch) {
  // The second cycle took 0.3 s > epsilon: its output is discarded and the first
  // output stays in force until it expires.
  const std::vector<double> start = {0.0, 0.05};
  const std::vector<double> publish = {0.01, 0.35};
  const auto m = appld::matchOutputs({0.2, 0.3, 0.36}, start, publish, 0.25);
  EXPECT_EQ(m[0], 0);
  EXPECT_EQ(m[1], -1);
  EXPECT_EQ(m[2], -1);
}

TEST(ClosedLoop, RoomRunReachesTheGoal) {
  const auto& r = roomRun().result;
  EXPECT_EQ(r.outcome, appld::Outcome::Success)
      << appld::outcomeName(r.outcome) << " at " << r.time;
  EXPECT_GT(r.time, 10.0);  // 10 m at <= 0.5 m/s
  EXPECT_LT(r.time, 35.0);
}

TEST(Replay, ClosedLoopRunReplayedWithItsOwnParamsHasZeroLoss) {
  const RoomRun& run = roomRun();
  const appld::ReplayCache cache(fromRun(run.result, run.world, run.goal),
                                 appld::Footprint::jackal().inscribedRadius());
  appld::dwa::DwaPlanner dwa;
  const auto own = appld::replay(cache, dwa, {});
  EXPECT_LT(own.loss, 1e-12);
  appld::dwa::DwaParams other;
  other.max_vel_x = 1.0;
  other.pdist_scale = 0.2;
  dwa.setParams(other.toVector());
  EXPECT_GT(appld::replay(cache, dwa, {}).loss, 0.01);
}

TEST(Replay, LateOutputsGiveZeroMatchedCommands) {
  const RoomRun& run = roomRun();
  const appld::ReplayCache cache(fromRun(run.result, run.world, run.goal),
                                 appld::Footprint::jackal().inscribedRadius());
  appld::dwa::DwaPlanner dwa;
  appld::ReplayOptions options;
  options.compute.base = 0.3;  // every cycle takes longer than epsilon
  const auto r = appld::replay(cache, dwa, options);
  for (std::size_t i = 0; i < r.cmd_time.size(); ++i) {
    ASSERT_EQ(r.matched_v[i], 0.0);
    ASSERT_EQ(r.matched_omega[i], 0.0);
  }
}

TEST(Replay, TwoThreadsOnOneCacheMatchOneThread) {
  const RoomRun& run = roomRun();
  const appld::ReplayCache cache(fromRun(run.result, run.world, run.goal),
                                 appld::Footprint::jackal().inscribedRadius());
  std::vector<std::vector<double>> thetas;
  for (int k = 0; k < 4; ++k) {
    appld::dwa::DwaParams p;
    p.max_vel_x = 0.3 + 0.3 * k;
    p.vtheta_samples = 10 + 10 * k;
    thetas.push_back(p.toVector());
  }
  std::vector<double> serial(thetas.size()), parallel(thetas.size());
  appld::dwa::DwaPlanner one;
  for (std::size_t k = 0; k < thetas.size(); ++k) {
    one.setParams(thetas[k]);
    serial[k] = appld::replay(cache, one, {}).loss;
  }
  auto worker = [&](std::size_t first) {
    appld::dwa::DwaPlanner mine;
    for (std::size_t k = first; k < thetas.size(); k += 2) {
      mine.setParams(thetas[k]);
      parallel[k] = appld::replay(cache, mine, {}).loss;
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  EXPECT_EQ(serial, parallel);
}

TEST(Replay, WithoutAStaticMapThePathIsPlannedOnTheScansOccupancyGrid) {
  // The demonstration's own scans must give a path from every frame that goes around the
  // post and stays inside the room's walls.
  const RoomRun& run = roomRun();
  auto data = fromRun(run.result, run.world, run.goal);
  data.map.clear();
  const appld::ReplayCache cache(std::move(data), appld::Footprint::jackal().inscribedRadius());
  ASSERT_GT(cache.frames().size(), 100u);
  for (const appld::ReplayFrame& f : cache.frames()) {
    ASSERT_TRUE(f.has_path) << "no path at t = " << f.time;
    ASSERT_GT(f.path.size(), 1u);
    for (const appld::Point2& p : f.path) {
      ASSERT_GT(std::hypot(p.x - 6.0, p.y - 3.2), 0.3 + 0.2)
          << "through the post at t = " << f.time;
      ASSERT_TRUE(p.x > 0.25 && p.x < 11.75 && p.y > 0.25 && p.y < 5.75)
          << "through a wall at t = " << f.time;
    }
  }
}

TEST(Replay, BadInput) {
  appld::DemonstrationData d;
  EXPECT_THROW(appld::ReplayCache(d, 0.265), appld::Error);
  const RoomRun& run = roomRun();
  auto data = fromRun(run.result, run.world, run.goal);
  data.odom_times[5] = data.odom_times[4];
  EXPECT_THROW(appld::ReplayCache(data, 0.265), appld::Error);
  const appld::ReplayCache cache(fromRun(run.result, run.world, run.goal), 0.265);
  appld::dwa::DwaPlanner dwa;
  appld::ReplayOptions empty;
  empty.t0 = 1000.0;
  empty.t1 = 1001.0;
  EXPECT_THROW(appld::replay(cache, dwa, empty), appld::Error);
}

namespace {

// The message of the Error `f` throws ("" when it throws none).
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const appld::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Replay, DemonstrationsPastTheLimitsAreRefusedByName) {
  const RoomRun& run = roomRun();
  using L = appld::DemonstrationLimits;
  auto late = fromRun(run.result, run.world, run.goal);
  // A wrong clock: the last command a day and a second after the first scan.
  late.cmd_times.back() = late.scan_times.front() + L::kMaxDuration + 1.0;
  EXPECT_NE(errorOf([&] { late.validate(); }).find("more than the limit of 86400 s"),
            std::string::npos);
  auto wide = fromRun(run.result, run.world, run.goal);
  wide.beams = L::kMaxBeams + 1;
  wide.ranges.assign(wide.scan_times.size() * static_cast<std::size_t>(wide.beams), 1.0);
  wide.angle_increment = 1e-5;
  EXPECT_NE(errorOf([&] { wide.validate(); }).find("65537 beams"), std::string::npos);
  auto fine = fromRun(run.result, run.world, run.goal);
  fine.map_resolution = 1e-300;
  EXPECT_NE(errorOf([&] { fine.validate(); }).find("static map: resolution"), std::string::npos);

  // Through the C ABI a count past the limit is refused before the arrays are read (they
  // are one element long here).
  const double one[3] = {0.0, 0.0, 0.0};
  appld_demo c{};
  c.scan_times = c.ranges = c.odom_times = c.poses = c.velocities = c.cmd_times = c.commands =
      c.goal3 = one;
  c.n_scans = c.n_odom = c.n_cmds = 1;
  c.beams = 1;
  c.angle_increment = 0.01;
  c.range_max = 30.0;
  int64_t bytes = 0;
  ASSERT_EQ(appld_replay_cache_estimate(&c, &bytes), APPLD_OK) << appld_last_error();
  c.n_odom = L::kMaxSamples + 1;
  EXPECT_EQ(appld_replay_cache_estimate(&c, &bytes), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("samples, more than the limit"),
            std::string::npos);
  c.n_odom = 1;
  c.beams = L::kMaxBeams + 1;
  appld_replay_cache* cache = nullptr;
  EXPECT_EQ(appld_replay_cache_create(&c, "dwa", &cache), APPLD_ERR_INVALID);
  EXPECT_NE(std::string(appld_last_error()).find("beams, more than the limit"), std::string::npos);
}

TEST(Replay, TheMemoryEstimateBoundsWhatTheBuiltCacheHolds) {
  const RoomRun& run = roomRun();
  const auto data = fromRun(run.result, run.world, run.goal);
  const std::size_t estimate = appld::ReplayCache::estimateBytes(data);
  const appld::ReplayCache cache(data, 0.265);
  EXPECT_GE(estimate, cache.memoryBytes());
  // An estimate, not a multiple: within 3x of the build (every frame's field counted once).
  EXPECT_LE(estimate, 3 * cache.memoryBytes() + (std::size_t{1} << 24));
}
