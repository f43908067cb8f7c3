#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "appld/dwa/cell_locator.hpp"
#include "appld/dwa/obstacle_critic.hpp"
#include "appld/dwa/trajectory_generator.hpp"
#include "scenes.hpp"

namespace {

// Reference: costmap_2d's LineIterator over every outline edge and the centre cell,
// pricing every cell, exactly as base_local_planner's CostmapModel would.
double referenceCost(const appld::Costmap& map, const appld::Footprint& fp,
                     const appld::InflationModel& infl, const appld::Pose2D& pose) {
  int cx, cy;
  if (!map.worldToCell(pose.x, pose.y, cx, cy)) return -1;
  if (map.distanceAt(cx, cy) <= 0) return -1;
  double worst = infl.cost(map.distanceAt(cx, cy));
  const auto verts = fp.at(pose);
  std::vector<int> vx(verts.size()), vy(verts.size());
  for (std::size_t i = 0; i < verts.size(); ++i)
    if (!map.worldToCell(verts[i].x, verts[i].y, vx[i], vy[i])) return -1;
  for (std::size_t e = 0; e < verts.size(); ++e) {
    const int x0 = vx[e], y0 = vy[e], x1 = vx[(e + 1) % verts.size()],
              y1 = vy[(e + 1) % verts.size()];
    const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
    const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
    int x = x0, y = y0;
    const bool xm = dx >= dy;
    const int den = xm ? dx : dy, add = xm ? dy : dx;
    int num = den / 2;
    for (int k = 0; k <= den; ++k) {
      const float d = map.distanceAt(x, y);
      if (d <= 0) return -1;
      worst = std::max(worst, static_cast<double>(infl.cost(d)));
      num += add;
      if (num >= den) {
        num -= den;
        if (xm)
          y += sy;
        else
          x += sx;
      }
      if (xm)
        x += sx;
      else
        y += sy;
    }
  }
  return worst;
}

}  // namespace

TEST(ObstacleCritic, ShortcutsGiveTheReferenceAnswerAlongRollouts) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::vector<std::pair<double, double>> posts;
  for (int i = 0; i < 40; ++i) posts.push_back({u(rng), u(rng)});
  const appld::Costmap map = scenes::costmap([&](double x, double y) {
    for (auto& p : posts)
      if (std::hypot(x - p.first, y - p.second) < 0.12) return true;
    return false;
  });
  const appld::Footprint fp = appld::Footprint::jackal();
  const appld::dwa::TrajectoryGenerator gen{appld::dwa::DwaFixedConfig()};
  std::uniform_real_distribution<double> heading(-M_PI, M_PI), speed(0.1, 1.5), turn(-1.5, 1.5);
  int compared = 0, illegal = 0, priced = 0;
  for (double radius : {0.1, 0.3, 0.6}) {
    const appld::InflationModel infl({fp.inscribedRadius(), radius, 10.0}, 0.05);
    const appld::dwa::ObstacleCritic critic(fp, infl);
    // Outline distances from the memo's table too: filled by earlier rollouts (and the
    // earlier radii: its distances do not depend on the inflation).
    const appld::dwa::ObstacleCritic::OutlineMemo memo(map, critic);
    for (int trial = 0; trial < 150; ++trial) {
      const appld::Pose2D start{u(rng), u(rng), heading(rng)};
      appld::dwa::RolloutObstacleState state, memo_state;
      double ref = 0.0;
      bool ref_legal = true, legal = true;
      gen.rollout(start, {0.3, 0.0}, speed(rng), turn(rng),
                  [&](const appld::Pose2D& p, double c, double s) {
                    const double r = referenceCost(map, fp, infl, p);
                    std::size_t cell, memo_cell;
                    const bool ok = critic.visit(map, p, c, s, state, cell);
                    EXPECT_EQ(ok, r >= 0) << "pose " << p.x << "," << p.y << "," << p.theta;
                    EXPECT_EQ(critic.visit(map, p, c, s, memo_state, memo_cell, &memo), ok);
                    EXPECT_EQ(critic.cost(memo_state), critic.cost(state));
                    if (r < 0) ref_legal = false;
                    if (!ok) legal = false;
                    ref = std::max(ref, r);
                    return ok && r >= 0;
                  });
      ++compared;
      if (!ref_legal) {
        ++illegal;
        continue;
      }
      ASSERT_TRUE(legal);
      EXPECT_EQ(critic.cost(state), ref) << "trial " << trial;
      if (ref > 0) ++priced;
    }
  }
  // The scene must exercise all three outcomes.
  EXPECT_GT(illegal, 20);
  EXPECT_GT(priced, 20);
  EXPECT_GT(compared - illegal - priced, 5);
}

TEST(ObstacleCritic, LegalityTestAgreesWithTheReferenceWalk) {
  // Dense small posts and single cells, poses all over the map and past its edges.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4.5, 4.5);
  std::vector<std::pair<double, double>> posts;
  for (int i = 0; i < 120; ++i) posts.push_back({u(rng), u(rng)});
  const appld::Costmap map = scenes::costmap([&](double x, double y) {
    for (auto& p : posts)
      if (std::hypot(x - p.first, y - p.second) < (&p - posts.data()) % 3 * 0.04 + 0.02)
        return true;
    return false;
  });
  std::uniform_real_distribution<double> where(-5.3, 5.3), heading(-M_PI, M_PI);
  int legal = 0, illegal = 0;
  for (const appld::Footprint& fp : {appld::Footprint::jackal(), appld::Footprint::circle(0.2, 8),
                                     appld::Footprint({{0.3, 0.1}, {-0.1, 0.2}, {-0.2, -0.15}})}) {
    const appld::InflationModel infl({fp.inscribedRadius(), 0.3, 10.0}, 0.05);
    const appld::dwa::ObstacleCritic critic(fp, infl);
    const appld::dwa::ObstacleCritic::ClearZone zone = critic.clearZone(map);
    const appld::dwa::CellLocator locate(map, zone.inv_resolution);
    // The memoised form too (its hit path is a separate, inline code path).
    const appld::dwa::ObstacleCritic::OutlineMemo memo(map, critic);
    for (int trial = 0; trial < 20000; ++trial) {
      const appld::Pose2D pose{where(rng), where(rng), heading(rng)};
      int cx, cy;
      if (!map.worldToCell(pose.x, pose.y, cx, cy) || map.distanceAt(cx, cy) <= 0.0f) continue;
      float probed = std::numeric_limits<float>::infinity();
      appld::dwa::ObstacleCritic::ClearOutline fresh;
      const bool ok =
          critic.legal(map, zone, locate, pose, std::cos(pose.theta), std::sin(pose.theta), cx, cy,
                       map.distanceAt(cx, cy), probed, fresh);
      const bool ref = referenceCost(map, fp, infl, pose) >= 0;
      ASSERT_EQ(ok, ref) << "pose " << pose.x << "," << pose.y << "," << pose.theta;
      // Twice through the memo: the first call may fill the slot, the second reads it.
      for (int pass = 0; pass < 2; ++pass) {
        appld::dwa::ObstacleCritic::ClearOutline none;
        float memo_probed = std::numeric_limits<float>::infinity();
        ASSERT_EQ(critic.legal(map, zone, locate, pose, std::cos(pose.theta), std::sin(pose.theta),
                               cx, cy, map.distanceAt(cx, cy), memo_probed, none, &memo),
                  ref)
            << "memoised, pass " << pass << ", pose " << pose.x << "," << pose.y;
      }
      (ok ? legal : illegal) += 1;
    }
  }
  EXPECT_GT(legal, 5000);
  EXPECT_GT(illegal, 5000);
}
