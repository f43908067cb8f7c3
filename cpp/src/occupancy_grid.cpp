#include "appld/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "appld/replay.hpp"

namespace appld {

namespace {

// Far more cells than any demonstration's map needs, and few enough to allocate: a finer
// resolution is a mistake to report, not a bad_alloc.
constexpr double kMaxCells = 268435456.0;  // 2^28
// Keeps every beam's end cell, which lies within the margin of its sensor, in int range.
constexpr double kMaxMarginCells = 16777216.0;  // 2^24

void require(bool ok, const std::string& message) {
  if (!ok) throw Error("occupancy grid: " + message);
}

// The cell holding coordinate v on an axis starting at `origin` (floor, so a point on a
// boundary belongs to the cell above it); false when outside [0, n).
bool cellOf(double v, double origin, double resolution, int n, int& cell) {
  const double f = std::floor((v - origin) / resolution);
  if (!(f >= 0.0 && f < n)) return false;
  cell = static_cast<int>(f);
  return true;
}

double logOddsOf(double probability) { return std::log(probability / (1.0 - probability)); }

}  // namespace

void OccupancyOptions::validate() const {
  require(std::isfinite(resolution) && resolution > 0.0, "resolution must be positive");
  require(std::isfinite(margin) && margin > 0.0, "margin must be positive");
  require(margin / resolution <= kMaxMarginCells, "the margin spans too many cells");
  require(std::isfinite(l_occ) && l_occ > 0.0, "l_occ must be positive");
  require(std::isfinite(l_free) && l_free < 0.0, "l_free must be negative");
  require(std::isfinite(l_min) && std::isfinite(l_max) && l_min < 0.0 && l_max > 0.0,
          "need l_min < 0 < l_max");
  require(free_thresh > 0.0 && free_thresh < occupied_thresh && occupied_thresh < 1.0,
          "need 0 < free_thresh < occupied_thresh < 1");
}

OccupancyGrid::OccupancyGrid(int width, int height, Point2 origin, const OccupancyOptions& options)
    : options_(options), width_(width), height_(height), origin_(origin) {
  options_.validate();
  require(width > 0 && height > 0, "width and height must be positive");
  require(static_cast<double>(width) * height <= kMaxCells,
          "a " + std::to_string(width) + " x " + std::to_string(height) +
              " grid is too large (resolution too fine?)");
  require(std::isfinite(origin.x) && std::isfinite(origin.y), "origin is not finite");
  const std::size_t n = static_cast<std::size_t>(width) * height;
  log_odds_.assign(n, 0.0f);
  hit_in_.assign(n, 0);
  cleared_in_.assign(n, 0);
}

OccupancyGrid OccupancyGrid::covering(const std::vector<Pose2D>& poses, Point2 goal,
                                      const OccupancyOptions& options) {
  int w = 0, h = 0;
  coveringSize(poses, goal, options, w, h);
  double x0 = goal.x, y0 = goal.y;
  for (const Pose2D& p : poses) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
  return OccupancyGrid(w, h, {x0 - options.margin, y0 - options.margin}, options);
}

void OccupancyGrid::coveringSize(const std::vector<Pose2D>& poses, Point2 goal,
                                 const OccupancyOptions& options, int& width, int& height) {
  options.validate();
  double x0 = goal.x, x1 = goal.x, y0 = goal.y, y1 = goal.y;
  for (const Pose2D& p : poses) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  x0 -= options.margin, y0 -= options.margin, x1 += options.margin, y1 += options.margin;
  const double w = std::ceil((x1 - x0) / options.resolution);
  const double h = std::ceil((y1 - y0) / options.resolution);
  require(std::isfinite(w) && std::isfinite(h) && w * h <= kMaxCells,
          "the poses span a grid too large at resolution " + std::to_string(options.resolution));
  width = static_cast<int>(w);
  height = static_cast<int>(h);
}

void OccupancyGrid::integrate(const LaserScan& scan, const Pose2D& pose) {
  const double res = options_.resolution;
  int sx = 0, sy = 0;
  if (!std::isfinite(pose.theta) || !cellOf(pose.x, origin_.x, res, width_, sx) ||
      !cellOf(pose.y, origin_.y, res, height_, sy))
    return;
  ++scans_;
  const auto update = [&](std::size_t i, double delta) {
    log_odds_[i] =
        static_cast<float>(std::clamp(log_odds_[i] + delta, options_.l_min, options_.l_max));
  };
  // Hits first, so that the clearing pass below can leave every cell this scan hit alone.
  struct Beam {
    int ex, ey;  // end cell; may lie outside the grid
  };
  std::vector<Beam> beams;
  beams.reserve(scan.ranges.size());
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    const double r = scan.ranges[b];
    if (!std::isfinite(r) || r < scan.range_min) continue;
    const bool hit = r < scan.range_max && r <= options_.margin;
    const double reach = std::min(r, options_.margin);
    const double a = pose.theta + scan.angle_min + static_cast<double>(b) * scan.angle_increment;
    const double fx = std::floor((pose.x + reach * std::cos(a) - origin_.x) / res);
    const double fy = std::floor((pose.y + reach * std::sin(a) - origin_.y) / res);
    if (!std::isfinite(fx) || !std::isfinite(fy)) continue;  // the scan's angles are not finite
    const Beam beam{static_cast<int>(fx), static_cast<int>(fy)};
    const bool inside = beam.ex >= 0 && beam.ey >= 0 && beam.ex < width_ && beam.ey < height_;
    if (hit && inside) {
      const std::size_t i = static_cast<std::size_t>(beam.ey) * width_ + beam.ex;
      if (hit_in_[i] != scans_) {
        hit_in_[i] = scans_;
        update(i, options_.l_occ);
      }
    }
    beams.push_back(beam);
  }
  for (const Beam& beam : beams) {
    // Bresenham from the sensor cell to the end cell (excluded). The grid is convex, so
    // the line never comes back once it has left it.
    const int dx = std::abs(beam.ex - sx), dy = -std::abs(beam.ey - sy);
    const int step_x = beam.ex > sx ? 1 : -1, step_y = beam.ey > sy ? 1 : -1;
    int x = sx, y = sy, error = dx + dy;
    while (x != beam.ex || y != beam.ey) {
      if (x < 0 || y < 0 || x >= width_ || y >= height_) break;
      const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
      if (hit_in_[i] != scans_ && cleared_in_[i] != scans_) {
        cleared_in_[i] = scans_;
        update(i, options_.l_free);
      }
      const int e2 = 2 * error;
      if (e2 >= dy) {
        error += dy;
        x += step_x;
      }
      if (e2 <= dx) {
        error += dx;
        y += step_y;
      }
    }
  }
}

std::vector<std::uint8_t> OccupancyGrid::trinary() const {
  const double occupied = logOddsOf(options_.occupied_thresh);
  const double free = logOddsOf(options_.free_thresh);
  std::vector<std::uint8_t> out(log_odds_.size());
  for (std::size_t i = 0; i < log_odds_.size(); ++i) {
    const double l = log_odds_[i];
    out[i] = l > occupied ? kOccupancyOccupied : l < free ? kOccupancyFree : kOccupancyUnknown;
  }
  return out;
}

OccupancyGrid occupancyGridOf(const DemonstrationData& data, const OccupancyOptions& options) {
  data.validate();
  const std::vector<Pose2D> poses = scanPoses(data);
  OccupancyGrid grid = OccupancyGrid::covering(poses, {data.goal.x, data.goal.y}, options);
  LaserScan scan;
  scan.angle_min = data.angle_min;
  scan.angle_increment = data.angle_increment;
  scan.range_min = data.range_min;
  scan.range_max = data.range_max;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const auto first = data.ranges.begin() + static_cast<std::ptrdiff_t>(f * data.beams);
    scan.ranges.assign(first, first + data.beams);
    grid.integrate(scan, poses[f]);
  }
  return grid;
}

}  // namespace appld
