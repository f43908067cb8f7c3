// The pruned search (the default) against the exhaustive one (exhaustive_search): on
// random scenes, parameters and robot states they must give the same command (to the
// bit), reason, work counts and oscillation state, cycle after cycle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <sstream>
#include <vector>

#include "appld/dwa/dwa_planner.hpp"

namespace {

using appld::dwa::DwaBiasScaling;
using appld::dwa::DwaFixedConfig;
using appld::dwa::DwaParams;
using appld::dwa::DwaPlanner;
using appld::dwa::DwaSampling;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// A small map (so rollouts leave it too) with posts, walls and single lethal cells.
appld::Costmap randomMap(std::mt19937& rng, double res) {
  std::uniform_int_distribution<int> side(36, 72);
  const int w = side(rng), h = side(rng);
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int posts = std::uniform_int_distribution<int>(0, 25)(rng);
  for (int k = 0; k < posts; ++k) {
    const double cx = u(rng) * w, cy = u(rng) * h, r = u(rng) * 4.0;
    const bool wall = u(rng) < 0.3;
    const double len = u(rng) * 30.0, ang = u(rng) * M_PI;
    const double extent = r + (wall ? len / 2 : 0.0);
    const int x0 = std::max(0, static_cast<int>(cx - extent) - 1);
    const int y0 = std::max(0, static_cast<int>(cy - extent) - 1);
    const int x1 = std::min(w, static_cast<int>(cx + extent) + 2);
    const int y1 = std::min(h, static_cast<int>(cy + extent) + 2);
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        if (wall) {
          // Distance to a segment of length len through the centre.
          const double t = std::clamp(dx * std::cos(ang) + dy * std::sin(ang), -len / 2, len / 2);
          dx -= t * std::cos(ang);
          dy -= t * std::sin(ang);
        }
        if (std::hypot(dx, dy) <= r) cells[static_cast<std::size_t>(y) * w + x] = 1;
      }
    }
  }
  return appld::Costmap(cells, w, h, res, {-0.5 * w * res, -0.5 * h * res});
}

struct Outcome {
  appld::PlanResult result;
  bool stuck_left, stuck_right, rotating_left, rotating_right, escaping;
};

Outcome run(DwaPlanner& dwa, const appld::PlanningFrame& frame, const appld::Pose2D& pose,
            const appld::Velocity& vel) {
  Outcome o;
  o.result = dwa.plan(frame, pose, vel);
  const auto& s = dwa.state();
  o.stuck_left = s.stuckLeft();
  o.stuck_right = s.stuckRight();
  o.rotating_left = s.rotatingLeft();
  o.rotating_right = s.rotatingRight();
  o.escaping = s.escaping();
  return o;
}

}  // namespace

TEST(DwaPruning, SameAnswersAsTheExhaustiveSearch) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto pick = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  const appld::Footprint footprints[] = {
      appld::Footprint::jackal(), appld::Footprint::circle(0.2, 8),
      appld::Footprint({{0.3, 0.1}, {-0.1, 0.2}, {-0.2, -0.15}})};
  int cases = 0, legal = 0, backups = 0, rotations = 0, stuck = 0, escapes = 0;
  while (cases < 10000) {
    const double res = u(rng) < 0.8 ? 0.05 : 0.1;
    const appld::Costmap map = randomMap(rng, res);
    const double half_w = 0.5 * map.width() * res, half_h = 0.5 * map.height() * res;
    for (int scene = 0; scene < 25 && cases < 10000; ++scene) {
      DwaFixedConfig config;
      config.bias_scaling = u(rng) < 0.5 ? DwaBiasScaling::kResolution : DwaBiasScaling::kNone;
      config.sampling = u(rng) < 0.9 ? DwaSampling::kRos : DwaSampling::kFullWindow;
      if (u(rng) < 0.5) config.sim_time = pick(0.5, 2.0);
      // Coarser steps keep the suite fast; a fifth keep ROS's 0.02.
      if (u(rng) < 0.8) config.sim_granularity = config.angular_sim_granularity = 0.05;
      DwaFixedConfig exhaustive_config = config;
      exhaustive_config.exhaustive_search = true;
      const appld::Footprint& fp = footprints[u(rng) < 0.7 ? 0 : u(rng) < 0.5 ? 1 : 2];
      DwaPlanner fast(config, fp), reference(exhaustive_config, fp);
      DwaParams p;
      const double e = u(rng);  // sample counts at and between their bounds
      p.vx_samples = e < 0.15 ? 3 : e < 0.18 ? 20 : std::uniform_int_distribution<int>(3, 6)(rng);
      const double f = u(rng);
      p.vtheta_samples = f < 0.15   ? 3
                         : f < 0.18 ? 60
                                    : std::uniform_int_distribution<int>(3, 12)(rng);
      p.max_vel_x = pick(0.1, 2.0);
      p.max_vel_theta = pick(0.314, 3.14);
      // Zero weights too: ties between rollouts are then common.
      p.occdist_scale = u(rng) < 0.15 ? 0.0 : pick(0.0, 1.0);
      p.pdist_scale = u(rng) < 0.15 ? 0.0 : pick(0.0, 1.0);
      p.gdist_scale = u(rng) < 0.15 ? 0.0 : pick(0.0, 1.0);
      p.inflation_radius = pick(0.1, 0.6);
      fast.setParams(p.toVector());
      reference.setParams(p.toVector());

      appld::Pose2D pose{pick(-half_w, half_w), pick(-half_h, half_h), pick(-M_PI, M_PI)};
      appld::Velocity vel{pick(-0.5, 2.0), pick(-3.0, 3.0)};
      const double dir = pick(-M_PI, M_PI), len = u(rng) < 0.1 ? pick(0.0, 0.3) : pick(0.5, 4.0);
      std::vector<appld::Point2> path = {
          {pose.x + pick(-0.3, 0.3), pose.y + pick(-0.3, 0.3)},
          {pose.x + len * std::cos(dir), pose.y + len * std::sin(dir)}};
      if (u(rng) < 0.3) path.push_back({path[1].x + pick(-2, 2), path[1].y + pick(-2, 2)});
      appld::PlanningFrame frame;
      frame.costmap = &map;
      frame.path = &path;
      frame.goal = {path.back().x, path.back().y, pick(-M_PI, M_PI)};
      // Mostly shared grids, as replay has them (and the suite stays fast).
      const appld::MapGridCache grids;
      if (u(rng) < 0.95) frame.map_grids = &grids;
      // A few cycles in place (small moves) build up the oscillation and escape state.
      const int cycles = std::uniform_int_distribution<int>(1, 3)(rng);
      for (int c = 0; c < cycles; ++c) {
        const Outcome a = run(fast, frame, pose, vel);
        const Outcome b = run(reference, frame, pose, vel);
        const auto& ra = a.result;
        const auto& rb = b.result;
        ASSERT_EQ(ra.valid, rb.valid);
        ASSERT_EQ(ra.goal_reached, rb.goal_reached);
        ASSERT_STREQ(ra.reason, rb.reason);
        ASSERT_EQ(ra.work.rollouts, rb.work.rollouts) << "case " << cases << " cycle " << c;
        ASSERT_EQ(ra.work.steps, rb.work.steps) << "case " << cases << " cycle " << c;
        const auto where = [&] {
          std::ostringstream o;
          o << "case " << cases << " cycle " << c << " v " << rb.cmd.v << "," << rb.cmd.omega
            << " fast " << ra.cmd.v << "," << ra.cmd.omega << " fp " << fp.polygon().size()
            << " res " << res << " occ " << p.occdist_scale << " p " << p.pdist_scale << " g "
            << p.gdist_scale << " infl " << p.inflation_radius << " vel " << vel.v << ","
            << vel.omega << " vx " << p.vx_samples << " vt " << p.vtheta_samples << " esc "
            << b.escaping;
          return o.str();
        };
        ASSERT_EQ(bits(ra.cmd.v), bits(rb.cmd.v)) << where();
        ASSERT_EQ(bits(ra.cmd.omega), bits(rb.cmd.omega)) << where();
        ASSERT_EQ(ra.work.footprint_checks, rb.work.footprint_checks);
        ASSERT_EQ(a.stuck_left, b.stuck_left);
        ASSERT_EQ(a.stuck_right, b.stuck_right);
        ASSERT_EQ(a.rotating_left, b.rotating_left);
        ASSERT_EQ(a.rotating_right, b.rotating_right);
        ASSERT_EQ(a.escaping, b.escaping);
        if (ra.valid) ++legal;
        if (std::strcmp(ra.reason, "no legal rollout: backing up") == 0) ++backups;
        if (ra.valid && ra.cmd.v == 0.0 && ra.cmd.omega != 0.0) ++rotations;
        if (a.stuck_left || a.stuck_right) ++stuck;
        if (a.escaping) ++escapes;
        pose.x += pick(-0.03, 0.03);
        pose.y += pick(-0.03, 0.03);
        pose.theta = appld::normalizeAngle(pose.theta + pick(-0.2, 0.2));
        vel = ra.valid ? appld::Velocity{ra.cmd.v, ra.cmd.omega} : appld::Velocity{0.0, 0.0};
      }
      ++cases;
    }
  }
  // The cases must reach every branch of the selection.
  EXPECT_GT(legal, 1000);
  EXPECT_GT(backups, 100);
  EXPECT_GT(rotations, 100);
  EXPECT_GT(stuck, 20);
  EXPECT_GT(escapes, 50);
}
