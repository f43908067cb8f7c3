// Simulated 2D LiDAR: casts each beam through the world's grid cell by cell
// (Amanatides-Woo traversal) and reports the distance to the first occupied cell's
// boundary, a micrometre inside that cell so the hit point belongs to the cell it hit.
// Beams that hit nothing within range_max are +inf, as real drivers report.
#pragma once

#include <cstdint>

#include "appld/laser_scan.hpp"
#include "appld/world.hpp"

namespace appld {

// Distance along the ray from (x, y) at `angle` to the first occupied cell, or
// +inf when none lies within max_range.
APPLD_API double castRay(const World& world, double x, double y, double angle, double max_range);

// Scan from the sensor at `pose`; `seed` drives the Gaussian range noise
// (noise_std = 0 gives the exact ranges).
APPLD_API LaserScan castScan(const World& world, const Pose2D& pose, const LidarConfig& config,
                             std::uint64_t seed);

}  // namespace appld
