// costmap_2d's rolling local window with an obstacle layer: the window stays centred
// on the robot (its origin snapped to whole cells; or fixed, without rolling_window), obstacles
// persist between scans until a ray clears them, and every scan first clears along its rays up to
// raytrace_range and then marks its returns within obstacle_range. A beam with no
// return (inf, NaN, outside [range_min, range_max]) never marks; an inf beam clears
// up to raytrace_range, as costmap_2d does with inf_is_valid.
#pragma once

#include <cstdint>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/laser_scan.hpp"

namespace appld {

struct CostmapConfig {
  double width = 10.0;   // metres
  double height = 10.0;  // metres
  double resolution = 0.05;
  double obstacle_range = 2.5;
  double raytrace_range = 3.0;
  // costmap_2d's rolling_window: false keeps the window at origin_x/y (a global
  // costmap built from the scans alone, as BARN's move_base has it).
  bool rolling_window = true;
  double origin_x = 0.0;
  double origin_y = 0.0;
};

class APPLD_API RollingCostmap {
 public:
  explicit RollingCostmap(const CostmapConfig& config = CostmapConfig());

  // Moves the window to `pose` (the sensor is at the robot's centre) and applies the scan.
  void update(const LaserScan& scan, const Pose2D& pose);
  // Forgets every obstacle.
  void reset();
  // clear_costmap_recovery's clearArea: forgets the obstacles outside the square of side
  // `side` centred on `pose` (cells strictly inside its corner cells are kept).
  void clearOutside(const Pose2D& pose, double side);
  // The current window with its distance field.
  Costmap snapshot() const;
  // The lethal cells of the current window, row-major (no distance field computed).
  const std::vector<std::uint8_t>& lethal() const { return lethal_; }

  const CostmapConfig& config() const { return config_; }

 private:
  void rollTo(const Pose2D& pose);
  void clearRay(double x0, double y0, double x1, double y1);

  CostmapConfig config_;
  int cells_x_;
  int cells_y_;
  long origin_cx_ = 0;  // world cell index of the window's cell (0, 0)
  long origin_cy_ = 0;
  bool placed_ = false;
  std::vector<std::uint8_t> lethal_;
  std::vector<double> cos_, sin_;  // per beam of the current scan, for clearing and marking
};

// A fresh costmap from a single scan (no memory of earlier scans).
APPLD_API Costmap costmapFromScan(const LaserScan& scan, const Pose2D& pose,
                                  const CostmapConfig& config = CostmapConfig());

}  // namespace appld
