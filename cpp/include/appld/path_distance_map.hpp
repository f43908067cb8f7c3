// base_local_planner's MapGrid: for every cell of the local costmap, the 4-connected
// grid distance (in cells) to the nearest cell of the plan, and to the local goal.
// As TrajectoryPlanner::findBestPath builds them each cycle:
//  - the plan is the part TrajectoryPlannerROS hands over (a PlanSpan of the global
//    path), densified by adjustPlanResolution: points are inserted only where two
//    consecutive points are more than one cell apart;
//  - every cell holding a plan point of the plan's first stretch inside the map is a
//    seed (distance 0), whatever its cost; the local goal is that stretch's last point;
//  - the breadth-first search stops at cells whose cost is inscribed or lethal (>= 253
//    under the planner's inflation: MapGridBlocking), except, for the path grid only,
//    the cells under the robot's footprint at the start of the cycle (within_robot).
// Both grids depend on the tuned inflation_radius only through which cells are blocked,
// and there are few distinct blockings, so MapGridCache keeps one pair per blocking and
// plan span for a costmap that many cycles share (replay, the closed loop).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/inflation.hpp"

namespace appld {

// Which cells the search stops at: lethal ones, and those the planner's inflation
// prices at 253. With inflation_radius below the inscribed radius that is only the
// inflated rings, ceil(inflation_radius / resolution) cells deep (costmap_2d inflates
// no farther), so the blocking depends on theta.
class APPLD_API MapGridBlocking {
 public:
  explicit MapGridBlocking(const InflationModel& inflation);

  bool blocked(const Costmap& map, std::size_t i) const {
    return map.distance()[i] <= max_blocked_distance_;
  }
  // Two blockings with the same key block the same cells of any costmap at this
  // resolution: the largest squared cell distance that costs 253.
  int key() const { return static_cast<int>(max_squared_cells_); }
  // Cells at this distance or nearer are blocked.
  float maxBlockedDistance() const { return max_blocked_distance_; }

 private:
  double max_squared_cells_;
  // InflationModel reads a distance d as the squared cell distance
  // floor((d / resolution)^2 + 0.5), which never falls as d grows: the blocked floats are
  // exactly those up to the largest one that rounds to at most max_squared_cells_, and
  // one float comparison replaces the per-cell rounding.
  float max_blocked_distance_;
};

// The points [first, last] of a global path that TrajectoryPlannerROS keeps for a cycle.
struct PlanSpan {
  std::size_t first = 0;
  std::size_t last = 0;
  bool operator==(const PlanSpan& o) const { return first == o.first && last == o.last; }
};

// MapGrid::adjustPlanResolution on the span's points.
APPLD_API std::vector<Point2> adjustPlanResolution(const std::vector<Point2>& path, PlanSpan span,
                                                   double resolution);

class GridSearch;

// A grid's distances, in cells, one per map cell; kUnreachable: blocked or never reached.
// A lazy grid (startMapGrids, startPathGrid) runs its breadth-first search only as far as
// its reads need, so it must be read through at() and stay on one thread; `dist` then
// holds only the distances found so far.
struct APPLD_API DistanceGrid {
  static constexpr std::uint16_t kUnreachable = 0xFFFF;
  // Mutable: a lazy grid's reads fill it in (the distances themselves never change).
  mutable std::vector<std::uint16_t> dist;
  bool seeded = false;  // false: no plan point lies inside the map
  int goal_cell = -1;   // the goal grid's seed
  std::shared_ptr<GridSearch> search;  // set while the grid is lazy

  std::uint16_t at(std::size_t i) const {
    const std::uint16_t v = dist[i];
    return v != kUnreachable || !search ? v : resolve(i);
  }

 private:
  std::uint16_t resolve(std::size_t i) const;
};

// The path grid: BFS from every plan cell. `within_robot`, when given, holds one flag
// per cell; flagged cells are never blocked.
APPLD_API void computePathGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                               const MapGridBlocking& blocking,
                               const std::vector<std::uint8_t>* within_robot, DistanceGrid& out);
// The path grid computePathGrid gives with `within_robot` (one flag per cell), from
// `base`, the one it gives without: the flagged cells that block are opened and only the
// distances that fall are updated, in increasing order (the result is the same grid).
APPLD_API void openPathGrid(const Costmap& map, const MapGridBlocking& blocking,
                            const std::vector<std::uint8_t>& within_robot,
                            const std::vector<std::size_t>& opened, const DistanceGrid& base,
                            DistanceGrid& out);
// The goal grid: BFS from the local goal's cell.
APPLD_API void computeGoalGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                               const MapGridBlocking& blocking, DistanceGrid& out);

struct MapGrids {
  DistanceGrid path;
  DistanceGrid goal;
};

// Both grids at once: the blocked cells are found once for the two searches.
APPLD_API void computeMapGrids(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                               const MapGridBlocking& blocking, MapGrids& out);
// The same grids as lazy searches (see DistanceGrid): the deployment loop reads only the
// cells near the robot, a small part of the map. `within_robot` as in computePathGrid.
APPLD_API void startMapGrids(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                             const MapGridBlocking& blocking, MapGrids& out);
APPLD_API void startPathGrid(const Costmap& map, const std::vector<Point2>& adjusted_plan,
                             const MapGridBlocking& blocking,
                             const std::vector<std::uint8_t>* within_robot, DistanceGrid& out);

// One costmap's grids, computed on first request and kept; safe to share between
// threads. A hit reads a list that only ever grows at its head, without a lock (every
// cycle of every evaluation asks); a miss computes under the cache's lock. The grids are
// kept compactly (a distance per row and one byte per cell above it, two bytes in the
// rare row that spans 255 or more) and unpacked into the asking thread's own buffer.
// A lazy cache (for one thread: a deployment loop's frame) keeps lazy grids instead.
class APPLD_API MapGridCache {
 public:
  MapGridCache() = default;
  explicit MapGridCache(bool lazy) : lazy_(lazy) {}
  MapGridCache(const MapGridCache&) = delete;
  MapGridCache& operator=(const MapGridCache&) = delete;
  ~MapGridCache();
  // `map` and `path` must be the ones every get() passes. The grids stay valid until this
  // thread's next get() on any cache.
  const MapGrids& get(const Costmap& map, const std::vector<Point2>& path,
                      const MapGridBlocking& blocking, PlanSpan span) const;
  std::size_t memoryBytes() const;
  bool lazy() const { return lazy_; }

  struct PackedGrid {
    int width = 0;
    std::vector<std::uint16_t> row_base;  // kUnreachable: the row is stored wide
    std::vector<std::uint8_t> offset;     // kFar: unreachable
    std::vector<std::uint16_t> wide;      // the wide rows, in order
    bool seeded = false;
    int goal_cell = -1;
    static constexpr std::uint8_t kFar = 0xFF;
  };

 private:
  struct Entry {
    int key;
    PlanSpan span;
    std::uint64_t id;  // unique over the process: which entry a thread's buffer holds
    PackedGrid path, goal;
    MapGrids lazy;  // a lazy cache's grids
    const Entry* next;
  };
  const Entry* find(int key, PlanSpan span) const;

  bool lazy_ = false;
  mutable std::mutex mutex_;
  mutable std::atomic<const Entry*> head_{nullptr};
};

}  // namespace appld
