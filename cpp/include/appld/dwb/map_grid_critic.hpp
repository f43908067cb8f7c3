// dwb_critics' MapGridCritic, the base of PathDist, PathAlign, GoalDist and GoalAlign:
// a value per local-costmap cell, the Manhattan distance (in cells) to the nearest seed
// cell, spread from the seeds over the whole map. DWB's queue (a CostmapQueue ordered
// by Manhattan distance whose validCellToQueue always answers true, despite its comment
// about avoiding obstacles) crosses obstacles, so on a rectangular grid the value of
// every cell is exactly the smallest Manhattan distance to a seed, which two chamfer
// sweeps give. Cells no search reaches (there was no seed) keep the
// "unreachable" value, the cell count + 1; the "obstacle" value (the cell count) is never
// assigned. A trajectory is scored by its last pose's value (aggregation "last"); with
// stop_on_failure (PathDist, GoalDist) every pose is looked up first and a pose on an
// unreachable cell makes it illegal; a pose off the map always does. The scale DWB
// applies is resolution * 0.5 * the configured scale.
#pragma once

#include <cstdint>
#include <vector>

#include "appld/dwb/trajectory_critic.hpp"

namespace appld::dwb {

// MapGrid's adjustPlanResolution (nav_2d_utils): points inserted where two consecutive
// points lie more than two cells apart.
APPLD_API std::vector<Point2> adjustPlanResolution(const std::vector<Point2>& plan,
                                                   double resolution);

class APPLD_API MapGridCritic : public TrajectoryCritic {
 public:
  using TrajectoryCritic::TrajectoryCritic;
  double scale() const override { return resolution_ * 0.5 * scale_; }
  bool score(const Trajectory& traj, double& out) const override;
  double cellValue(int cx, int cy) const { return values_[map_->index(cx, cy)]; }
  double unreachableScore() const { return unreachable_; }

 protected:
  // The pose whose cell is looked up (the align critics look ahead).
  virtual Pose2D scoredPose(const Pose2D& pose) const { return pose; }
  // Every cell unreachable; no seeds.
  void clear(const Costmap& map);
  void addSeed(int cx, int cy);
  void propagate();

  bool stop_on_failure_ = true;
  const Costmap* map_ = nullptr;

 private:
  double resolution_ = 0.05;
  // Whole cells: exact, and half the memory the sweeps stream through.
  std::int32_t unreachable_ = 1;
  std::vector<std::int32_t> values_;
};

}  // namespace appld::dwb
