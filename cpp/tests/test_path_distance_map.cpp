#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>

#include "appld/dwa/map_grid_critic.hpp"
#include "appld/path_distance_map.hpp"

namespace {

using appld::DistanceGrid;
using appld::InflationModel;
using appld::MapGridBlocking;

// A 7 x 5 grid (0.1 m cells) with a lethal wall at column 3, rows 0..2:
//   y=4  . . . . . . .
//   y=3  . . . . . . .
//   y=2  . . . # . . .
//   y=1  . . . # . . .
//   y=0  . . . # . . .
appld::Costmap handDrawn() {
  std::vector<std::uint8_t> lethal(7 * 5, 0);
  for (int y = 0; y <= 2; ++y) lethal[y * 7 + 3] = 1;
  return appld::Costmap(lethal, 7, 5, 0.1, {0.0, 0.0});
}

// Inscribed radius below one cell: only lethal cells cost 253 or more.
MapGridBlocking lethalOnly(double resolution) {
  return MapGridBlocking(InflationModel({0.05, 0.1, 10.0}, resolution));
}

struct Grids {
  DistanceGrid path, goal;
};

Grids grids(const appld::Costmap& map, const std::vector<appld::Point2>& path,
            const MapGridBlocking& blocking) {
  const auto plan = appld::adjustPlanResolution(path, {0, path.size() - 1}, map.resolution());
  Grids g;
  appld::computePathGrid(map, plan, blocking, nullptr, g.path);
  appld::computeGoalGrid(map, plan, blocking, g.goal);
  return g;
}

int at(const DistanceGrid& g, int x, int y) { return g.dist[y * 7 + x]; }

}  // namespace

TEST(MapGrid, BfsDistancesOnHandDrawnGrid) {
  const appld::Costmap map = handDrawn();
  // Path along row 4 from x=0 to x=6 (cell centres).
  const Grids m = grids(map, {{0.05, 0.45}, {0.65, 0.45}}, lethalOnly(0.1));
  ASSERT_TRUE(m.path.seeded);
  EXPECT_EQ(at(m.path, 0, 4), 0);
  EXPECT_EQ(at(m.path, 0, 0), 4);
  EXPECT_EQ(at(m.path, 2, 1), 3);
  EXPECT_EQ(at(m.path, 3, 1), DistanceGrid::kUnreachable);  // wall
  // Goal is the last path cell, (6, 4).
  EXPECT_EQ(m.goal.goal_cell, 4 * 7 + 6);
  EXPECT_EQ(at(m.goal, 6, 4), 0);
  EXPECT_EQ(at(m.goal, 6, 0), 4);
  EXPECT_EQ(at(m.goal, 0, 0), 10);  // 6 across + 4 up, the wall is not in the way
  // From (2,0) a monotone route up column 2 and along row 3 passes the wall's top:
  // 4 + 4 = 8 steps. From (4,0), right of the wall, also 2 + 4 = 6.
  EXPECT_EQ(at(m.goal, 2, 0), 8);
  EXPECT_EQ(at(m.goal, 4, 0), 6);
  EXPECT_EQ(at(m.path, 4, 0), 4);
}

TEST(MapGrid, InscribedCellsAreBlocked) {
  const appld::Costmap map = handDrawn();
  // Inscribed radius and inflation radius one cell: the ring next to the wall costs 253.
  const MapGridBlocking blocking(InflationModel({0.1, 0.1, 10.0}, 0.1));
  const Grids m = grids(map, {{0.05, 0.45}, {0.65, 0.45}}, blocking);
  EXPECT_EQ(at(m.path, 2, 1), DistanceGrid::kUnreachable);
  EXPECT_EQ(at(m.path, 1, 1), 3);
}

TEST(MapGrid, BlockingFollowsTheInflationRadius) {
  // Jackal: inscribed 0.265 m at 0.05 m cells. With inflation_radius 0.15 costmap_2d
  // inflates only 3 cells deep, so blocked cells are those within sqrt(9) cells; the
  // cell 4 cells away (0.20 m, inside the inscribed radius) is free in ROS.
  const MapGridBlocking narrow(InflationModel({0.265, 0.15, 10.0}, 0.05));
  EXPECT_EQ(narrow.key(), 9);
  // With 0.30 every cell within the inscribed radius: sqrt(28) * 0.05 = 0.2646 <= 0.265.
  const MapGridBlocking wide(InflationModel({0.265, 0.30, 10.0}, 0.05));
  EXPECT_EQ(wide.key(), 28);
  // A lethal cell at column 0 of a 10 x 1 strip.
  std::vector<std::uint8_t> lethal(10, 0);
  lethal[0] = 1;
  const appld::Costmap strip(lethal, 10, 1, 0.05, {0.0, 0.0});
  EXPECT_TRUE(narrow.blocked(strip, 0));
  EXPECT_TRUE(narrow.blocked(strip, 3));
  EXPECT_FALSE(narrow.blocked(strip, 4));
  EXPECT_TRUE(wide.blocked(strip, 5));
  EXPECT_FALSE(wide.blocked(strip, 6));
  // Only the lethal cells when the inscribed radius is below one cell.
  EXPECT_EQ(lethalOnly(0.1).key(), 0);
  EXPECT_EQ(lethalOnly(0.05).key(), 1);
}

TEST(MapGrid, PlanCellsInsideObstaclesAreSeeds) {
  // setTargetCells seeds every plan cell whatever its cost: the path through the wall's
  // cell (3, 1) gives it distance 0, and the search leaves it into free neighbours.
  const appld::Costmap map = handDrawn();
  const Grids m = grids(map, {{0.05, 0.15}, {0.65, 0.15}}, lethalOnly(0.1));
  EXPECT_EQ(at(m.path, 3, 1), 0);
  EXPECT_EQ(at(m.path, 3, 3), 3);                           // from the seed (2, 1): (3, 2) is wall
  EXPECT_EQ(at(m.path, 3, 0), DistanceGrid::kUnreachable);  // wall, not a plan cell
  // The local goal is the stretch's last point, (6, 1), and the goal search starts there.
  EXPECT_EQ(m.goal.goal_cell, 1 * 7 + 6);
}

TEST(MapGrid, AdjustPlanResolutionInsertsWhereMoreThanOneCellApart) {
  // 0.25 m apart at 0.1 m cells: ceil(2.5) = 3 steps, 2 points inserted; 0.1 m apart
  // (not more than one cell): none.
  const std::vector<appld::Point2> path = {{0.0, 0.0}, {0.25, 0.0}, {0.25, 0.1}};
  const auto out = appld::adjustPlanResolution(path, {0, 2}, 0.1);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_NEAR(out[1].x, 0.25 / 3, 1e-12);
  EXPECT_NEAR(out[2].x, 0.5 / 3, 1e-12);
  EXPECT_EQ(out[3].x, 0.25);
  EXPECT_EQ(out[4].y, 0.1);
  // Only the span's points.
  EXPECT_EQ(appld::adjustPlanResolution(path, {1, 2}, 0.1).size(), 2u);
}

TEST(MapGrid, CellsUnderTheRobotAreCrossedByThePathSearchOnly) {
  // A 7 x 1 corridor whose middle cell (3, 0) is lethal; the path covers cell 0 only.
  std::vector<std::uint8_t> lethal(7, 0);
  lethal[3] = 1;
  const appld::Costmap map(lethal, 7, 1, 0.1, {0.0, 0.0});
  const auto plan = appld::adjustPlanResolution({{0.05, 0.05}}, {0, 0}, 0.1);
  DistanceGrid blocked_path, open_path, goal;
  appld::computePathGrid(map, plan, lethalOnly(0.1), nullptr, blocked_path);
  EXPECT_EQ(blocked_path.dist[6], DistanceGrid::kUnreachable);
  std::vector<std::uint8_t> within(7, 0);
  within[3] = 1;
  appld::computePathGrid(map, plan, lethalOnly(0.1), &within, open_path);
  EXPECT_EQ(open_path.dist[3], 3);
  EXPECT_EQ(open_path.dist[6], 6);
}

TEST(MapGrid, PathOutsideWindowSeedsNothing) {
  const appld::Costmap map = handDrawn();
  const Grids m = grids(map, {{5.0, 5.0}, {6.0, 6.0}}, lethalOnly(0.1));
  EXPECT_FALSE(m.path.seeded);
  EXPECT_FALSE(m.goal.seeded);
  EXPECT_EQ(m.path.dist[0], DistanceGrid::kUnreachable);
}

TEST(MapGrid, GoalDistanceAsMapGridHoldsIt) {
  // 7 x 5 at 0.1 m; path along row 4, so the local goal is (6, 4).
  //   y=4  . . . . . . .
  //   y=3  . # # # . . .
  //   y=2  . # o # . . .    o: free but walled in
  //   y=1  . # # # . # #
  //   y=0  . . . . . # #    a 2 x 2 block at the corner
  std::vector<std::uint8_t> lethal(7 * 5, 0);
  for (int x = 1; x <= 3; ++x) lethal[3 * 7 + x] = lethal[1 * 7 + x] = 1;
  lethal[2 * 7 + 1] = lethal[2 * 7 + 3] = 1;
  for (int y = 0; y <= 1; ++y) lethal[y * 7 + 5] = lethal[y * 7 + 6] = 1;
  const appld::Costmap map(lethal, 7, 5, 0.1, {0.0, 0.0});
  const MapGridBlocking blocking = lethalOnly(0.1);
  const Grids m = grids(map, {{0.05, 0.45}, {0.65, 0.45}}, blocking);
  ASSERT_TRUE(m.goal.seeded);
  using appld::dwa::mapGridGoalDistance;
  // Reached: the BFS distance, 6 across and 4 down.
  EXPECT_EQ(mapGridGoalDistance(m.goal, map, blocking, 0, 0), 10.0);
  // Blocked next to a reached cell: MapGrid's obstacleCosts(), the cell count.
  EXPECT_EQ(mapGridGoalDistance(m.goal, map, blocking, 1, 3), 35.0);
  EXPECT_EQ(mapGridGoalDistance(m.goal, map, blocking, 5, 0), 35.0);
  // Never met by the BFS: unreachableCellCosts(), one more, whether free or blocked.
  EXPECT_EQ(mapGridGoalDistance(m.goal, map, blocking, 2, 2), 36.0);
  EXPECT_EQ(mapGridGoalDistance(m.goal, map, blocking, 6, 0), 36.0);
}

TEST(MapGridCache, OneEntryPerBlockingAndSpanEqualToADirectBuild) {
  const appld::Costmap map = handDrawn();
  const std::vector<appld::Point2> path = {{0.05, 0.45}, {0.35, 0.45}, {0.65, 0.45}};
  const appld::MapGridCache cache;
  EXPECT_EQ(cache.memoryBytes(), 0u);
  const MapGridBlocking loose = lethalOnly(0.1);
  const MapGridBlocking tight(InflationModel({0.1, 0.1, 10.0}, 0.1));
  // Packed: a distance per row (5) and a byte per cell (35), for each grid.
  const std::size_t entry = 2 * (5 * sizeof(std::uint16_t) + 35);
  const Grids direct = grids(map, path, loose);
  const appld::MapGrids a = cache.get(map, path, loose, {0, 2});
  EXPECT_EQ(a.path.dist, direct.path.dist);
  EXPECT_EQ(a.goal.dist, direct.goal.dist);
  EXPECT_EQ(cache.memoryBytes(), entry);
  const appld::MapGrids b = cache.get(map, path, tight, {0, 2});
  EXPECT_EQ(b.path.dist[1 * 7 + 2], DistanceGrid::kUnreachable);
  EXPECT_EQ(cache.memoryBytes(), 2 * entry);
  // Kept, not rebuilt, and unpacked as it was built.
  const appld::MapGrids again = cache.get(map, path, loose, {0, 2});
  EXPECT_EQ(cache.memoryBytes(), 2 * entry);
  EXPECT_EQ(again.path.dist, direct.path.dist);
  EXPECT_EQ(again.goal.dist, direct.goal.dist);
  EXPECT_EQ(again.path.seeded, direct.path.seeded);
  EXPECT_EQ(again.goal.goal_cell, direct.goal.goal_cell);
  const auto& c = cache.get(map, path, loose, {0, 1});  // a shorter span: goal (3, 4)
  EXPECT_EQ(c.goal.goal_cell, 4 * 7 + 3);
  EXPECT_EQ(cache.memoryBytes(), 3 * entry);
}

TEST(MapGridCache, RowsSpanningManyDistancesArePackedWide) {
  // A serpentine corridor: one row holds distances 255 and more apart.
  const int w = 300, h = 5;
  std::vector<std::uint8_t> lethal(w * h, 0);
  for (int x = 0; x < w - 1; ++x) lethal[1 * w + x] = 1;
  const appld::Costmap map(lethal, w, h, 0.05, {0.0, 0.0});
  const std::vector<appld::Point2> path = {{0.025, 0.025}, {0.025, 0.025}};
  const MapGridBlocking blocking(InflationModel({0.02, 0.03, 10.0}, 0.05));  // lethal only
  const Grids direct = grids(map, path, blocking);
  ASSERT_NE(direct.path.dist[2 * w + 0], DistanceGrid::kUnreachable);
  ASSERT_GE(direct.path.dist[2 * w + 0], 255 + 2);  // around the wall's end and back
  const appld::MapGridCache cache;
  const appld::MapGrids& got = cache.get(map, path, blocking, {0, 1});
  EXPECT_EQ(got.path.dist, direct.path.dist);
  EXPECT_EQ(got.goal.dist, direct.goal.dist);
  EXPECT_GT(cache.memoryBytes(), 2 * (h * sizeof(std::uint16_t) + w * h));
  // Another entry's unpacking, then this one's again.
  const appld::MapGridCache other;
  (void)other.get(map, path, blocking, {0, 0});
  EXPECT_EQ(cache.get(map, path, blocking, {0, 1}).path.dist, direct.path.dist);
}

TEST(MapGrid, OpeningCellsEqualsSearchingWithThemOpen) {
  // Random clutter, random plans, random footprint-sized patches of opened cells: the
  // incremental update gives exactly the grid a fresh search with within_robot gives.
  std::uint32_t rng = 12345;
  auto next = [&rng] {
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
  };
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 60, h = 50;
    std::vector<std::uint8_t> lethal(w * h, 0);
    for (int k = 0; k < 90; ++k) lethal[next() % (w * h)] = 1;
    const appld::Costmap map(lethal, w, h, 0.05, {0.0, 0.0});
    const MapGridBlocking blocking(InflationModel({0.12, 0.15, 10.0}, 0.05));
    std::vector<appld::Point2> path;
    for (int k = 0; k < 4; ++k) path.push_back({0.05 * (next() % w), 0.05 * (next() % h)});
    const auto plan = appld::adjustPlanResolution(path, {0, path.size() - 1}, 0.05);
    DistanceGrid base, fresh, opened_grid;
    appld::computePathGrid(map, plan, blocking, nullptr, base);
    std::vector<std::uint8_t> within(w * h, 0);
    std::vector<std::size_t> opened;
    const int cx = next() % (w - 12), cy = next() % (h - 12);
    for (int y = cy; y < cy + 11; ++y) {
      for (int x = cx; x < cx + 12; ++x) {
        const std::size_t i = static_cast<std::size_t>(y * w + x);
        within[i] = 1;
        if (blocking.blocked(map, i)) opened.push_back(i);
      }
    }
    appld::computePathGrid(map, plan, blocking, &within, fresh);
    appld::openPathGrid(map, blocking, within, opened, base, opened_grid);
    ASSERT_EQ(fresh.dist, opened_grid.dist) << "trial " << trial;
  }
}

namespace {

// MapGrid's search written the plain way (the blocking's rounding of every distance,
// bounds by coordinates, a std::queue) for the library's to be checked against.
struct Reference {
  const appld::Costmap& map;
  double max_squared_cells;

  bool blocked(std::size_t i) const {
    const double d = map.distance()[i];
    if (d <= 0.0) return true;
    const double cells = d * (1.0 / map.resolution());
    return std::floor(cells * cells + 0.5) <= max_squared_cells;
  }

  DistanceGrid search(const std::vector<int>& seeds,
                      const std::vector<std::uint8_t>* within) const {
    const int w = map.width(), h = map.height();
    DistanceGrid g;
    g.dist.assign(static_cast<std::size_t>(w) * h, DistanceGrid::kUnreachable);
    std::queue<int> q;
    for (int s : seeds) {
      if (g.dist[s] == 0) continue;
      g.dist[s] = 0;
      q.push(s);
    }
    while (!q.empty()) {
      const int i = q.front();
      q.pop();
      const int x = i % w, y = i / w;
      const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int j = ny * w + nx;
        if (g.dist[j] != DistanceGrid::kUnreachable) continue;
        if (!(within != nullptr && (*within)[j]) && blocked(j)) continue;
        g.dist[j] = static_cast<std::uint16_t>(g.dist[i] + 1);
        q.push(j);
      }
    }
    return g;
  }

  std::vector<int> planCells(const std::vector<appld::Point2>& plan) const {
    std::vector<int> cells;
    for (const appld::Point2& p : plan) {
      int cx, cy;
      if (map.worldToCell(p.x, p.y, cx, cy))
        cells.push_back(cy * map.width() + cx);
      else if (!cells.empty())
        break;
    }
    return cells;
  }
};

}  // namespace

TEST(MapGrid, RandomMapsPlansAndBlockingsMatchAPlainSearch) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 150; ++trial) {
    const int w = 20 + static_cast<int>(rng() % 140), h = 20 + static_cast<int>(rng() % 140);
    const double res = trial % 3 == 0 ? 0.1 : 0.05;
    std::vector<std::uint8_t> lethal(static_cast<std::size_t>(w) * h, 0);
    const double density = 0.002 + 0.05 * unit(rng);
    for (auto& c : lethal) c = unit(rng) < density;
    const appld::Costmap map(lethal, w, h, res, {-1.0, 0.5});
    const InflationModel inflation(
        {0.02 + 0.4 * unit(rng), 0.5 * unit(rng), 1.0 + 10.0 * unit(rng)}, res);
    const MapGridBlocking blocking(inflation);
    const Reference ref{map, static_cast<double>(blocking.key())};
    for (std::size_t i = 0; i < lethal.size(); ++i)
      ASSERT_EQ(blocking.blocked(map, i), ref.blocked(i)) << "trial " << trial << " cell " << i;

    // Polylines wandering in and out of the window.
    std::vector<appld::Point2> path;
    const int points = 2 + static_cast<int>(rng() % 6);
    for (int k = 0; k < points; ++k)
      path.push_back({-1.5 + (w * res + 1.0) * unit(rng), (h * res + 1.0) * unit(rng)});
    const auto plan = appld::adjustPlanResolution(path, {0, path.size() - 1}, res);
    const std::vector<int> cells = ref.planCells(plan);
    std::vector<std::uint8_t> within(lethal.size(), 0);
    std::vector<std::size_t> opened;
    const int rx = static_cast<int>(rng() % w), ry = static_cast<int>(rng() % h);
    for (int y = ry; y < std::min(h, ry + 12); ++y) {
      for (int x = rx; x < std::min(w, rx + 12); ++x) {
        within[y * w + x] = 1;
        if (blocking.blocked(map, y * w + x)) opened.push_back(y * w + x);
      }
    }

    DistanceGrid path_grid, path_within, goal_grid, opened_grid;
    appld::computePathGrid(map, plan, blocking, nullptr, path_grid);
    appld::computePathGrid(map, plan, blocking, &within, path_within);
    appld::computeGoalGrid(map, plan, blocking, goal_grid);
    appld::MapGrids both;
    appld::computeMapGrids(map, plan, blocking, both);
    const appld::MapGridCache cache;
    const appld::MapGrids& cached = cache.get(map, path, blocking, {0, path.size() - 1});
    ASSERT_EQ(path_grid.seeded, !cells.empty());
    ASSERT_EQ(goal_grid.seeded, !cells.empty());
    if (cells.empty()) {
      ASSERT_EQ(path_grid.dist, std::vector<std::uint16_t>(lethal.size(), 0xFFFF));
      ASSERT_EQ(goal_grid.goal_cell, -1);
      continue;
    }
    const DistanceGrid want_path = ref.search(cells, nullptr);
    const DistanceGrid want_within = ref.search(cells, &within);
    const DistanceGrid want_goal = ref.search({cells.back()}, nullptr);
    ASSERT_EQ(path_grid.dist, want_path.dist) << "trial " << trial;
    ASSERT_EQ(path_within.dist, want_within.dist) << "trial " << trial;
    ASSERT_EQ(goal_grid.dist, want_goal.dist) << "trial " << trial;
    ASSERT_EQ(goal_grid.goal_cell, cells.back());
    ASSERT_EQ(both.path.dist, want_path.dist);
    ASSERT_EQ(both.goal.dist, want_goal.dist);
    ASSERT_EQ(both.goal.goal_cell, cells.back());
    ASSERT_EQ(cached.path.dist, want_path.dist);
    ASSERT_EQ(cached.goal.dist, want_goal.dist);
    appld::openPathGrid(map, blocking, within, opened, path_grid, opened_grid);
    ASSERT_EQ(opened_grid.dist, want_within.dist) << "trial " << trial;

    // Lazy grids answer every read, in any order, as the full search does; a read of a
    // few cells near one spot leaves most of the map unsearched.
    appld::MapGrids lazy;
    appld::startMapGrids(map, plan, blocking, lazy);
    DistanceGrid lazy_within;
    appld::startPathGrid(map, plan, blocking, &within, lazy_within);
    const appld::MapGridCache lazy_cache(true);
    const appld::MapGrids& lazy_cached = lazy_cache.get(map, path, blocking, {0, path.size() - 1});
    ASSERT_EQ(&lazy_cached, &lazy_cache.get(map, path, blocking, {0, path.size() - 1}));
    ASSERT_EQ(lazy.goal.goal_cell, cells.back());
    ASSERT_EQ(lazy.path.seeded, true);
    std::vector<std::size_t> order(lethal.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    const std::size_t first = order[0];
    ASSERT_EQ(lazy.path.at(first), want_path.dist[first]);
    ASSERT_EQ(lazy.goal.at(first), want_goal.dist[first]);
    for (std::size_t i : order) {
      ASSERT_EQ(lazy.path.at(i), want_path.dist[i]) << "trial " << trial << " cell " << i;
      ASSERT_EQ(lazy.goal.at(i), want_goal.dist[i]) << "trial " << trial << " cell " << i;
      ASSERT_EQ(lazy_within.at(i), want_within.dist[i]) << "trial " << trial << " cell " << i;
      ASSERT_EQ(lazy_cached.path.at(i), want_path.dist[i]) << "trial " << trial << " cell " << i;
    }
    // Every cell read once: what the grids hold is the full search's.
    ASSERT_EQ(lazy.path.dist, want_path.dist);
    ASSERT_EQ(lazy.goal.dist, want_goal.dist);
    DistanceGrid reopened;
    EXPECT_THROW(appld::openPathGrid(map, blocking, within, opened, lazy.path, reopened),
                 appld::Error);
  }
}

TEST(MapGrid, ALazyGridHoldsTheCellsReadAndAnswersLikeTheFullSearch) {
  // An open 100 x 100 map with the plan along the bottom row. Reads get the full
  // search's answers, and the grid's storage holds only the cells read so far.
  const int w = 100, h = 100;
  const appld::Costmap map(std::vector<std::uint8_t>(w * h, 0), w, h, 0.05, {0.0, 0.0});
  const MapGridBlocking blocking(InflationModel({0.1, 0.2, 10.0}, 0.05));
  const std::vector<appld::Point2> plan =
      appld::adjustPlanResolution({{0.025, 0.025}, {4.975, 0.025}}, {0, 1}, 0.05);
  appld::MapGrids lazy;
  appld::startMapGrids(map, plan, blocking, lazy);
  EXPECT_EQ(lazy.path.at(2 * w + 50), 2);
  const auto known = std::count_if(lazy.path.dist.begin(), lazy.path.dist.end(),
                                   [](std::uint16_t d) { return d != DistanceGrid::kUnreachable; });
  EXPECT_EQ(known, 1);  // only the cell read is written out
  // The goal is the row's last cell: (50, 2) is 49 + 2 steps from it.
  EXPECT_EQ(lazy.goal.at(2 * w + 50), 51);
  EXPECT_EQ(lazy.goal.at(99), 0);
  EXPECT_EQ(lazy.goal.at(99 * w), 99 + 99);
}

TEST(MapGridBlocking, OneComparisonBlocksExactlyWhatTheRoundingBlocks) {
  // Any float, not only a field's: the floats next to every ring's distance, and random ones.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> any(-0.1f, 1.0f);
  for (double inscribed : {0.02, 0.1, 0.265, 0.3, 0.49}) {
    for (double radius : {0.0, 0.1, 0.3, 0.55}) {
      for (double res : {0.05, 0.1}) {
        const MapGridBlocking blocking(InflationModel({inscribed, radius, 10.0}, res));
        auto rounded = [&](float d) {
          if (d <= 0.0) return true;
          const double cells = d * (1.0 / res);
          return std::floor(cells * cells + 0.5) <= blocking.key();
        };
        std::vector<float> probes;
        for (int n = 0; n <= 400; ++n) {
          float d = static_cast<float>(std::sqrt(n + 0.5) * res);
          for (int k = 0; k < 8; ++k) d = std::nextafter(d, 0.0f);
          for (int k = 0; k < 16; ++k, d = std::nextafter(d, 2.0f)) probes.push_back(d);
          probes.push_back(static_cast<float>(std::sqrt(n) * res));
        }
        for (int k = 0; k < 2000; ++k) probes.push_back(any(rng));
        for (float d : probes) {
          ASSERT_EQ(d <= blocking.maxBlockedDistance(), rounded(d))
              << "d " << d << " inscribed " << inscribed << " radius " << radius;
        }
      }
    }
  }
}
