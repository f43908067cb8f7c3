// Benchmark: one BC-loss evaluation (replay) of a recorded demonstration through the DWA,
// in C++ without Python, at the Jackal defaults and at the densest sampling, against the
// exhaustive reference search (DwaFixedConfig::exhaustive_search) in the same run: the
// losses and the work counts must be identical, and the ratio is the pruning's gain.
//
// Run: build/bench_replay_dwa demo.bin [rounds]. demo.bin is a raw dump of a
// Demonstration (little-endian): int64 beams; float64 angle_min, angle_increment,
// range_min, range_max; then scan_times, ranges, odom_times, poses, velocities, cmd_times,
// commands, goal, each as int64 count + float64 values; then int64 map width, height and,
// when non-zero, float64 resolution, origin x, origin y and width x height uint8 cells.
// `.venv/bin/python tools/bench/dump_demo.py demo.npz demo.bin` writes one.
// APPLD_BENCH_ONLY=fast runs only the pruned search (for a profiler); APPLD_BENCH_T1=s
// replays only the first s seconds; APPLD_BENCH_CASE=defaults (or dense) runs one case.
// To compare two builds on a drifting machine: tools/bench/ab_replay.sh (times) and
// tools/bench/replay_instructions.sh (instruction counts).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "appld/dwa/dwa_planner.hpp"
#include "appld/replay.hpp"

namespace {

template <typename T>
T readValue(std::ifstream& in) {
  T v{};
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!in) {
    std::fprintf(stderr, "truncated demonstration file\n");
    std::exit(2);
  }
  return v;
}

std::vector<double> readArray(std::ifstream& in) {
  const auto n = readValue<std::int64_t>(in);
  std::vector<double> v(static_cast<std::size_t>(n));
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(double)));
  return v;
}

appld::DemonstrationData load(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", path);
    std::exit(2);
  }
  appld::DemonstrationData d;
  d.beams = static_cast<int>(readValue<std::int64_t>(in));
  d.angle_min = readValue<double>(in);
  d.angle_increment = readValue<double>(in);
  d.range_min = readValue<double>(in);
  d.range_max = readValue<double>(in);
  d.scan_times = readArray(in);
  d.ranges = readArray(in);
  d.odom_times = readArray(in);
  d.poses = readArray(in);
  d.velocities = readArray(in);
  d.cmd_times = readArray(in);
  d.commands = readArray(in);
  const std::vector<double> goal = readArray(in);
  d.goal = {goal.at(0), goal.at(1), goal.at(2)};
  d.map_width = static_cast<int>(readValue<std::int64_t>(in));
  d.map_height = static_cast<int>(readValue<std::int64_t>(in));
  if (d.map_width > 0) {
    d.map_resolution = readValue<double>(in);
    d.map_origin.x = readValue<double>(in);
    d.map_origin.y = readValue<double>(in);
    d.map.resize(static_cast<std::size_t>(d.map_width) * d.map_height);
    in.read(reinterpret_cast<char*>(d.map.data()), static_cast<std::streamsize>(d.map.size()));
  }
  return d;
}

struct Timed {
  appld::ReplayResult result;
  double seconds = 1e300;
};

Timed run(const appld::ReplayCache& cache, appld::dwa::DwaPlanner& planner, int rounds) {
  Timed t;
  appld::ReplayOptions options;
  if (const char* t1 = std::getenv("APPLD_BENCH_T1")) {
    options.t1 = cache.data().cmd_times.front() + std::atof(t1);
  }
  t.result = appld::replay(cache, planner, options);  // warm-up
  for (int i = 0; i < rounds; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    t.result = appld::replay(cache, planner, options);
    t.seconds = std::min(
        t.seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return t;
}

bool sameWork(const appld::PlannerWork& a, const appld::PlannerWork& b) {
  return a.rollouts == b.rollouts && a.steps == b.steps && a.footprint_checks == b.footprint_checks;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s demo.bin [rounds]\n", argv[0]);
    return 2;
  }
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 5;
  const char* only = std::getenv("APPLD_BENCH_ONLY");
  const bool fast_only = only != nullptr && std::string(only) == "fast";
  const appld::DemonstrationData data = load(argv[1]);
  const double duration = data.cmd_times.back() - data.cmd_times.front();
  appld::dwa::DwaFixedConfig reference_config;
  reference_config.exhaustive_search = true;
  appld::dwa::DwaPlanner fast;
  appld::dwa::DwaPlanner reference(reference_config);
  const auto t0 = std::chrono::steady_clock::now();
  const appld::ReplayCache cache(data, fast.footprint().inscribedRadius());
  std::printf("demonstration %.1f s, %zu scans; cache built in %.2f s, %.1f MB\n", duration,
              data.scan_times.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              cache.memoryBytes() / 1e6);
  struct Case {
    const char* name;
    std::vector<double> theta;
    double target_ms;
  };
  std::vector<double> dense = fast.params();
  const auto& spec = fast.spec();
  for (std::size_t i = 0; i < spec.size(); ++i) {
    if (spec[i].name == "max_vel_x") dense[i] = 2.0;
    if (spec[i].name == "vx_samples") dense[i] = 20;
    if (spec[i].name == "vtheta_samples") dense[i] = 60;
  }
  const Case cases[] = {{"defaults", fast.params(), 57.0},
                        {"dense (20 x 60, 2 m/s)", dense, 600.0}};
  bool ok = true;
  const char* only_case = std::getenv("APPLD_BENCH_CASE");
  for (const Case& c : cases) {
    if (only_case != nullptr && std::string(c.name).rfind(only_case, 0) != 0) continue;
    fast.setParams(c.theta);
    reference.setParams(c.theta);
    const Timed f = run(cache, fast, rounds);
    std::printf("%-24s loss %.17g  %7.1f ms  (%.0fx real time, target <= %.0f ms)", c.name,
                f.result.loss, f.seconds * 1e3, duration / f.seconds, c.target_ms);
    if (!fast_only) {
      const Timed r = run(cache, reference, std::max(1, rounds / 3));
      const bool same = r.result.loss == f.result.loss && sameWork(r.result.work, f.result.work) &&
                        r.result.v == f.result.v && r.result.omega == f.result.omega;
      ok = ok && same;
      std::printf("  exhaustive %7.1f ms  ratio %.1fx  %s", r.seconds * 1e3, r.seconds / f.seconds,
                  same ? "same" : "DIFFERENT");
    }
    std::printf("  rollouts %lld steps %lld\n", static_cast<long long>(f.result.work.rollouts),
                static_cast<long long>(f.result.work.steps));
  }
  std::printf("cache after the evaluations: %.1f MB\n", cache.memoryBytes() / 1e6);
  return ok ? 0 : 1;
}
