#include "appld/compute_model.hpp"

#include <algorithm>
#include <cmath>

namespace appld {

namespace {

// splitmix64: a tiny, well-distributed generator whose state is one integer, so a
// schedule can be copied and replayed exactly.
std::uint64_t nextRandom(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A jittered cycle takes at least this fraction of its priced time: never <= 0.
constexpr double kMinJitterFactor = 0.05;

// Box-Muller on two uniforms in (0, 1) made of 53 random bits each (never 0: log is finite).
double standardNormal(std::uint64_t& state) {
  const double u1 = (static_cast<double>(nextRandom(state) >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = (static_cast<double>(nextRandom(state) >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace

ControllerSchedule::ControllerSchedule(double start, double frequency, const ComputeModel& model,
                                       std::uint64_t seed)
    : start_(start), period_(1.0 / frequency), model_(model), rng_state_(seed) {
  if (!(frequency > 0.0) || !std::isfinite(frequency))
    throw Error("controller frequency must be positive");
  if (!std::isfinite(start)) throw Error("schedule start time is not finite");
}

double ControllerSchedule::finishCycle(const PlannerWork& work) {
  double c = model_.seconds(work);
  if (model_.jitter > 0.0)
    c *= std::max(kMinJitterFactor, 1.0 + model_.jitter * standardNormal(rng_state_));
  const double publish = start_ + c;
  start_ = std::max(start_ + period_, publish);
  return publish;
}

}  // namespace appld
