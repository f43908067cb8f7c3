// The elastic band and the operations eband_local_planner's EBandPlanner performs on
// it. A bubble is a pose (centre and heading) with an expansion, the free radius around
// its centre. Distances and overlaps are planar: dist < eband_min_relative_overlap *
// (e1 + e2). The heading enters only the force step, through eband's bubble difference
// (dx, dy, dtheta * r_c), r_c the footprint's circumscribed radius: the internal force
// is the gain times the sum of the differences to both neighbours, each divided by its
// planar distance, so it has a torque that pulls a bubble's heading toward its
// neighbours'; the tangential part is removed by projecting on the 3-D difference of the
// two neighbours (so a heading change between them tilts the direction removed); a move
// turns the heading by expansion / r_c times the torque; the zero-crossing and overshoot
// tests of the step include the torque. The external force is the gain times the
// finite-difference gradient of the expansion across the bubble (sampled at +-expansion
// in x and y); its torque is always zero, as in eband, where the two rotated samples both
// land on the same cell (a PoseToPose2D slip; and expansions ignore heading anyway), so
// those two lookups are not made here. Refinement removes bubbles made redundant by
// overlapping neighbours and fills gaps with midpoints (the heading halfway round),
// failing when a midpoint's expansion is at most eband_tiny_bubble_expansion; it changes
// the band only when it succeeds. The robot joins at the front and new path points at
// the back with their real expansions (pruning the bubbles the robot has passed). The
// optimisation sweeps the inner bubbles forward then backward, moves each by its
// expansion times the force, replaces a move that reverses a significant force by
// eband's recursive step halving toward the equilibrium, and discards a move that would
// leave the bubble in collision or disconnected. eband's overshoot test measures the old
// force as sqrt(fx^2 + fx^2 + tz^2), fy never read; that is the default, and
// EbandFixedConfig::true_overshoot_norm uses the true norm. Differences from eband: the
// gap-filling checks in a move are done without copying the band (and give up after 32
// levels of halving); the tangential projection is skipped when both neighbours are the
// same pose (eband divides by zero there); the band size is capped
// (EbandFixedConfig::max_bubbles). The optimiser is constructed per cycle around that
// cycle's costmap; it keeps no state of its own besides work counters.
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
  double theta = 0.0;  // heading, radians in (-pi, pi]
};

// A generalised force on a bubble: eband's wrench reduced to the plane (fx, fy and the
// torque about z, in the units of the bubble difference, i.e. scaled by r_c).
struct BandForce {
  double x = 0.0;
  double y = 0.0;
  double torque = 0.0;
};

struct BandWork {
  std::int64_t passes = 0;          // optimisation passes (num_iterations per optimize)
  std::int64_t bubble_updates = 0;  // force evaluations that tried to move a bubble
  std::int64_t equilibrium_steps = 0;
};

class APPLD_API BandOptimizer {
 public:
  // `circumscribed_radius` is the footprint's (getCircumscribedRadius: the farthest
  // vertex); it converts headings to lengths in the bubble difference.
  BandOptimizer(const EbandFixedConfig& config, const BubbleSizer& sizer, const Costmap& map,
                double internal_force_gain, double external_force_gain,
                double circumscribed_radius);

  bool overlap(const Bubble& a, const Bubble& b) const;

  // Removes redundant bubbles and fills gaps between the first and last bubble; on
  // failure `band` is left as it was.
  bool refine(std::vector<Bubble>& band);
  // Inserts bubbles between the adjacent band[s] and band[e] until all neighbours
  // overlap; `e` becomes the end bubble's new index.
  bool fillGap(std::vector<Bubble>& band, std::size_t s, std::size_t& e);
  // eband's optimizeBand: resize every bubble (fails at the first one in collision,
  // which keeps its old expansion), refine, then num_iterations passes of force moves
  // each followed by a refinement. On failure `band` holds the band as far as it got
  // through resizing and the first refinement, not the partly optimised one.
  bool optimize(std::vector<Bubble>& band);
  // One pass of force moves over the inner bubbles (forward, then backward).
  void modify(std::vector<Bubble>& band);

  // eband's calcBubbleDifference from a to b: (dx, dy, normalised dtheta * r_c).
  BandForce difference(const Bubble& a, const Bubble& b) const;
  // Internal + external force on a bubble standing in for band[i], tangential part removed.
  BandForce forceAt(const std::vector<Bubble>& band, std::size_t i, const Bubble& bubble) const;
  BandForce internalForce(const std::vector<Bubble>& band, std::size_t i,
                          const Bubble& bubble) const;
  BandForce externalForce(const Bubble& bubble) const;
  // The norm the overshoot test compares against (see true_overshoot_norm).
  double oldForceNorm(const BandForce& f) const;
  // Whether a move whose force turned from `before` to `after` jumped over the
  // equilibrium with a still significant force.
  bool overshoots(const BandForce& before, const BandForce& after) const;

  // The robot bubble joins at the front (as eband's addFrames): the band is cut at the
  // farthest bubble the robot overlaps, else the gap is filled.
  bool connectFront(std::vector<Bubble>& band, const Bubble& robot);
  // New path bubbles join at the back after the first bubble the first of them
  // overlaps, else after the last bubble with the gap filled.
  bool appendBack(std::vector<Bubble>& band, const std::vector<Bubble>& bubbles);

  double expansion(Point2 p) const { return sizer_.expansion(map_, p); }
  const BandWork& work() const { return work_; }
  // Why the last failing call failed (a static string).
  const char* failure() const { return failure_; }

 private:
  bool removeAndFill(std::vector<Bubble>& band, std::size_t s, std::size_t& e);
  bool canFill(const Bubble& a, const Bubble& b, int depth) const;
  void applyForce(std::vector<Bubble>& band, std::size_t i, const BandForce& force);
  bool approachEquilibrium(const std::vector<Bubble>& band, std::size_t i, Bubble& current,
                           const BandForce& current_force, const Pose2D& step, int depth);
  Bubble interpolate(const Bubble& a, const Bubble& b) const;
  Bubble displaced(const Bubble& b, const Pose2D& step) const;

  const EbandFixedConfig& config_;
  const BubbleSizer& sizer_;
  const Costmap& map_;
  double internal_gain_;
  double external_gain_;
  double circumscribed_radius_;
  BandWork work_;
  const char* failure_ = "";
  std::vector<Bubble> scratch_;
  std::vector<Bubble> refined_;
};

}  // namespace appld::eband
