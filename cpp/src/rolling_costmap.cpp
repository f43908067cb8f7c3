#include "appld/rolling_costmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

namespace appld {

RollingCostmap::RollingCostmap(const CostmapConfig& config) : config_(config) {
  if (!(config.resolution > 0.0) || !(config.width > 0.0) || !(config.height > 0.0)) {
    throw Error("costmap: width, height and resolution must be positive");
  }
  const double reach = std::ldexp(config.resolution, 40);
  if (!config.rolling_window &&
      !(std::fabs(config.origin_x) <= reach && std::fabs(config.origin_y) <= reach)) {
    throw Error("costmap: the origin is not finite or more than 2^40 cells from (0, 0)");
  }
  cells_x_ = static_cast<int>(std::lround(config.width / config.resolution));
  cells_y_ = static_cast<int>(std::lround(config.height / config.resolution));
  lethal_.assign(static_cast<std::size_t>(cells_x_) * cells_y_, 0);
}

void RollingCostmap::reset() {
  std::fill(lethal_.begin(), lethal_.end(), 0);
  placed_ = false;
}

void RollingCostmap::clearOutside(const Pose2D& pose, double side) {
  const double res = config_.resolution;
  const double ox = static_cast<double>(origin_cx_) * res,
               oy = static_cast<double>(origin_cy_) * res;
  // worldToMapNoBounds truncates toward zero.
  const int sx = static_cast<int>((pose.x - side / 2 - ox) / res);
  const int sy = static_cast<int>((pose.y - side / 2 - oy) / res);
  const int ex = static_cast<int>((pose.x + side / 2 - ox) / res);
  const int ey = static_cast<int>((pose.y + side / 2 - oy) / res);
  for (int y = 0; y < cells_y_; ++y) {
    for (int x = 0; x < cells_x_; ++x) {
      if (x > sx && x < ex && y > sy && y < ey) continue;
      lethal_[static_cast<std::size_t>(y) * cells_x_ + x] = 0;
    }
  }
}

void RollingCostmap::rollTo(const Pose2D& pose) {
  const double res = config_.resolution;
  if (!config_.rolling_window) {
    origin_cx_ = static_cast<long>(std::lround(config_.origin_x / res));
    origin_cy_ = static_cast<long>(std::lround(config_.origin_y / res));
    placed_ = true;
    return;
  }
  const long ncx = static_cast<long>(std::floor(pose.x / res)) - cells_x_ / 2;
  const long ncy = static_cast<long>(std::floor(pose.y / res)) - cells_y_ / 2;
  if (placed_ && ncx == origin_cx_ && ncy == origin_cy_) return;
  if (placed_) {
    // Keep what the old and new windows share, moving whole row segments in place (rows
    // in the order that never overwrites one still to be read); new cells start free.
    const long sx = ncx - origin_cx_, sy = ncy - origin_cy_;
    const long keep = cells_x_ - std::labs(sx);
    const auto row = [&](long y) {
      return lethal_.data() + static_cast<std::size_t>(y) * cells_x_;
    };
    auto moveRow = [&](long y) {
      std::uint8_t* dst = row(y);
      const long oy = y + sy;
      if (oy < 0 || oy >= cells_y_ || keep <= 0) {
        std::memset(dst, 0, static_cast<std::size_t>(cells_x_));
        return;
      }
      const std::uint8_t* src = row(oy);
      if (sx >= 0) {
        std::memmove(dst, src + sx, static_cast<std::size_t>(keep));
        std::memset(dst + keep, 0, static_cast<std::size_t>(sx));
      } else {
        std::memmove(dst - sx, src, static_cast<std::size_t>(keep));
        std::memset(dst, 0, static_cast<std::size_t>(-sx));
      }
    };
    if (sy >= 0) {
      for (long y = 0; y < cells_y_; ++y) moveRow(y);
    } else {
      for (long y = cells_y_ - 1; y >= 0; --y) moveRow(y);
    }
  }
  origin_cx_ = ncx;
  origin_cy_ = ncy;
  placed_ = true;
}

void RollingCostmap::clearRay(double x0, double y0, double x1, double y1) {
  // Walks the cells from the sensor to just before the end point, clearing them.
  const double res = config_.resolution;
  const double ox = static_cast<double>(origin_cx_) * res,
               oy = static_cast<double>(origin_cy_) * res;
  int cx = static_cast<int>(std::floor((x0 - ox) / res));
  int cy = static_cast<int>(std::floor((y0 - oy) / res));
  const int ex = static_cast<int>(std::floor((x1 - ox) / res));
  const int ey = static_cast<int>(std::floor((y1 - oy) / res));
  const int dx = std::abs(ex - cx), dy = -std::abs(ey - cy);
  const int sx = cx < ex ? 1 : -1, sy = cy < ey ? 1 : -1;
  int err = dx + dy;
  std::uint8_t* cells = lethal_.data();
  const auto w = static_cast<unsigned>(cells_x_), h = static_cast<unsigned>(cells_y_);
  if (static_cast<unsigned>(cx) < w && static_cast<unsigned>(cy) < h &&
      static_cast<unsigned>(ex) < w && static_cast<unsigned>(ey) < h) {
    // Both ends inside: the line's cells lie in their bounding box, so inside too; walk
    // the cell index, no bounds test per cell.
    const std::ptrdiff_t row = sy * static_cast<std::ptrdiff_t>(w);
    std::uint8_t* c = cells + static_cast<std::size_t>(cy) * w + cx;
    const std::uint8_t* end = cells + static_cast<std::size_t>(ey) * w + ex;
    while (c != end) {
      *c = 0;
      const int e2 = 2 * err;
      const int step_x = e2 >= dy, step_y = e2 <= dx;
      err += (step_x ? dy : 0) + (step_y ? dx : 0);
      c += (step_x ? sx : 0) + (step_y ? row : 0);
    }
    return;
  }
  while (!(cx == ex && cy == ey)) {
    if (static_cast<unsigned>(cx) >= w || static_cast<unsigned>(cy) >= h) return;
    cells[static_cast<std::size_t>(cy) * w + cx] = 0;
    // Branch-free steps: which axis advances follows the line's slope bit by bit.
    const int e2 = 2 * err;
    const int step_x = e2 >= dy, step_y = e2 <= dx;
    err += (step_x ? dy : 0) + (step_y ? dx : 0);
    cx += step_x ? sx : 0;
    cy += step_y ? sy : 0;
  }
}

void RollingCostmap::update(const LaserScan& scan, const Pose2D& pose) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    throw Error("costmap: pose is not finite");
  }
  // The window's cell indices are longs: a pose beyond 2^40 cells from the origin (5.5e10 m
  // at 0.05 m) would overflow them while the window rolls.
  const double far = std::ldexp(config_.resolution, 40);
  if (std::fabs(pose.x) > far || std::fabs(pose.y) > far) {
    throw Error("costmap: pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) +
                ") is more than 2^40 cells from the origin");
  }
  rollTo(pose);
  const double res = config_.resolution;
  const double ox = static_cast<double>(origin_cx_) * res,
               oy = static_cast<double>(origin_cy_) * res;
  const std::size_t n = scan.ranges.size();
  cos_.resize(n);
  sin_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = pose.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    cos_[i] = std::cos(a);
    sin_[i] = std::sin(a);
  }
  // Clear first, then mark, so a return always survives its own scan's rays.
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scan.ranges[i];
    double reach;
    if (std::isinf(r) && r > 0) {
      reach = config_.raytrace_range;
    } else if (scan.isReturn(r)) {
      reach = std::min(r, config_.raytrace_range);
    } else {
      continue;
    }
    clearRay(pose.x, pose.y, pose.x + reach * cos_[i], pose.y + reach * sin_[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scan.ranges[i];
    if (!scan.isReturn(r) || r > config_.obstacle_range) continue;
    const int cx = static_cast<int>(std::floor((pose.x + r * cos_[i] - ox) / res));
    const int cy = static_cast<int>(std::floor((pose.y + r * sin_[i] - oy) / res));
    if (cx < 0 || cy < 0 || cx >= cells_x_ || cy >= cells_y_) continue;
    lethal_[static_cast<std::size_t>(cy) * cells_x_ + cx] = 1;
  }
}

Costmap RollingCostmap::snapshot() const {
  const double res = config_.resolution;
  return Costmap(lethal_, cells_x_, cells_y_, res,
                 {static_cast<double>(origin_cx_) * res, static_cast<double>(origin_cy_) * res});
}

Costmap costmapFromScan(const LaserScan& scan, const Pose2D& pose, const CostmapConfig& config) {
  RollingCostmap map(config);
  map.update(scan, pose);
  return map.snapshot();
}

}  // namespace appld
