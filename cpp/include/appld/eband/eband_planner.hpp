// eband_local_planner (EBandPlannerROS + EBandPlanner + EBandTrajectoryCtrl) as one
// LocalPlanner. The band persists between cycles like eband's: a path that differs from
// the previous cycle's (or the first path, or any path after a failure, as move_base
// would replan) is taken as a new plan (setPlan: the in-window part of the path becomes
// bubbles, refined, then optimised once in place; if that optimisation fails the band
// stays as it left it, resized and refined, as in eband); every cycle then connects the
// robot at the front (pruning passed bubbles), appends path points that entered the
// window, optimises the band and runs the differential-drive controller. Bubbles are
// poses: the robot's carries its heading, path bubbles the plan's headings
// (PlanningFrame::headings) or, for a plan of positions only, those of a navfn or
// global_planner plan: yaw 0 everywhere and the goal's yaw at the path's final point
// (their plans carry identity orientations with the goal pose appended). The robot and
// the path points join with their real expansions. The window is the run of path points
// within half the costmap's size of the robot and inside the grid (eband's
// transformGlobalPlan uses the distance only). reset() forgets the band so identical
// inputs give identical outputs. Failures (no costmap, empty path, path outside the
// costmap or in collision, robot in collision, an unfillable gap) give valid = false, a
// zero command and a static reason. The final turn aims at the band's last bubble's
// heading, as eband's controller does; the velocity argument is unused (eband's
// differential-drive law ignores odometry). Departure: a window of one path point is
// completed with the robot's bubble (eband's setPlan refuses a plan of fewer than two
// poses). PlanResult.work: band_iterations = optimisation passes this cycle (6 when a
// new plan is set, else 3), bubbles = band size after it, steps = bubble force moves
// tried plus equilibrium half-steps, footprint_checks = costmap lookups (bubble
// expansions), rollouts = 0.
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
  // The BWIBot: a circular robot of radius 0.3 m, costmap_2d's 16-gon of that radius, so
  // an inscribed radius of 0.3 cos(pi/16) (inflation) and a circumscribed one of 0.3
  // (the heading scale of the bubble difference), both read from the footprint.
  // `spec`: the tuned space (a robot's, RobotProfile::spec); the planner starts at its
  // defaults and setParams checks against it.
  explicit EbandPlanner(const EbandFixedConfig& config = EbandFixedConfig(),
                        const Footprint& footprint = Footprint::circle(0.3),
                        const std::vector<ParamSpec>& spec = ebandParamSpec());

  std::string kind() const override { return "eband"; }
  const std::vector<ParamSpec>& spec() const override { return spec_; }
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
  bool setPlan(BandOptimizer& opt, const Costmap& map, const Bubble& robot, PlanResult& result);
  Bubble pathBubble(const BandOptimizer& opt, std::size_t i) const;
  PlanResult fail(PlanResult& result, const char* reason);

  EbandFixedConfig config_;
  Footprint footprint_;
  std::vector<ParamSpec> spec_;
  EbandParams params_;
  std::vector<double> values_;
  DiffDriveController controller_;
  std::unique_ptr<BubbleSizer> sizer_;
  double sizer_weight_ = 0.0;
  double sizer_resolution_ = 0.0;

  std::vector<Bubble> band_;
  std::vector<Point2> path_;
  std::vector<double> headings_;
  std::vector<double> new_headings_;
  std::vector<Bubble> new_bubbles_;
  bool have_band_ = false;
  std::size_t window_start_ = 0;
  std::size_t window_end_ = 0;
};

}  // namespace appld::eband
