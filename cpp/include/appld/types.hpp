// Small value types shared by every part of the planner core: poses, velocities,
// the work counters a planning cycle reports to the compute model, and the
// exception type that the C ABI turns into an error code.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "appld/export.hpp"

namespace appld {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// Body-frame velocity of a differential-drive robot (no lateral component).
struct Velocity {
  double v = 0.0;
  double omega = 0.0;
};

// What one planning cycle did, in units the compute model prices. The counts
// describe the work the ROS planner would have done for the same decision (one
// footprint check per rollout step), not shortcuts this implementation takes.
struct PlannerWork {
  std::int64_t rollouts = 0;
  std::int64_t steps = 0;
  std::int64_t footprint_checks = 0;
  std::int64_t band_iterations = 0;
  std::int64_t bubbles = 0;
};

// Bad input or an impossible request; the message names the problem.
class APPLD_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Wraps an angle to (-pi, pi].
APPLD_API double normalizeAngle(double a);

// The bounds every grid in metres (World, Costmap) is held to. Per-cell work (inflation
// kernels, plan interpolation, ray steps) grows with 1 / resolution, so a resolution far
// finer than any costmap_2d map (0.1 mm; they use 1-10 cm) would make a cycle run for
// ever, and the cell count bounds the memory a grid and its distance field take.
inline constexpr double kMinGridResolution = 1e-4;    // metres per cell
inline constexpr double kMaxGridResolution = 1e3;     // metres per cell
inline constexpr double kMaxGridCells = 268435456.0;  // 2^28
// Throws Error naming `what` and the bound a grid's geometry breaks: width and height
// positive, at most kMaxGridCells cells, resolution within the bounds above, a finite origin.
APPLD_API void checkGridGeometry(const char* what, int width, int height, double resolution,
                                 Point2 origin);

}  // namespace appld
