// Footprint legality and cost along a rollout, as base_local_planner's CostmapModel:
// at every step the polygon's outline is rasterised (Bresenham, closed); touching a
// lethal cell or leaving the map is illegal, and the rollout's occ_cost is the highest
// inflation cost met on any outline or centre cell. Inflation cost falls monotonically
// with the distance to the nearest lethal cell, so that highest cost is the cost at
// the smallest distance met, and the critic only tracks that distance. This makes
// most outline walks unnecessary without changing the answer: a step whose centre is
// so far from obstacles that no outline cell can come nearer than the smallest
// distance already met (the field is 1-Lipschitz), or than the inflation cutoff, is
// skipped, and so is any edge whose end points bound it the same way.
//
// The search (rollout_screen.hpp) asks two cheaper questions: only whether a pose is
// legal, and the smallest outline distance at one pose. Legality needs no minimum: an
// edge is clear when its end points' distances add up to more than its Manhattan
// extent (a lethal cell between them would be nearer to one of them), else its cells
// are read (a footprint edge is a few cells long), so most edges cost no lookup at all.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/dwa/cell_locator.hpp"
#include "appld/footprint.hpp"
#include "appld/inflation.hpp"

namespace appld::dwa {

// What the critic carries along one rollout (one per rollout, never shared).
struct RolloutObstacleState {
  float min_dist = std::numeric_limits<float>::infinity();
};

class APPLD_API ObstacleCritic {
 public:
  ObstacleCritic(const Footprint& footprint, const InflationModel& inflation);

  class OutlineMemo;

  // Adds the footprint at `pose` (cos_theta, sin_theta of its heading, which the
  // caller has already) to the rollout; false when the pose is illegal. On success
  // `cell` is the index of the centre's cell. With `memo` (one of this map's), outline
  // distances come from its distance table when it holds their vertex cells; the cost
  // is the same (see OutlineMemo).
  bool visit(const Costmap& costmap, const Pose2D& pose, double cos_theta, double sin_theta,
             RolloutObstacleState& state, std::size_t& cell,
             const OutlineMemo* memo = nullptr) const;
  // The rollout's occ_cost so far.
  double cost(const RolloutObstacleState& state) const { return inflation_.cost(state.min_dist); }

  // Where legal() needs no outline: a centre cell farther than `reach` from obstacles
  // and within [lo, hi_x] x [lo, hi_y] (a cell more than reach from the map's edges).
  struct ClearZone {
    double reach;
    int lo, hi_x, hi_y;
    double inv_resolution;  // 1 / resolution, for CellLocator
  };
  ClearZone clearZone(const Costmap& costmap) const;

  // The vertex cells of the last outline legal() found clear on one map. An edge
  // between the same two cells is the same line of cells, so it is clear again; steps a
  // few centimetres apart mostly keep some of their vertex cells.
  struct ClearOutline {
    static constexpr std::size_t kMaxVertices = 32;
    int cells[2 * kMaxVertices];
    std::size_t count = 0;
  };

  // Outline legality by vertex cells, for one map while this object lives (on one
  // thread). Whether an outline is clear depends on its vertex cells alone (its edges
  // are the lines of cells between them), and the rollouts of one cycle fan out from one
  // pose: neighbouring samples meet the same vertex cells for many steps. A
  // direct-mapped table of a thread's own (one slot per hash, the newest kept): a hit
  // gives the answer and a distance of an outline cell, for `probed`. Only footprints of
  // at most four vertices on maps of at most 65536 cells (CellLocator::smallIndices) are
  // memoised. A second, smaller table holds outlines' smallest distances, exact (no
  // cutoff), for visit: the few rollouts a cycle scores in full are its best, which run
  // close together. visit's cost stays the same: outlineDistance's answer differs from
  // the exact one only past the inflation cutoff, where every distance costs 0, and
  // both keep the rollout's smallest distance exact wherever it is within the cutoff.
  class APPLD_API OutlineMemo {
   public:
    // What earlier memos on this thread stored counts only when they were made for the
    // same map (the very same field: a copy of it) and footprint; else a fresh epoch.
    OutlineMemo(const Costmap& map, const ObstacleCritic& critic);
    // The slot for `key`; holds the answer when its key and epoch match.
    struct Slot {
      std::uint64_t key;
      std::uint32_t epoch;
      float probed;  // < 0: not clear
    };
    static constexpr int kBits = 14;
    Slot& slot(std::uint64_t key) const {
      return slots_[(key * 0x9E3779B97F4A7C15ull) >> (64 - kBits)];
    }
    // The same for the distance table: `probed` is the outline's smallest distance.
    static constexpr int kDistanceBits = 12;
    Slot& distanceSlot(std::uint64_t key) const {
      return distances_[(key * 0x9E3779B97F4A7C15ull) >> (64 - kDistanceBits)];
    }
    std::uint32_t epoch() const { return epoch_; }
    // Whether this map's cell indices fit a key's 16 bits.
    bool enabled() const { return enabled_; }
    // A locator of the map, for visit.
    const CellLocator& locator() const { return locate_; }

   private:
    std::uint32_t epoch_;
    Slot* slots_;
    Slot* distances_;
    bool enabled_;
    CellLocator locate_;
  };

  // Whether the footprint at `pose`, whose centre lies in cell (cx, cy) at distance
  // d_center > 0, is legal (what visit decides). `probed` is lowered to every distance
  // read on the outline, so it stays >= the outline's smallest distance.
  // `locate` is a CellLocator of `costmap` (the caller's, built once for many poses).
  bool legal(const Costmap& costmap, const ClearZone& zone, const CellLocator& locate,
             const Pose2D& pose, double cos_theta, double sin_theta, int cx, int cy, float d_center,
             float& probed, ClearOutline& last_clear, const OutlineMemo* memo = nullptr) const {
    if (d_center > zone.reach && cx >= zone.lo && cy >= zone.lo && cx <= zone.hi_x &&
        cy <= zone.hi_y) {
      return true;
    }
    if (quad_ && memo != nullptr && memo->enabled()) {
      // The common case inline: a rectangle-like footprint whose outline was met before.
      int v[8];
      std::uint64_t key;  // memoKey(costmap, v, 4)
      if (locate.fourCells(pose.x, pose.y, cos_theta, sin_theta, quad_x_, quad_y_, v, &key)) {
        if (sameCells(last_clear, v, 4)) return true;
        OutlineMemo::Slot& slot = memo->slot(key);
        if (slot.epoch == memo->epoch() && slot.key == key) {
          if (slot.probed < 0.0f) return false;
          probed = std::min(probed, slot.probed);
          rememberCells(last_clear, v, 4);
          return true;
        }
        return outlineMiss(costmap, zone, v, 4, probed, last_clear, memo, &slot, key);
      }
    }
    return outlineClear(costmap, zone, locate, pose, cos_theta, sin_theta, probed, last_clear,
                        memo);
  }

  // min(bound, smallest distance on the outline), or -1 when a vertex leaves the map;
  // past the inflation cutoff it may return any distance that is also past it.
  float outlineDistance(const Costmap& costmap, const Pose2D& pose, double c, double s,
                        float bound) const;
  // The same for the outline with vertex cells `v` (on the map), with `cutoff` in place
  // of the inflation's (infinity: the exact smallest distance).
  float cellsDistance(const Costmap& costmap, const int* v, std::size_t n, float bound,
                      float cutoff) const;

  // The single-pose form: -1 when illegal, else max(outline cost, centre cell cost).
  double footprintCost(const Costmap& costmap, const Pose2D& pose) const;

  void setInflation(const InflationModel& inflation) { inflation_ = inflation; }
  const InflationModel& inflation() const { return inflation_; }

 private:
  // How far from its centre cell's centre an outline cell can lie.
  double reach(double resolution) const {
    return footprint_.circumscribedRadius() + 1.5 * M_SQRT2 * resolution;
  }
  // Whether every vertex lies in the map and no outline cell is lethal.
  bool outlineClear(const Costmap& costmap, const ClearZone& zone, const CellLocator& locate,
                    const Pose2D& pose, double c, double s, float& probed, ClearOutline& last_clear,
                    const OutlineMemo* memo) const;
  // The memo's key of n <= 4 vertex cells (v as x0, y0, x1, y1, ...; on a memoised map).
  static std::uint64_t memoKey(const Costmap& costmap, const int* v, std::size_t n) {
    std::uint64_t key = 0;
    for (std::size_t i = 0; i < n; ++i)
      key |= static_cast<std::uint64_t>(costmap.index(v[2 * i], v[2 * i + 1])) << (16 * i);
    return key;
  }
  // Whether `v` are the last clear outline's vertex cells, and remembering them as such.
  // Four vertices as one fixed-size comparison or copy: with a run-time count the compiler
  // emits a string instruction whose start-up costs more than the copy.
  static bool sameCells(const ClearOutline& last_clear, const int* v, std::size_t n) {
    if (last_clear.count != n) return false;
    if (n == 4) return std::memcmp(last_clear.cells, v, 8 * sizeof(int)) == 0;
    return std::equal(v, v + 2 * n, last_clear.cells);
  }
  static void rememberCells(ClearOutline& last_clear, const int* v, std::size_t n) {
    if (n == 4) {
      std::memcpy(last_clear.cells, v, 8 * sizeof(int));
    } else {
      std::copy(v, v + 2 * n, last_clear.cells);
    }
    last_clear.count = n;
  }
  // outlineClear for vertex cells `v` (on the map) that neither the last clear outline
  // nor the memo knows; stores the answer in `slot` (under `key`) when given.
  bool outlineMiss(const Costmap& costmap, const ClearZone& zone, const int* v, std::size_t n,
                   float& probed, ClearOutline& last_clear, const OutlineMemo* memo,
                   OutlineMemo::Slot* slot, std::uint64_t key) const;
  // outlineClear past the vertex cells `v` (on the map) and their distances `vd`.
  bool edgesClear(const Costmap& costmap, const ClearZone& zone, const int* v, const float* vd,
                  std::size_t n, float& probed, ClearOutline& last_clear) const;

  Footprint footprint_;
  InflationModel inflation_;
  // The first four vertices, for CellLocator::fourCells; quad_: there are exactly four.
  double quad_x_[4] = {0, 0, 0, 0}, quad_y_[4] = {0, 0, 0, 0};
  bool quad_ = false;
};

}  // namespace appld::dwa
