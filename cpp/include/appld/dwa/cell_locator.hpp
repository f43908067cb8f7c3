// Costmap::worldToCell without its division, to the bit. worldToCell divides the
// offset from the origin by the resolution (as costmap_2d does) and truncates; a
// division costs several multiplications. Multiplying by the rounded inverse differs
// from the rounded quotient by a few units in the last place (|q| * 4e-16 at most), so
// wherever that product lies more than kMargin from a cell boundary (and from the map's
// edges) both truncate to the same cell; in the rare remaining cases the division
// decides.
#pragma once

#include "appld/costmap.hpp"

namespace appld::dwa {

class CellLocator {
 public:
  // `inverse`: 1.0 / map.resolution(), computed once by the caller.
  CellLocator(const Costmap& map, double inverse)
      : map_(map),
        ox_(map.origin().x),
        oy_(map.origin().y),
        inv_(inverse),
        w_(map.width()),
        h_(map.height()) {}

  // What map.worldToCell(x, y, cx, cy) gives.
  bool toCell(double x, double y, int& cx, int& cy) const {
    const double fx = (x - ox_) * inv_;
    const double fy = (y - oy_) * inv_;
    // Within 1e4 cells of the origin the product's error is below 4e-12 of a cell.
    if (fx > kMargin && fy > kMargin && fx < w_ - kMargin && fy < h_ - kMargin && fx < 1e4 &&
        fy < 1e4) {
      const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
      const double rx = fx - ix, ry = fy - iy;
      if (rx > kMargin && rx < 1.0 - kMargin && ry > kMargin && ry < 1.0 - kMargin) {
        cx = ix;
        cy = iy;
        return true;
      }
    }
    return map_.worldToCell(x, y, cx, cy);
  }

  // The cells (x0, y0, x1, y1, ...) of the four points (x, y) + R(c, s) (px[i], py[i]),
  // computed as ObstacleCritic's outline does, when every one is decided by the product
  // (the common case: one test for all, no branch per point); false leaves the caller to
  // locate them one by one.
  bool fourCells(double x, double y, double c, double s, const double* px, const double* py,
                 int* v) const {
    double f[8];
    for (int i = 0; i < 4; ++i) {
      f[2 * i] = (x + c * px[i] - s * py[i] - ox_) * inv_;
      f[2 * i + 1] = (y + s * px[i] + c * py[i] - oy_) * inv_;
    }
    bool ok = true;
    for (int i = 0; i < 8; ++i) {
      const double limit = (i & 1) ? h_ - kMargin : w_ - kMargin;
      ok &= f[i] > kMargin && f[i] < limit && f[i] < 1e4;
    }
    if (!ok) return false;
    for (int i = 0; i < 8; ++i) {
      v[i] = static_cast<int>(f[i]);
      const double r = f[i] - v[i];
      ok &= r > kMargin && r < 1.0 - kMargin;
    }
    return ok;
  }

 private:
  static constexpr double kMargin = 1e-9;
  const Costmap& map_;
  double ox_, oy_, inv_;
  int w_, h_;
};

}  // namespace appld::dwa
