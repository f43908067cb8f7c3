// A log-odds occupancy grid built from a demonstration's scans at its odometry poses, for
// demonstrations recorded without a static map. Marking every return lethal forever (as a
// costmap without clearing does) keeps every noisy or transient return and so blocks
// paths that the demonstrator drove; accumulating evidence in log-odds lets free
// observations outvote stray hits while a wall that is seen again and again stays
// occupied, and the map_server trinary output (occupied / free / unknown) is what the
// global planner and ROS tools expect of a static map.
#pragma once

#include <cstdint>
#include <vector>

#include "appld/laser_scan.hpp"
#include "appld/types.hpp"

namespace appld {

struct DemonstrationData;

// The inverse sensor model and the trinary thresholds; the defaults are the usual ones
// (octomap's hit 0.7 and miss 0.4 probabilities and clamping range, map_server's default
// thresholds).
struct OccupancyOptions {
  double resolution = 0.05;  // m; costmap_2d's default
  // The grid reaches this far past every pose and the goal; no return farther than this
  // from its scan is marked, and beams clear only up to it.
  double margin = 6.0;
  double l_occ = 0.8472978603872037;    // log(0.7 / 0.3): a beam ends in the cell
  double l_free = -0.4054651081081644;  // log(0.4 / 0.6): a beam passes through the cell
  double l_min = -2.0, l_max = 3.5;     // clamp, so that the map can still change its mind
  double occupied_thresh = 0.65;        // probability above this: occupied (100)
  double free_thresh = 0.196;           // probability below this: free (0)

  // Throws appld::Error naming the first bad field.
  void validate() const;
};

// map_server's trinary values.
inline constexpr std::uint8_t kOccupancyFree = 0;
inline constexpr std::uint8_t kOccupancyOccupied = 100;
inline constexpr std::uint8_t kOccupancyUnknown = 255;

class APPLD_API OccupancyGrid {
 public:
  // An unobserved grid (log-odds 0 everywhere): cell (0, 0)'s outer corner at `origin`,
  // row index = y.
  OccupancyGrid(int width, int height, Point2 origin, const OccupancyOptions& options);
  // An unobserved grid covering every pose and `goal` plus options.margin.
  static OccupancyGrid covering(const std::vector<Pose2D>& poses, Point2 goal,
                                const OccupancyOptions& options);
  // The width and height (cells) covering() would give, without allocating the grid;
  // throws the same errors.
  static void coveringSize(const std::vector<Pose2D>& poses, Point2 goal,
                           const OccupancyOptions& options, int& width, int& height);

  // One scan from the sensor at `pose`. Every cell changes at most once per scan, as in
  // octomap's scan insertion: by l_occ if a return of this scan ends in it (the end cell
  // is the one that contains the hit point), else by l_free if a beam of it passes
  // through. A cell that one beam passes through and another hits therefore counts as
  // hit, so a thin wall seen at a glancing angle, whose cells the traced lines of the
  // beams beyond them cut through, is not erased by its own scan. Beams that are not
  // finite or below range_min are skipped; one at or beyond range_max (no return), or a
  // return farther than the margin, only clears up to min(range, margin). The end cell of
  // a beam is never cleared by that beam. A pose outside the grid adds nothing.
  void integrate(const LaserScan& scan, const Pose2D& pose);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return options_.resolution; }
  Point2 origin() const { return origin_; }
  const OccupancyOptions& options() const { return options_; }
  const std::vector<float>& logOdds() const { return log_odds_; }
  // map_server's trinary map: 100 where the probability exceeds occupied_thresh, 0 where
  // it is below free_thresh, 255 elsewhere (never observed, or undecided).
  std::vector<std::uint8_t> trinary() const;

 private:
  OccupancyOptions options_;
  int width_, height_;
  Point2 origin_;
  std::vector<float> log_odds_;
  // The last scan that hit / cleared each cell, so that a cell changes once per scan.
  std::vector<std::uint32_t> hit_in_, cleared_in_;
  std::uint32_t scans_ = 0;
};

// The grid of a demonstration: every scan integrated at its replay pose (see scanPoses in
// replay.hpp), over all those poses and the goal plus the margin. Validates the data.
APPLD_API OccupancyGrid occupancyGridOf(const DemonstrationData& data,
                                        const OccupancyOptions& options = OccupancyOptions());

}  // namespace appld
