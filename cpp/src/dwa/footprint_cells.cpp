#include "appld/dwa/footprint_cells.hpp"

#include <cmath>
#include <cstdlib>

namespace appld::dwa {

void lineCells(int x0, int x1, int y0, int y1, std::vector<GridCell>& out) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
  // The major axis advances every step, the minor one when the numerator overflows.
  const bool x_major = dx >= dy;
  const int den = x_major ? dx : dy;
  const int add = x_major ? dy : dx;
  int num = den / 2;
  int x = x0, y = y0;
  for (int k = 0; k <= den; ++k) {
    out.push_back({x, y});
    num += add;
    if (num >= den) {
      num -= den;
      if (x_major) {
        y += sy;
      } else {
        x += sx;
      }
    }
    if (x_major) {
      x += sx;
    } else {
      y += sy;
    }
  }
}

namespace {

// FootprintHelper::getFillCells. Its "bubble sort" steps back one place after a swap,
// which is an insertion sort by x; equal x keep their order.
void fillCells(std::vector<GridCell>& cells) {
  std::size_t i = 0;
  while (i + 1 < cells.size()) {
    if (cells[i].x > cells[i + 1].x) {
      std::swap(cells[i], cells[i + 1]);
      if (i > 0) --i;
    } else {
      ++i;
    }
  }
  // ROS pairs the cells two by two per column, whatever the column holds, and tests the
  // index against the growing list: once the outline is used up, the column's bounds
  // come from fill cells already appended.
  i = 0;
  const int min_x = cells.front().x;
  const int max_x = cells.back().x;
  for (int x = min_x; x <= max_x; ++x) {
    if (i + 1 >= cells.size()) break;
    GridCell lo = cells[i], hi = cells[i + 1];
    if (!(cells[i].y < cells[i + 1].y)) std::swap(lo, hi);
    i += 2;
    while (i < cells.size() && cells[i].x == x) {
      if (cells[i].y < lo.y) {
        lo = cells[i];
      } else if (cells[i].y > hi.y) {
        hi = cells[i];
      }
      ++i;
    }
    for (int y = lo.y; y < hi.y; ++y) cells.push_back({x, y});
  }
}

}  // namespace

std::vector<GridCell> footprintCells(const std::vector<Point2>& polygon, const Pose2D& pose,
                                     const Costmap& map) {
  std::vector<GridCell> cells;
  if (polygon.size() <= 1) {
    int cx, cy;
    if (map.worldToCell(pose.x, pose.y, cx, cy)) cells.push_back({cx, cy});
    return cells;
  }
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  auto cellOf = [&](const Point2& v, int& cx, int& cy) {
    return map.worldToCell(pose.x + (v.x * c - v.y * s), pose.y + (v.x * s + v.y * c), cx, cy);
  };
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    int x0, y0, x1, y1;
    if (!cellOf(polygon[k], x0, y0) || !cellOf(polygon[(k + 1) % n], x1, y1)) return cells;
    lineCells(x0, x1, y0, y1, cells);
  }
  fillCells(cells);
  return cells;
}

}  // namespace appld::dwa
