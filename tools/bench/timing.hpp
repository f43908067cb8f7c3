// What the C++ benchmarks share: mean wall time per call, after one warm-up call.
#pragma once

#include <chrono>

namespace bench {

template <typename F>
double microsPerCall(F&& f, int reps) {
  using Clock = std::chrono::steady_clock;
  f();  // warm-up
  const auto t0 = Clock::now();
  for (int i = 0; i < reps; ++i) f();
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / reps;
}

}  // namespace bench
