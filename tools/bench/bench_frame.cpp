// The per-frame work of a deployment cycle, stage by stage, in bench_dwa's cluttered
// scene: rolling costmap update from a 720-beam scan, snapshot (grid copy + distance
// field), the distance field alone, and the path + goal MapGrid searches. Each stage runs
// against the implementation the library had before it was optimised (kept here, and
// OpenCV's transform for the field), checks that both give identical results, and
// prints microseconds per call and the old/new ratio.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "appld/distance_field.hpp"
#include "appld/path_distance_map.hpp"
#include "appld/ray_caster.hpp"
#include "appld/rolling_costmap.hpp"
#include "clutter.hpp"
#include "reference_distance_field.hpp"
#include "timing.hpp"

namespace {

// The rolling window's update as it was: a fresh grid per move, a bounds test per ray cell,
// each beam's angle evaluated twice.
class ReferenceRolling {
 public:
  ReferenceRolling() : lethal_(200 * 200, 0) {}
  const std::vector<std::uint8_t>& lethal() const { return lethal_; }

  void update(const appld::LaserScan& scan, const appld::Pose2D& pose) {
    const long ncx = static_cast<long>(std::floor(pose.x / kRes)) - kCells / 2;
    const long ncy = static_cast<long>(std::floor(pose.y / kRes)) - kCells / 2;
    if (!placed_ || ncx != ocx_ || ncy != ocy_) {
      if (placed_) {
        std::vector<std::uint8_t> moved(lethal_.size(), 0);
        const long sx = ncx - ocx_, sy = ncy - ocy_;
        for (int y = 0; y < kCells; ++y) {
          const long oy = y + sy;
          if (oy < 0 || oy >= kCells) continue;
          for (int x = 0; x < kCells; ++x) {
            const long ox = x + sx;
            if (ox < 0 || ox >= kCells) continue;
            moved[y * kCells + x] = lethal_[oy * kCells + ox];
          }
        }
        lethal_.swap(moved);
      }
      ocx_ = ncx;
      ocy_ = ncy;
      placed_ = true;
    }
    const double ox = static_cast<double>(ocx_) * kRes, oy = static_cast<double>(ocy_) * kRes;
    const std::size_t n = scan.ranges.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double r = scan.ranges[i];
      double reach;
      if (std::isinf(r) && r > 0) {
        reach = kRaytrace;
      } else if (scan.isReturn(r)) {
        reach = std::min(r, kRaytrace);
      } else {
        continue;
      }
      const double a = pose.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      clearRay(pose.x, pose.y, pose.x + reach * std::cos(a), pose.y + reach * std::sin(a), ox, oy);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double r = scan.ranges[i];
      if (!scan.isReturn(r) || r > kObstacle) continue;
      const double a = pose.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      const int cx = static_cast<int>(std::floor((pose.x + r * std::cos(a) - ox) / kRes));
      const int cy = static_cast<int>(std::floor((pose.y + r * std::sin(a) - oy) / kRes));
      if (cx < 0 || cy < 0 || cx >= kCells || cy >= kCells) continue;
      lethal_[cy * kCells + cx] = 1;
    }
  }

 private:
  static constexpr int kCells = 200;
  static constexpr double kRes = 0.05, kRaytrace = 3.0, kObstacle = 2.5;

  void clearRay(double x0, double y0, double x1, double y1, double ox, double oy) {
    int cx = static_cast<int>(std::floor((x0 - ox) / kRes));
    int cy = static_cast<int>(std::floor((y0 - oy) / kRes));
    const int ex = static_cast<int>(std::floor((x1 - ox) / kRes));
    const int ey = static_cast<int>(std::floor((y1 - oy) / kRes));
    int dx = std::abs(ex - cx), dy = -std::abs(ey - cy);
    const int sx = cx < ex ? 1 : -1, sy = cy < ey ? 1 : -1;
    int err = dx + dy;
    while (!(cx == ex && cy == ey)) {
      if (cx < 0 || cy < 0 || cx >= kCells || cy >= kCells) return;
      lethal_[cy * kCells + cx] = 0;
      const int e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        cx += sx;
      }
      if (e2 <= dx) {
        err += dx;
        cy += sy;
      }
    }
  }

  std::vector<std::uint8_t> lethal_;
  long ocx_ = 0, ocy_ = 0;
  bool placed_ = false;
};

// The MapGrid searches as they were: a queue of cell indices, bounds by division, the
// blocking's rounding per neighbour.
void referenceBfs(const appld::Costmap& map, double max_squared_cells, std::vector<int>& queue,
                  std::vector<std::uint16_t>& dist) {
  const int w = map.width(), h = map.height();
  const double inv_res = 1.0 / map.resolution();
  auto blocked = [&](std::size_t i) {
    const double d = map.distance()[i];
    if (d <= 0.0) return true;
    const double cells = d * inv_res;
    return std::floor(cells * cells + 0.5) <= max_squared_cells;
  };
  std::size_t head = 0;
  while (head < queue.size()) {
    const int i = queue[head++];
    const int x = i % w, y = i / w;
    const auto nd = static_cast<std::uint16_t>(dist[i] + 1);
    const int nb[4] = {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1, y > 0 ? i - w : -1,
                       y + 1 < h ? i + w : -1};
    for (int j : nb) {
      if (j < 0 || dist[j] != appld::DistanceGrid::kUnreachable) continue;
      if (blocked(static_cast<std::size_t>(j))) continue;
      dist[j] = nd;
      queue.push_back(j);
    }
  }
}

void referenceGrids(const appld::Costmap& map, const std::vector<appld::Point2>& plan,
                    double max_squared_cells, appld::MapGrids& out) {
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  std::vector<int> cells;
  for (const appld::Point2& p : plan) {
    int cx, cy;
    if (map.worldToCell(p.x, p.y, cx, cy))
      cells.push_back(static_cast<int>(map.index(cx, cy)));
    else if (!cells.empty())
      break;
  }
  out.path.dist.assign(n, appld::DistanceGrid::kUnreachable);
  out.goal.dist.assign(n, appld::DistanceGrid::kUnreachable);
  std::vector<int> queue;
  for (int i : cells) {
    if (out.path.dist[i] == 0) continue;
    out.path.dist[i] = 0;
    queue.push_back(i);
  }
  referenceBfs(map, max_squared_cells, queue, out.path.dist);
  queue.assign(1, cells.back());
  out.goal.dist[cells.back()] = 0;
  referenceBfs(map, max_squared_cells, queue, out.goal.dist);
}

using bench::microsPerCall;

void row(const char* stage, double old_us, double new_us, bool same) {
  std::printf("%-34s old %8.1f us   new %8.1f us   %5.2fx   %s\n", stage, old_us, new_us,
              old_us / new_us, same ? "identical" : "DIFFERENT");
}

}  // namespace

int main() {
  const appld::World world = bench::clutter();
  const appld::Pose2D pose{10.0, 10.0, 0.3};
  // One cell and a bit over: every other update rolls the window.
  const appld::Pose2D moved{10.07, 10.06, 0.3};
  const appld::LaserScan scan = appld::castScan(world, pose, appld::LidarConfig(), 1);
  const appld::LaserScan scan_moved = appld::castScan(world, moved, appld::LidarConfig(), 2);
  const std::vector<appld::Point2> path = {{10.0, 10.0}, {16.0, 12.0}};
  const int reps = 400;

  appld::RollingCostmap rolling;
  ReferenceRolling reference;
  bool flip = false;
  const double roll_new = microsPerCall(
      [&] {
        flip = !flip;
        rolling.update(flip ? scan_moved : scan, flip ? moved : pose);
      },
      reps);
  flip = false;
  const double roll_old = microsPerCall(
      [&] {
        flip = !flip;
        reference.update(flip ? scan_moved : scan, flip ? moved : pose);
      },
      reps);
  rolling.update(scan, pose);
  reference.update(scan, pose);
  row("rolling update (moving)", roll_old, roll_new, rolling.lethal() == reference.lethal());
  const double still_new = microsPerCall([&] { rolling.update(scan, pose); }, reps);
  const double still_old = microsPerCall([&] { reference.update(scan, pose); }, reps);
  row("rolling update (standing)", still_old, still_new, rolling.lethal() == reference.lethal());

  const appld::Costmap map = rolling.snapshot();
  const std::vector<std::uint8_t> lethal = rolling.lethal();
  std::vector<float> field;
  const double field_new =
      microsPerCall([&] { field = appld::distanceField(lethal, 200, 200, 0.05); }, reps);
  std::vector<float> ref_field;
  const double field_old = microsPerCall(
      [&] { ref_field = appld_reference::openCvField(lethal, 200, 200, 0.05); }, reps);
  row("distance field", field_old, field_new,
      std::memcmp(field.data(), ref_field.data(), field.size() * sizeof(float)) == 0 &&
          map.distance() == field);

  const double snap_new = microsPerCall([&] { (void)rolling.snapshot(); }, reps);
  const double snap_old = microsPerCall(
      [&] {
        std::vector<std::uint8_t> copy = rolling.lethal();
        std::vector<float> d = appld_reference::openCvField(copy, 200, 200, 0.05);
        (void)d;
      },
      reps);
  row("snapshot (copy + field)", snap_old, snap_new, true);

  const appld::InflationModel inflation(appld::InflationParams(), 0.05);
  const appld::MapGridBlocking blocking(inflation);
  const std::vector<appld::Point2> plan = appld::adjustPlanResolution(path, {0, 1}, 0.05);
  appld::MapGrids grids, ref_grids;
  const double bfs_new = microsPerCall(
      [&] {
        appld::computePathGrid(map, plan, blocking, nullptr, grids.path);
        appld::computeGoalGrid(map, plan, blocking, grids.goal);
      },
      reps);
  const double both_new =
      microsPerCall([&] { appld::computeMapGrids(map, plan, blocking, grids); }, reps);
  const double bfs_old =
      microsPerCall([&] { referenceGrids(map, plan, blocking.key(), ref_grids); }, reps);
  const bool same_grids =
      grids.path.dist == ref_grids.path.dist && grids.goal.dist == ref_grids.goal.dist;
  row("path + goal grids (two calls)", bfs_old, bfs_new, same_grids);
  row("path + goal grids (computeMapGrids)", bfs_old, both_new, same_grids);

  // What a replay cycle pays on a cache hit: the entry's packed grids unpacked (two
  // entries alternate, so every call unpacks).
  const appld::MapGridCache cache;
  const double hit_us = microsPerCall(
      [&] {
        (void)cache.get(map, path, blocking, {0, 1});
        (void)cache.get(map, path, blocking, {1, 1});
      },
      reps);
  const appld::MapGrids& cached = cache.get(map, path, blocking, {0, 1});
  std::printf("%-34s %8.1f us per get, %zu bytes per entry against %zu unpacked   %s\n",
              "MapGridCache hit (unpacking)", hit_us / 2, cache.memoryBytes() / 2,
              2 * grids.path.dist.size() * sizeof(std::uint16_t),
              cached.path.dist == ref_grids.path.dist && cached.goal.dist == ref_grids.goal.dist
                  ? "identical"
                  : "DIFFERENT");

  const double old_sum = still_old + snap_old + bfs_old;
  const double new_sum = still_new + snap_new + bfs_new;
  std::printf("%-34s old %8.1f us   new %8.1f us   %5.2fx\n",
              "frame (standing update + snapshot + grids)", old_sum, new_sum, old_sum / new_sum);
  return 0;
}
