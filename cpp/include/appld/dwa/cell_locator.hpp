// Costmap::worldToCell without its division, to the bit. worldToCell divides the
// offset from the origin by the resolution (as costmap_2d does) and truncates; a
// division costs several multiplications. Multiplying by the rounded inverse differs
// from the rounded quotient by a few units in the last place (|q| * 4e-16 at most), so
// wherever that product lies more than kMargin from a cell boundary (and from the map's
// edges) both truncate to the same cell; in the rare remaining cases the division
// decides. With SSE2 (every x86-64) the coordinates are computed and tested two at a
// time: the same IEEE operations in the same order per lane, so the same bits, with
// one mask test in place of a compare and branch per coordinate.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
        upper_x_(std::min(map.width() - kMargin, 1e4)),
        upper_y_(std::min(map.height() - kMargin, 1e4)) {
#if defined(__SSE2__)
    origin_ = _mm_set_pd(oy_, ox_);
    inverse_ = _mm_set1_pd(inv_);
    upper_ = _mm_set_pd(upper_y_, upper_x_);
    ox2_ = _mm_set1_pd(ox_);
    oy2_ = _mm_set1_pd(oy_);
    upper_x2_ = _mm_set1_pd(upper_x_);
    upper_y2_ = _mm_set1_pd(upper_y_);
    // (1, width) per vertex, as 16-bit pairs; only used on maps where smallIndices holds.
    row_ =
        _mm_set1_epi32(static_cast<int>((static_cast<unsigned>(map.width()) & 0xFFFFu) << 16 | 1u));
#endif
  }

  // What map.worldToCell(x, y, cx, cy) gives.
  bool toCell(double x, double y, int& cx, int& cy) const {
#if defined(__SSE2__)
    const __m128d f = _mm_mul_pd(_mm_sub_pd(_mm_set_pd(y, x), origin_), inverse_);
    const __m128i cell = _mm_cvttpd_epi32(f);
    if (_mm_movemask_pd(decidedMask(f, cell, upper_)) == 3) {
      cx = _mm_cvtsi128_si32(cell);
      cy = _mm_cvtsi128_si32(_mm_shuffle_epi32(cell, 1));
      return true;
    }
#else
    const double fx = (x - ox_) * inv_;
    const double fy = (y - oy_) * inv_;
    // Within 1e4 cells of the origin the product's error is below 4e-12 of a cell.
    if (fx > kMargin && fy > kMargin && fx < upper_x_ && fy < upper_y_) {
      const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
      const double rx = fx - ix, ry = fy - iy;
      if (rx > kMargin && rx < 1.0 - kMargin && ry > kMargin && ry < 1.0 - kMargin) {
        cx = ix;
        cy = iy;
        return true;
      }
    }
#endif
    return map_.worldToCell(x, y, cx, cy);
  }

  // The cells (x0, y0, x1, y1, ...) of the four points (x, y) + R(c, s) (px[i], py[i]),
  // computed as ObstacleCritic's outline does, when every one is decided by the product
  // (the common case: one test for all, no branch per point); false leaves the caller to
  // locate them one by one. With `indices`, on a map of at most 65536 cells and sides
  // below 32768 (smallIndices), it also receives their flat indices y * width + x as
  // four 16-bit fields, the first lowest.
  bool fourCells(double x, double y, double c, double s, const double* px, const double* py, int* v,
                 std::uint64_t* indices = nullptr) const {
#if defined(__SSE2__)
    const __m128d vc = _mm_set1_pd(c), vs = _mm_set1_pd(s);
    const __m128d vx = _mm_set1_pd(x), vy = _mm_set1_pd(y);
    const __m128d ox = ox2_, oy = oy2_, inv = inverse_, upper_x = upper_x2_, upper_y = upper_y2_;
    __m128d ok = _mm_castsi128_pd(_mm_set1_epi32(-1));
    __m128i xy[2];
    for (int h = 0; h < 4; h += 2) {
      const __m128d qx = _mm_loadu_pd(px + h), qy = _mm_loadu_pd(py + h);
      const __m128d fx = _mm_mul_pd(
          _mm_sub_pd(_mm_sub_pd(_mm_add_pd(vx, _mm_mul_pd(vc, qx)), _mm_mul_pd(vs, qy)), ox), inv);
      const __m128d fy = _mm_mul_pd(
          _mm_sub_pd(_mm_add_pd(_mm_add_pd(vy, _mm_mul_pd(vs, qx)), _mm_mul_pd(vc, qy)), oy), inv);
      const __m128i cx = _mm_cvttpd_epi32(fx), cy = _mm_cvttpd_epi32(fy);
      ok = _mm_and_pd(ok, _mm_and_pd(decidedMask(fx, cx, upper_x), decidedMask(fy, cy, upper_y)));
      xy[h / 2] = _mm_unpacklo_epi32(cx, cy);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(v + 2 * h), xy[h / 2]);
    }
    if (_mm_movemask_pd(ok) != 3) return false;
    if (indices != nullptr) {
      // Decided cells lie on the map, so every coordinate fits a signed 16-bit lane:
      // x + y * width per vertex in one multiply-add, whose 32-bit sums are below 65536;
      // their low halves, gathered, are the four fields.
      const __m128i m = _mm_madd_epi16(_mm_packs_epi32(xy[0], xy[1]), row_);
      const __m128i low = _mm_shufflehi_epi16(_mm_shufflelo_epi16(m, 0x08), 0x08);
      *indices = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_shuffle_epi32(low, 0x08)));
    }
    return true;
#else
    double f[8];
    for (int i = 0; i < 4; ++i) {
      f[2 * i] = (x + c * px[i] - s * py[i] - ox_) * inv_;
      f[2 * i + 1] = (y + s * px[i] + c * py[i] - oy_) * inv_;
    }
    bool ok = true;
    for (int i = 0; i < 8; ++i) ok &= f[i] > kMargin && f[i] < ((i & 1) ? upper_y_ : upper_x_);
    if (!ok) return false;
    for (int i = 0; i < 8; ++i) {
      v[i] = static_cast<int>(f[i]);
      const double r = f[i] - v[i];
      ok &= r > kMargin && r < 1.0 - kMargin;
    }
    if (ok && indices != nullptr) {
      *indices = 0;
      for (int i = 0; i < 4; ++i)
        *indices |= static_cast<std::uint64_t>(v[2 * i] + v[2 * i + 1] * map_.width()) << (16 * i);
    }
    return ok;
#endif
  }

  // Whether fourCells can give the flat indices on a map of this size.
  static bool smallIndices(int width, int height) {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) <= 65536 &&
           width < 32768 && height < 32768;
  }

 private:
  static constexpr double kMargin = 1e-9;
#if defined(__SSE2__)
  // Per lane, whether the coordinate `f` (in cells, its truncation `cell`) lies in
  // (kMargin, upper) and more than kMargin from a cell boundary: clear for NaN. The
  // truncations are used only where it is set, where they are in range.
  static __m128d decidedMask(__m128d f, __m128i cell, __m128d upper) {
    const __m128d margin = _mm_set1_pd(kMargin), inner = _mm_set1_pd(1.0 - kMargin);
    // r > kMargin implies f > kMargin: below 0 the truncation (towards zero, or INT_MIN
    // out of int's range) is at least f, so r <= 0, and on [0, 1) r is f itself.
    const __m128d r = _mm_sub_pd(f, _mm_cvtepi32_pd(cell));
    const __m128d off = _mm_and_pd(_mm_cmpgt_pd(r, margin), _mm_cmplt_pd(r, inner));
    return _mm_and_pd(_mm_cmplt_pd(f, upper), off);
  }
#endif
  const Costmap& map_;
  double ox_, oy_, inv_;
  // Within 1e4 cells of the origin the product's error is below 4e-12 of a cell, so the
  // coordinates the product decides lie below these.
  double upper_x_, upper_y_;
#if defined(__SSE2__)
  // The same in both lanes or (x, y) pairs, built once for the many calls.
  __m128d origin_, inverse_, upper_, ox2_, oy2_, upper_x2_, upper_y2_;
  __m128i row_;
#endif
};

}  // namespace appld::dwa
