// The elastic band and the operations eband_local_planner's EBandPlanner performs on
// it: bubbles (a centre and an expansion, the free radius around it), the overlap test
// dist < eband_min_relative_overlap * (e1 + e2), refinement (recursively remove bubbles
// made redundant by overlapping neighbours and fill gaps by inserting midpoints, which
// fails when a midpoint's expansion is at most eband_tiny_bubble_expansion), connecting
// the robot at the front (pruning the bubbles it has passed) and new path points at the
// back, and the optimisation: each pass sweeps the inner bubbles forward then backward,
// moving each by its expansion times the sum of the internal contraction force (gain
// times the unit vectors to both neighbours) and the external force (gain times the
// finite-difference gradient of the expansion across the bubble, sampled at +-expansion
// in x and y), with the tangential component removed; a move that reverses a
// significant force is replaced by eband's recursive step halving toward the
// equilibrium, and a move that would leave the bubble in collision or disconnected is
// discarded. Differences from eband: bubbles have no orientation (in eband it never
// affects expansions, overlaps or the differential-drive controller); the overshoot test
// uses the true force norm (eband's old-force norm reads the x component twice); the
// gap-filling checks in a move are done without copying the band; the band size is
// capped (EbandFixedConfig::max_bubbles). The optimiser is constructed per cycle around
// that cycle's costmap; it keeps no state of its own besides work counters.
#pragma once

#include <cstdint>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/eband/bubble_sizer.hpp"
#include "appld/eband/eband_config.hpp"

namespace appld::eband {

struct Bubble {
  Point2 center;
  double expansion = 0.0;
};

struct BandWork {
  std::int64_t passes = 0;          // optimisation passes (num_iterations per optimize)
  std::int64_t bubble_updates = 0;  // force evaluations that tried to move a bubble
  std::int64_t equilibrium_steps = 0;
};

class APPLD_API BandOptimizer {
 public:
  BandOptimizer(const EbandFixedConfig& config, const BubbleSizer& sizer, const Costmap& map,
                double internal_force_gain, double external_force_gain);

  bool overlap(const Bubble& a, const Bubble& b) const;

  // Removes redundant bubbles and fills gaps between the first and last bubble.
  bool refine(std::vector<Bubble>& band);
  // Inserts bubbles between the adjacent band[s] and band[e] until all neighbours
  // overlap; `e` becomes the end bubble's new index.
  bool fillGap(std::vector<Bubble>& band, std::size_t s, std::size_t& e);
  // eband's optimizeBand: resize every bubble (fails if one is in collision), refine,
  // then num_iterations passes of force moves each followed by a refinement. On failure
  // `band` holds the resized and refined band, not the partly optimised one.
  bool optimize(std::vector<Bubble>& band);
  // One pass of force moves over the inner bubbles (forward, then backward).
  void modify(std::vector<Bubble>& band);

  // Internal + external force on a bubble standing in for band[i], tangential part removed.
  Point2 forceAt(const std::vector<Bubble>& band, std::size_t i, const Bubble& bubble) const;
  Point2 internalForce(const std::vector<Bubble>& band, std::size_t i, Point2 p) const;
  Point2 externalForce(const Bubble& bubble) const;

  // The robot joins at the front with expansion 0 (as eband's addFrames): the band is
  // cut at the farthest bubble the robot lies well inside, else the gap is filled.
  bool connectFront(std::vector<Bubble>& band, Point2 robot);
  // New path points (expansion 0) join at the back after the first bubble they lie
  // well inside of, else after the last bubble with the gap filled.
  bool appendBack(std::vector<Bubble>& band, const std::vector<Point2>& points);

  double expansion(Point2 p) const { return sizer_.expansion(map_, p); }
  const BandWork& work() const { return work_; }
  // Why the last failing call failed (a static string).
  const char* failure() const { return failure_; }

 private:
  bool removeAndFill(std::vector<Bubble>& band, std::size_t s, std::size_t& e);
  bool canFill(const Bubble& a, const Bubble& b, int depth) const;
  void applyForce(std::vector<Bubble>& band, std::size_t i, Point2 force);
  bool approachEquilibrium(const std::vector<Bubble>& band, std::size_t i, Bubble& current,
                           Point2 current_force, Point2 step, int depth);

  const EbandFixedConfig& config_;
  const BubbleSizer& sizer_;
  const Costmap& map_;
  double internal_gain_;
  double external_gain_;
  BandWork work_;
  const char* failure_ = "";
  std::vector<Bubble> scratch_;
};

}  // namespace appld::eband
