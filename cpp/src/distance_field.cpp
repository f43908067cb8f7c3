#include "appld/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace appld {

namespace {

struct Scratch {
  std::vector<int> column;      // per cell: rows to the nearest lethal cell of its column
  std::vector<int> f;           // one row's squared column distances
  std::vector<std::int64_t> g;  // and those plus the squared column index
  std::vector<int> v;           // lower envelope: the parabolas' apex columns
  std::vector<int> live;        // the columns holding a lethal cell
  // and where each takes over, num / den: exact, and compared without dividing
  std::vector<std::int64_t> num, den;
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

void computeDistanceField(const std::uint8_t* lethal, int width, int height, double resolution,
                          float* out) {
  if (width <= 0 || height <= 0) throw Error("distance field: empty grid");
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (std::none_of(lethal, lethal + n, [](std::uint8_t v) { return v != 0; })) {
    std::fill(out, out + n, std::numeric_limits<float>::infinity());
    return;
  }
  // Felzenszwalb and Huttenlocher's separable transform in exact integers: the squared
  // distance to the nearest lethal cell down each column, then its lower envelope along
  // each row. OpenCV's precise transform (the reference) computes the same integers in
  // floats, exactly below 2^24, and takes their float square root.
  Scratch& s = scratch();
  const int w = width, h = height;
  // Farther than any cell of the grid, so a column without lethal cells never wins.
  const int far = w + h;
  s.column.resize(n);
  int* col = s.column.data();
  for (int x = 0; x < w; ++x) col[x] = lethal[x] ? 0 : far;
  for (int y = 1; y < h; ++y) {
    const std::uint8_t* l = lethal + static_cast<std::size_t>(y) * w;
    const int* up = col + static_cast<std::size_t>(y - 1) * w;
    int* c = col + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const int m = std::min(up[x] + 1, far);
      c[x] = m & -static_cast<int>(l[x] == 0);  // branch-free, so it vectorises
    }
  }
  for (int y = h - 2; y >= 0; --y) {
    const int* down = col + static_cast<std::size_t>(y + 1) * w;
    int* c = col + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) c[x] = std::min(c[x], down[x] + 1);
  }
  // Columns without a lethal cell (far in every row) never hold the minimum, so the
  // envelope is built from the others only: a rolling window's obstacles lie within
  // obstacle_range of its centre, and half its columns are empty.
  s.live.clear();
  for (int x = 0; x < w; ++x)
    if (col[x] < far) s.live.push_back(x);
  const int* live = s.live.data();
  const int lives = static_cast<int>(s.live.size());
  s.f.resize(w);
  s.g.resize(w);
  s.v.resize(w);
  s.num.resize(w);
  s.den.resize(w);
  int* f = s.f.data();
  std::int64_t* g = s.g.data();
  int* v = s.v.data();
  std::int64_t* num = s.num.data();
  std::int64_t* den = s.den.data();
  const float scale = static_cast<float>(resolution);
  for (int y = 0; y < h; ++y) {
    const int* c = col + static_cast<std::size_t>(y) * w;
    for (int i = 0; i < lives; ++i) {
      const int x = live[i];
      f[x] = c[x] * c[x];
      g[x] = f[x] + static_cast<std::int64_t>(x) * x;
    }
    // Parabola q overtakes parabola p at ((f[q] + q^2) - (f[p] + p^2)) / (2 (q - p)); the
    // first parabola holds from -infinity (den 0 marks it).
    int k = 0;
    v[0] = live[0];
    den[0] = 0;
    for (int i = 1; i < lives; ++i) {
      const int q = live[i];
      std::int64_t nq, dq;
      for (;;) {
        const int p = v[k];
        nq = g[q] - g[p];
        dq = 2 * static_cast<std::int64_t>(q - p);
        if (den[k] == 0 || nq * den[k] > num[k] * dq) break;
        --k;
      }
      ++k;
      v[k] = q;
      num[k] = nq;
      den[k] = dq;
    }
    // Parabola k holds for the columns up to floor(num / den) of its successor, as
    // Felzenszwalb's scan assigns them, so each stretch is filled by a plain loop.
    const int last = k;
    float* o = out + static_cast<std::size_t>(y) * w;
    int q = 0;
    for (k = 0; k <= last && q < w; ++k) {
      int end = w - 1;
      if (k < last) {
        const std::int64_t n1 = num[k + 1], d1 = den[k + 1];
        const std::int64_t fl = n1 >= 0 ? n1 / d1 : -((-n1 + d1 - 1) / d1);
        end = static_cast<int>(std::min<std::int64_t>(fl, w - 1));
      }
      const int p = v[k], fp = f[p];
      for (; q <= end; ++q) o[q] = std::sqrt(static_cast<float>((q - p) * (q - p) + fp)) * scale;
    }
  }
}

std::vector<float> distanceField(const std::vector<std::uint8_t>& lethal, int width, int height,
                                 double resolution) {
  if (lethal.size() != static_cast<std::size_t>(width) * height) {
    throw Error("distance field: grid size does not match width*height");
  }
  std::vector<float> out(lethal.size());
  computeDistanceField(lethal.data(), width, height, resolution, out.data());
  return out;
}

}  // namespace appld
