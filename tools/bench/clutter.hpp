// The benchmarks' cluttered scene: 20 m x 20 m at 0.05 m with 0.15 m posts every ~1.2 m
// (jittered, seeded), leaving a clear start around (10, 10).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "appld/world.hpp"

namespace bench {

inline appld::World clutter() {
  const int n = 400;
  std::vector<std::uint8_t> cells(n * n, 0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.35, 0.35);
  for (double px = 1.0; px < 20.0; px += 1.2) {
    for (double py = 1.0; py < 20.0; py += 1.2) {
      const double cx = px + jitter(rng), cy = py + jitter(rng);
      if (std::hypot(cx - 10.0, cy - 10.0) < 0.9) continue;
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          if (std::hypot((x + 0.5) * 0.05 - cx, (y + 0.5) * 0.05 - cy) < 0.15) cells[y * n + x] = 1;
    }
  }
  return appld::World(cells, n, n, 0.05, {0.0, 0.0});
}

}  // namespace bench
