// Emulated onboard compute: turns the work a planning cycle reports into the seconds
// it would take on the robot's computer, deterministically. A real planner that
// samples densely misses its rate and its commands arrive late or not at all; the
// paper's tuning sees exactly that, so the replay and the simulator price every cycle
// with this model instead of wall-clock time.
//
// Calibration (documented constants, not measurements of any machine): a fixed 2 ms
// per cycle (costmap update, transforms, publishing), 10 us per rollout set up,
// 0.5 us per simulation step and 1.0 us per footprint check (DWA checks one per step),
// 0.1 ms per band iteration and 20 us per bubble (e-band). The Jackal defaults
// (6 x 20 samples, ~5000-9000 steps) then take 10-18 ms of the 50 ms period, and
// 20 x 60 samples at 2 m/s (~100 000 steps) about 170 ms, well over it.
#pragma once

#include <cstdint>

#include "appld/types.hpp"

namespace appld {

struct ComputeModel {
  double base = 2.0e-3;
  double per_rollout = 10.0e-6;
  double per_step = 0.5e-6;
  double per_footprint_check = 1.0e-6;
  double per_band_iteration = 0.1e-3;
  double per_bubble = 20.0e-6;
  // Relative standard deviation of the seeded jitter on each cycle (0: none).
  double jitter = 0.0;

  double seconds(const PlannerWork& w) const {
    return base + per_rollout * static_cast<double>(w.rollouts) +
           per_step * static_cast<double>(w.steps) +
           per_footprint_check * static_cast<double>(w.footprint_checks) +
           per_band_iteration * static_cast<double>(w.band_iterations) +
           per_bubble * static_cast<double>(w.bubbles);
  }
};

// The controller's clock runs 1 ms behind the sensors' so that no cycle starts at
// exactly a sensor time, where rounding would decide which frame it sees. Replay and
// the closed loop use the same phase, so a replayed run sees the same frames.
constexpr double kControllerPhase = 1e-3;

// The controller's timing: cycle k starts at s_k with the newest sensor frame at or
// before s_k, publishes at s_k + c_k, and the next cycle starts at
// max(s_k + 1/f, s_k + c_k). Jitter multiplies c_k by (1 + jitter * N(0, 1)), at least 0.05,
// to stay positive, from its own seeded generator.
class APPLD_API ControllerSchedule {
 public:
  ControllerSchedule(double start, double frequency, const ComputeModel& model, std::uint64_t seed);

  double cycleStart() const { return start_; }
  // Prices the current cycle's work, returns its publish time and advances.
  double finishCycle(const PlannerWork& work);

 private:
  double start_;
  double period_;
  ComputeModel model_;
  std::uint64_t rng_state_;
};

}  // namespace appld
