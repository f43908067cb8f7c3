#include "appld/replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "appld/occupancy_grid.hpp"

namespace appld {

namespace {

// A static map's cells are an OccupancyGrid's: occupied from map_server's default
// occupied_thresh (0.65 on the 0..100 scale); 255 is its -1 (unknown) read as uint8.
constexpr std::uint8_t kOccupiedCell = 65;
constexpr std::uint8_t kUnknownCell = 255;

void require(bool ok, const std::string& message) {
  if (!ok) throw Error("demonstration: " + message);
}

void requireIncreasing(const std::vector<double>& t, const char* name) {
  require(!t.empty(), std::string(name) + " is empty");
  for (std::size_t i = 0; i < t.size(); ++i) {
    require(std::isfinite(t[i]), std::string(name) + " holds a non-finite time");
    if (i) require(t[i] > t[i - 1], std::string(name) + " is not strictly increasing");
  }
}

int newestAtOrBefore(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  return static_cast<int>(it - times.begin()) - 1;
}

// The global map the path is planned on: the static map when there is one, else the
// occupied cells of the scans' occupancy grid.
Costmap globalMap(const DemonstrationData& d) {
  if (!d.map.empty()) {
    std::vector<std::uint8_t> lethal(d.map.size());
    for (std::size_t i = 0; i < d.map.size(); ++i)
      lethal[i] = d.map[i] >= kOccupiedCell && d.map[i] != kUnknownCell;
    return Costmap(std::move(lethal), d.map_width, d.map_height, d.map_resolution, d.map_origin);
  }
  const OccupancyGrid grid = occupancyGridOf(d);
  std::vector<std::uint8_t> lethal = grid.trinary();
  for (std::uint8_t& c : lethal) c = c == kOccupancyOccupied;
  return Costmap(std::move(lethal), grid.width(), grid.height(), grid.resolution(), grid.origin());
}

}  // namespace

std::vector<Pose2D> scanPoses(const DemonstrationData& data) {
  std::vector<Pose2D> poses(data.scan_times.size());
  for (std::size_t f = 0; f < poses.size(); ++f) {
    // Before the first odometry sample the robot is where that sample says.
    const int o = std::max(0, newestAtOrBefore(data.odom_times, data.scan_times[f]));
    poses[f] = {data.poses[3 * o], data.poses[3 * o + 1], data.poses[3 * o + 2]};
  }
  return poses;
}

void DemonstrationData::validate() const {
  using L = DemonstrationLimits;
  for (const auto& [times, name] :
       {std::pair{&scan_times, "scan_times"}, std::pair{&odom_times, "odom_times"},
        std::pair{&cmd_times, "cmd_times"}}) {
    require(times->size() <= static_cast<std::size_t>(L::kMaxSamples),
            std::string(name) + " has " + std::to_string(times->size()) +
                " samples, more than the limit of " + std::to_string(L::kMaxSamples));
    requireIncreasing(*times, name);
  }
  const double first = std::min({scan_times.front(), odom_times.front(), cmd_times.front()});
  const double last = std::max({scan_times.back(), odom_times.back(), cmd_times.back()});
  require(last - first <= L::kMaxDuration,
          "the streams span " + std::to_string(last - first) + " s, more than the limit of " +
              std::to_string(static_cast<int>(L::kMaxDuration)) +
              " s (a wrong clock or a stamp from another recording?)");
  require(beams > 0, "scans have no beams");
  require(beams <= L::kMaxBeams, "scans have " + std::to_string(beams) +
                                     " beams, more than the limit of " +
                                     std::to_string(L::kMaxBeams));
  require(ranges.size() == scan_times.size() * static_cast<std::size_t>(beams),
          "ranges do not hold scan_times x beams values");
  require(std::isfinite(angle_min), "angle_min is not finite");
  // A scan with a negative increment (a LiDAR mounted upside down) is a valid
  // Demonstration in Python, but the replay's costmap marking reads beams counter-clockwise.
  require(angle_increment > 0.0 && std::isfinite(angle_increment),
          "angle_increment must be positive (beams counter-clockwise), got " +
              std::to_string(angle_increment));
  require(range_max > range_min && range_min >= 0.0, "need 0 <= range_min < range_max");
  require(poses.size() == odom_times.size() * 3, "poses do not hold odom_times x 3 values");
  require(velocities.size() == odom_times.size() * 2,
          "velocities do not hold odom_times x 2 values");
  require(commands.size() == cmd_times.size() * 2, "commands do not hold cmd_times x 2 values");
  for (double v : poses) require(std::isfinite(v), "a pose is not finite");
  for (double v : velocities) require(std::isfinite(v), "a velocity is not finite");
  for (double v : commands) require(std::isfinite(v), "a command is not finite");
  require(std::isfinite(goal.x) && std::isfinite(goal.y) && std::isfinite(goal.theta),
          "goal is not finite");
  if (!map.empty()) {
    require(map_width > 0 && map_height > 0 &&
                map.size() == static_cast<std::size_t>(map_width) * map_height,
            "static map size does not match its width x height");
    checkGridGeometry("demonstration: static map", map_width, map_height, map_resolution,
                      map_origin);
  }
}

std::size_t ReplayCache::estimateBytes(const DemonstrationData& data,
                                       const CostmapConfig& costmap) {
  data.validate();
  // The window's cells: the rolling costmap's own lethal grid (its distance field is not
  // computed).
  const double window_cells = static_cast<double>(RollingCostmap(costmap).lethal().size());
  double global_w = data.map_width, global_h = data.map_height;
  if (data.map.empty()) {
    int w = 0, h = 0;
    OccupancyGrid::coveringSize(scanPoses(data), {data.goal.x, data.goal.y}, OccupancyOptions(), w,
                                h);
    global_w = w, global_h = h;
  }
  // Per global cell while the cache is built: the occupancy grid's log-odds and counters
  // (12 bytes), the lethal mask, distance field and navigation function (9).
  const double global = global_w * global_h * 21.0;
  const double per_frame =
      window_cells * sizeof(float) + (global_w + global_h) * sizeof(Point2) + sizeof(ReplayFrame);
  const auto count = [](std::size_t n) { return static_cast<double>(n); };
  const double arrays =
      sizeof(double) * (count(data.ranges.size()) + count(data.scan_times.size()) +
                        6.0 * count(data.odom_times.size()) + 3.0 * count(data.cmd_times.size()));
  return static_cast<std::size_t>(global + per_frame * count(data.scan_times.size()) + arrays +
                                  count(data.map.size()));
}

ReplayCache::ReplayCache(DemonstrationData data, double inscribed_radius,
                         const CostmapConfig& config)
    : data_(std::move(data)), inscribed_radius_(inscribed_radius) {
  data_.validate();
  const std::size_t n = data_.scan_times.size();
  const std::vector<Pose2D> scan_poses = scanPoses(data_);
  const Costmap global = globalMap(data_);
  NavigationFunction nav(global, {data_.goal.x, data_.goal.y}, globalPlannerFor(inscribed_radius));

  RollingCostmap rolling(config);
  LaserScan scan;
  scan.angle_min = data_.angle_min;
  scan.angle_increment = data_.angle_increment;
  scan.range_min = data_.range_min;
  scan.range_max = data_.range_max;
  frames_.reserve(n);
  std::vector<std::uint8_t> previous;
  for (std::size_t f = 0; f < n; ++f) {
    scan.ranges.assign(data_.ranges.begin() + static_cast<std::ptrdiff_t>(f * data_.beams),
                       data_.ranges.begin() + static_cast<std::ptrdiff_t>((f + 1) * data_.beams));
    rolling.update(scan, scan_poses[f]);
    // A robot standing still sees the same window scan after scan: those frames share
    // one costmap (and one distance field in memory).
    Costmap window = rolling.snapshot();
    if (f > 0 && rolling.lethal() == previous) {
      const Costmap& last = frames_.back().costmap;
      if (last.origin().x == window.origin().x && last.origin().y == window.origin().y)
        window = last;
    }
    previous = rolling.lethal();
    ReplayFrame frame{data_.scan_times[f],
                      scan_poses[f],
                      std::move(window),
                      {},
                      false,
                      std::make_unique<MapGridCache>()};
    try {
      frame.path = nav.pathFrom({scan_poses[f].x, scan_poses[f].y});
      frame.has_path = true;
    } catch (const Error&) {
      frame.has_path = false;  // the planner gets no path and halts, as move_base would
    }
    frames_.push_back(std::move(frame));
  }
}

int ReplayCache::frameAt(double t) const { return newestAtOrBefore(data_.scan_times, t); }

int ReplayCache::odomAt(double t) const { return newestAtOrBefore(data_.odom_times, t); }

std::size_t ReplayCache::memoryBytes() const {
  std::size_t bytes = 0;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const ReplayFrame& f = frames_[i];
    if (i == 0 || !f.costmap.sharesField(frames_[i - 1].costmap))
      bytes += f.costmap.distance().size() * sizeof(float);
    bytes += f.map_grids->memoryBytes() + f.path.size() * sizeof(Point2);
  }
  return bytes;
}

std::vector<int> matchOutputs(const std::vector<double>& cmd_times,
                              const std::vector<double>& start, const std::vector<double>& publish,
                              double epsilon) {
  if (start.size() != publish.size())
    throw Error("action matching: start and publish differ in length");
  std::vector<double> fresh_publish;
  std::vector<int> fresh_index;
  for (std::size_t j = 0; j < publish.size(); ++j) {
    if (publish[j] - start[j] < epsilon) {
      fresh_publish.push_back(publish[j]);
      fresh_index.push_back(static_cast<int>(j));
    }
  }
  std::vector<int> out(cmd_times.size(), -1);
  for (std::size_t i = 0; i < cmd_times.size(); ++i) {
    const int j = newestAtOrBefore(fresh_publish, cmd_times[i]);
    if (j >= 0 && fresh_publish[j] > cmd_times[i] - epsilon) out[i] = fresh_index[j];
  }
  return out;
}

ReplayResult replay(const ReplayCache& cache, LocalPlanner& planner, const ReplayOptions& options) {
  if (!(options.epsilon > 0.0)) throw Error("replay: epsilon must be positive");
  if (!(options.t1 > options.t0)) throw Error("replay: the segment is empty (t1 <= t0)");
  if (std::fabs(planner.footprint().inscribedRadius() - cache.inscribedRadius()) > 1e-9) {
    throw Error("replay: the cache was built for a different footprint than this planner's");
  }
  const DemonstrationData& d = cache.data();
  ReplayResult result;
  const auto first = std::lower_bound(d.cmd_times.begin(), d.cmd_times.end(), options.t0);
  const auto last = std::lower_bound(d.cmd_times.begin(), d.cmd_times.end(), options.t1);
  if (first == last) throw Error("replay: the segment holds no demonstrated command");
  result.cmd_time.assign(first, last);

  planner.reset();
  // The controller runs on the recording's clock, as if it had started with the first
  // scan: cycles fall on that grid (exactly the closed loop's while cycles fit in the
  // period), beginning a little before t0 so the segment's first commands can match.
  const double period = 1.0 / options.controller_frequency;
  const double origin = d.scan_times.front() + kControllerPhase;
  const double warm = std::max(options.t0 - options.epsilon, origin);
  const double start = origin + std::ceil((warm - origin) / period - 1e-9) * period;
  ControllerSchedule schedule(start, options.controller_frequency, options.compute, options.seed);
  const double end = std::min(options.t1, d.cmd_times.back() + options.epsilon);
  PlanningFrame view;
  while (schedule.cycleStart() < end) {
    const double s = schedule.cycleStart();
    const int f = cache.frameAt(s);
    const int o = std::max(0, cache.odomAt(s));
    const ReplayFrame& frame = cache.frames()[static_cast<std::size_t>(f)];
    const Pose2D pose{d.poses[3 * o], d.poses[3 * o + 1], d.poses[3 * o + 2]};
    const Velocity vel{d.velocities[2 * o], d.velocities[2 * o + 1]};
    PlanResult r;
    if (frame.has_path) {
      view.costmap = &frame.costmap;
      view.map_grids = frame.map_grids.get();
      view.path = &frame.path;
      view.goal = d.goal;
      r = planner.plan(view, pose, vel);
    } else {
      r.reason = "no global path";
    }
    result.work.rollouts += r.work.rollouts;
    result.work.steps += r.work.steps;
    result.work.footprint_checks += r.work.footprint_checks;
    result.work.band_iterations += r.work.band_iterations;
    result.work.bubbles += r.work.bubbles;
    const double published = schedule.finishCycle(r.work);
    result.cycle_start.push_back(s);
    result.publish.push_back(published);
    result.v.push_back(r.cmd.v);
    result.omega.push_back(r.cmd.omega);
  }

  const std::vector<int> match =
      matchOutputs(result.cmd_time, result.cycle_start, result.publish, options.epsilon);
  const std::size_t k0 = static_cast<std::size_t>(first - d.cmd_times.begin());
  double total = 0.0;
  result.matched_v.resize(match.size());
  result.matched_omega.resize(match.size());
  for (std::size_t i = 0; i < match.size(); ++i) {
    const double mv = match[i] >= 0 ? result.v[match[i]] : 0.0;
    const double mw = match[i] >= 0 ? result.omega[match[i]] : 0.0;
    result.matched_v[i] = mv;
    result.matched_omega[i] = mw;
    const double ev = d.commands[2 * (k0 + i)] - mv;
    const double ew = d.commands[2 * (k0 + i) + 1] - mw;
    total += options.weight_v * ev * ev + options.weight_omega * ew * ew;
  }
  result.loss = total / static_cast<double>(match.size());
  return result;
}

}  // namespace appld
