// eband_local_planner (EBandPlannerROS + EBandPlanner + EBandTrajectoryCtrl) as one
// LocalPlanner. The band persists between cycles like eband's: a path that differs from
// the previous cycle's (or the first path, or any path after a failure, as move_base
// would replan) is taken as a new plan (setPlan: the in-window part of the path becomes
// bubbles, refined, optimised once); every cycle then connects the robot at the front
// (pruning passed bubbles), appends path points that entered the window, optimises the
// band and runs the differential-drive controller. The window is the run of path points
// within half the costmap's size of the robot and inside the grid (eband's
// transformGlobalPlan uses the distance only). reset() forgets the band so identical
// inputs give identical outputs. Failures (no costmap, empty path, path outside the
// costmap or in collision, robot in collision, an unfillable gap) give valid = false, a
// zero command and a static reason. The final turn aims at frame.goal.theta; the
// velocity argument is unused (eband's differential-drive law ignores odometry).
// PlanResult.work: band_iterations = optimisation passes this cycle (6 when a new plan
// is set, else 3), bubbles = band size after it, steps = bubble force moves tried plus
// equilibrium half-steps, footprint_checks = costmap lookups (bubble expansions),
// rollouts = 0.
#pragma once

#include <memory>
#include <vector>

#include "appld/eband/band_controller.hpp"
#include "appld/eband/bubble_sizer.hpp"
#include "appld/eband/eband_config.hpp"
#include "appld/eband/elastic_band.hpp"
#include "appld/local_planner.hpp"

namespace appld::eband {

class APPLD_API EbandPlanner : public LocalPlanner {
 public:
  // The BWIBot: a circular robot of radius 0.3 m.
  explicit EbandPlanner(const EbandFixedConfig& config = EbandFixedConfig(),
                        const Footprint& footprint = Footprint::circle(0.3));

  std::string kind() const override { return "eband"; }
  const std::vector<ParamSpec>& spec() const override { return ebandParamSpec(); }
  void setParams(const std::vector<double>& values) override;
  const std::vector<double>& params() const override { return values_; }
  const Footprint& footprint() const override { return footprint_; }
  PlanResult plan(const PlanningFrame& frame, const Pose2D& pose,
                  const Velocity& velocity) override;
  void reset() override;

  const EbandParams& ebandParams() const { return params_; }
  const EbandFixedConfig& config() const { return config_; }
  // The band after the last plan() call (after a failure: as it was when the cycle
  // failed; empty after reset()).
  const std::vector<Bubble>& band() const { return band_; }

 private:
  const BubbleSizer& sizerFor(const Costmap& map);
  bool setPlan(BandOptimizer& opt, const Costmap& map, Point2 robot, PlanResult& result);
  PlanResult fail(PlanResult& result, const char* reason);

  EbandFixedConfig config_;
  Footprint footprint_;
  EbandParams params_;
  std::vector<double> values_;
  DiffDriveController controller_;
  std::unique_ptr<BubbleSizer> sizer_;
  double sizer_weight_ = 0.0;
  double sizer_resolution_ = 0.0;

  std::vector<Bubble> band_;
  std::vector<Bubble> spare_;
  std::vector<Point2> path_;
  std::vector<Point2> new_points_;
  bool have_band_ = false;
  std::size_t window_start_ = 0;
  std::size_t window_end_ = 0;
};

}  // namespace appld::eband
