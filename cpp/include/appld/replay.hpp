// Replay of a recorded demonstration through a planner with parameters theta, and the
// behaviour-cloning loss of the paper's Fig. 4. Everything that does not depend on
// theta — each frame's local costmap (lethal grid + distance field) and its global
// path — is computed once into a ReplayCache that any number of threads read at once
// (the DWA's MapGrid grids, which depend on theta's inflation_radius, are added to it
// per blocking radius as evaluations need them); one evaluation is then a pass over the controller
// schedule calling the planner and matching its outputs to the demonstrated commands.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "appld/compute_model.hpp"
#include "appld/costmap.hpp"
#include "appld/global_planner.hpp"
#include "appld/laser_scan.hpp"
#include "appld/local_planner.hpp"
#include "appld/rolling_costmap.hpp"

namespace appld {

// The largest demonstration validate() accepts. A wrong clock (a stamp years off) or a
// corrupt header would otherwise size arrays by a timestamp: a day of recording, a beam
// count no planar LiDAR has, and ten million samples per stream (a day at 100 Hz) are far
// beyond any real demonstration and small enough to allocate.
struct DemonstrationLimits {
  static constexpr double kMaxDuration = 86400.0;        // seconds, first to last stamp
  static constexpr int kMaxBeams = 65536;                // per scan
  static constexpr std::int64_t kMaxSamples = 10000000;  // per stream (scans, odom, cmds)
};

// A demonstration's arrays (row-major, float64), as recorded.
struct APPLD_API DemonstrationData {
  std::vector<double> scan_times;  // n
  std::vector<double> ranges;      // n x beams
  int beams = 0;
  double angle_min = 0, angle_increment = 0, range_min = 0, range_max = 0;
  std::vector<double> odom_times;  // m
  std::vector<double> poses;       // m x 3
  std::vector<double> velocities;  // m x 2
  std::vector<double> cmd_times;   // k
  std::vector<double> commands;    // k x 2
  Pose2D goal;
  // Optional static map: cells >= 65 (and not 255, unknown) are lethal. Without one the
  // global planner plans on the scans' occupancy grid (occupancy_grid.hpp).
  std::vector<std::uint8_t> map;
  int map_width = 0, map_height = 0;
  double map_resolution = 0.05;
  Point2 map_origin;

  // Throws appld::Error naming the first inconsistency.
  void validate() const;
};

// The pose each scan is replayed at: the newest odometry pose at or before it (the first
// one for scans before it). Expects validated data.
APPLD_API std::vector<Pose2D> scanPoses(const DemonstrationData& data);

struct ReplayFrame {
  double time;
  Pose2D pose;  // newest odometry at or before the scan
  Costmap costmap;
  std::vector<Point2> path;
  bool has_path;  // false when no global path exists from this pose
  // The DWA's MapGrid grids for this costmap, built on first use and shared by every
  // evaluation (one pair per blocking radius and plan span).
  std::unique_ptr<MapGridCache> map_grids;
};

class APPLD_API ReplayCache {
 public:
  // `inscribed_radius` is the planner footprint's (it decides which cells the path
  // maps block); the global planner inflates the static or accumulated map with it.
  ReplayCache(DemonstrationData data, double inscribed_radius,
              const CostmapConfig& costmap = CostmapConfig());

  // The bytes a cache of `data` would hold once built, from the demonstration's sizes
  // alone (nothing is built; validates `data` first), so that a caller can refuse a cache
  // too large for the machine before allocating it. An upper estimate of what
  // memoryBytes() reports after the build (every frame its own distance field, every global
  // path as long as the global map's width plus height) plus the demonstration's arrays and
  // the global map's build; the DWA's MapGrid grids, added per evaluation, are not in it.
  static std::size_t estimateBytes(const DemonstrationData& data,
                                   const CostmapConfig& costmap = CostmapConfig());

  const DemonstrationData& data() const { return data_; }
  const std::vector<ReplayFrame>& frames() const { return frames_; }
  double inscribedRadius() const { return inscribed_radius_; }
  // Index of the newest scan frame / odometry sample at or before t, or -1.
  int frameAt(double t) const;
  int odomAt(double t) const;
  // Bytes held by the frames (the MapGrid grids built so far included; a distance field
  // that consecutive frames share counted once).
  std::size_t memoryBytes() const;

 private:
  DemonstrationData data_;
  double inscribed_radius_;
  std::vector<ReplayFrame> frames_;
};

struct ReplayOptions {
  double t0 = -1e300;  // segment [t0, t1); commands outside are ignored
  double t1 = 1e300;
  double epsilon = 0.25;
  double weight_v = 1.0;
  double weight_omega = 1.0;
  double controller_frequency = 20.0;
  ComputeModel compute;
  std::uint64_t seed = 0;  // jitter
};

struct ReplayResult {
  double loss = 0.0;
  std::vector<double> cycle_start;  // per cycle that ran the planner
  std::vector<double> publish;
  std::vector<double> v, omega;
  std::vector<double> cmd_time;  // demonstrated commands in the segment
  std::vector<double> matched_v, matched_omega;
  PlannerWork work;
};

// Throws appld::Error when the segment holds no demonstrated command.
APPLD_API ReplayResult replay(const ReplayCache& cache, LocalPlanner& planner,
                              const ReplayOptions& options);

// Action matching: for each command time, the newest output published in
// (t - epsilon, t], else none (the robot halts): indices into `publish`, -1 for none.
// An output whose cycle took epsilon or longer (publish - start >= epsilon) is stale
// on arrival — the state it was computed from is older than a command's lifetime — and
// the base discards it, so it never matches. `publish` must be sorted.
APPLD_API std::vector<int> matchOutputs(const std::vector<double>& cmd_times,
                                        const std::vector<double>& start,
                                        const std::vector<double>& publish, double epsilon);

}  // namespace appld
