// CellLocator (the DWA's division-free worldToCell) against Costmap::worldToCell: the
// same cell, or the same refusal, for random points, points on and next to cell
// boundaries and the map's edges, and points far off the map; fourCells gives the cells
// of a footprint's four corners as worldToCell does whenever it accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "appld/dwa/cell_locator.hpp"

namespace {

void expectSame(const appld::Costmap& map, const appld::dwa::CellLocator& locate, double x,
                double y) {
  int ax = -7, ay = -7, bx = -7, by = -7;
  const bool a = map.worldToCell(x, y, ax, ay);
  const bool b = locate.toCell(x, y, bx, by);
  ASSERT_EQ(a, b) << x << " " << y;
  if (a) {
    ASSERT_EQ(ax, bx) << x << " " << y;
    ASSERT_EQ(ay, by) << x << " " << y;
  }
}

TEST(DwaCellLocator, MatchesWorldToCell) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double resolutions[] = {0.05, 0.1, 0.025, 0.03, 1.0 / 3.0, 0.07};
  for (double res : resolutions) {
    for (int m = 0; m < 20; ++m) {
      const int w = 1 + static_cast<int>(u(rng) * 300), h = 1 + static_cast<int>(u(rng) * 300);
      const appld::Point2 origin{(u(rng) - 0.5) * 40.0, (u(rng) - 0.5) * 40.0};
      const appld::Costmap map(std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0), w, h,
                               res, origin);
      const appld::dwa::CellLocator locate(map, 1.0 / map.resolution());
      for (int k = 0; k < 2000; ++k) {
        // Anywhere around the map.
        expectSame(map, locate, origin.x + (u(rng) * 1.4 - 0.2) * w * res,
                   origin.y + (u(rng) * 1.4 - 0.2) * h * res);
        // On a cell boundary (or the map's edge), and a few ulps either side.
        const int i = static_cast<int>(u(rng) * (w + 1)), j = static_cast<int>(u(rng) * (h + 1));
        const double bx = origin.x + i * res, by = origin.y + j * res;
        for (int step = -3; step <= 3; ++step) {
          double x = bx, y = by;
          for (int s = 0; s < std::abs(step); ++s) {
            x = std::nextafter(x, step > 0 ? 1e300 : -1e300);
            y = std::nextafter(y, step > 0 ? 1e300 : -1e300);
          }
          expectSame(map, locate, x, y);
          expectSame(map, locate, x, origin.y + (j + 0.5) * res);
          expectSame(map, locate, origin.x + (i + 0.5) * res, y);
        }
      }
      const double inf = std::numeric_limits<double>::infinity();
      for (double far : {1e12, -1e12, 1e300, -1e300, inf, -inf, std::nan("")}) {
        expectSame(map, locate, far, origin.y + 0.5 * res);
        expectSame(map, locate, origin.x + 0.5 * res, far);
      }
    }
  }
}

// The corners as ObstacleCritic's outline computes them, located by worldToCell.
bool cornersByDivision(const appld::Costmap& map, double x, double y, double c, double s,
                       const double* px, const double* py, int* v) {
  for (int i = 0; i < 4; ++i) {
    const double wx = x + c * px[i] - s * py[i];
    const double wy = y + s * px[i] + c * py[i];
    if (!map.worldToCell(wx, wy, v[2 * i], v[2 * i + 1])) return false;
  }
  return true;
}

TEST(DwaCellLocator, FourCellsMatchWorldToCell) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double px[4] = {0.254, 0.254, -0.254, -0.254};
  const double py[4] = {0.215, -0.215, -0.215, 0.215};
  // The second size has flat indices up to 65535, past a signed 16-bit lane's range.
  for (const auto& [w, h] : {std::pair{200, 160}, std::pair{256, 256}})
    for (double res : {0.05, 0.025, 0.1, 1.0 / 3.0}) {
      const appld::Point2 origin{-4.3, 2.1};
      SCOPED_TRACE(w);
      const appld::Costmap map(std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0), w, h,
                               res, origin);
      const appld::dwa::CellLocator locate(map, 1.0 / map.resolution());
      int accepted = 0, inside = 0;
      for (int k = 0; k < 20000; ++k) {
        // Around the map and past its edges; every tenth pose on a cell boundary.
        double x = origin.x + (u(rng) * 1.2 - 0.1) * w * res;
        double y = origin.y + (u(rng) * 1.2 - 0.1) * h * res;
        if (k % 10 == 0) x = origin.x + static_cast<int>(u(rng) * w) * res - px[0];
        const double theta = (u(rng) - 0.5) * 2.0 * M_PI;
        const double c = k % 7 == 0 ? 1.0 : std::cos(theta), s = k % 7 == 0 ? 0.0 : std::sin(theta);
        int fast[8], slow[8];
        const bool all_on_map = cornersByDivision(map, x, y, c, s, px, py, slow);
        inside += all_on_map;
        std::uint64_t indices = 0;
        if (!locate.fourCells(x, y, c, s, px, py, fast, &indices)) continue;
        ++accepted;
        ASSERT_TRUE(all_on_map) << x << " " << y << " " << theta;
        for (int i = 0; i < 8; ++i) ASSERT_EQ(fast[i], slow[i]) << x << " " << y << " " << theta;
        for (int i = 0; i < 4; ++i) {
          ASSERT_EQ((indices >> (16 * i)) & 0xFFFF, map.index(slow[2 * i], slow[2 * i + 1]))
              << x << " " << y << " " << theta;
        }
      }
      // Only corners within 1e-9 of a cell of a boundary are left to the division.
      EXPECT_GT(accepted, inside * 9 / 10) << res;
    }
  int v[8];
  const appld::Costmap map(std::vector<std::uint8_t>(100, 0), 10, 10, 0.05, {0.0, 0.0});
  const appld::dwa::CellLocator locate(map, 20.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {std::nan(""), inf, -inf, 1e300, -1e300}) {
    EXPECT_FALSE(locate.fourCells(bad, 0.25, 1.0, 0.0, px, py, v));
    EXPECT_FALSE(locate.fourCells(0.25, bad, 1.0, 0.0, px, py, v));
  }
}

}  // namespace
