// dwb_core's TrajectoryCritic: a named, scaled scoring function. Each cycle every critic
// is prepared with the cycle's inputs (a failed prepare is only a warning in DWB: the
// critic still scores), then scores each trajectory; a critic's verdict that a
// trajectory is illegal (DWB's IllegalTrajectoryException) drops it instead of scoring
// it. After the choice every critic is debriefed with the command sent (zero when none
// was legal), and reset() runs when a new path arrives.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/dwb/trajectory_generator.hpp"
#include "appld/inflation.hpp"

namespace appld::dwb {

struct CriticInputs {
  const Costmap* costmap = nullptr;
  const InflationModel* inflation = nullptr;
  Pose2D pose;
  Velocity velocity;
  Pose2D goal;                                // the global goal (the path's end)
  const std::vector<Point2>* plan = nullptr;  // the path handler's segment
};

class APPLD_API TrajectoryCritic {
 public:
  TrajectoryCritic(std::string name, double scale) : name_(std::move(name)), scale_(scale) {}
  virtual ~TrajectoryCritic() = default;

  const std::string& name() const { return name_; }
  // The weight the planner multiplies the raw score by; 0 skips the critic.
  virtual double scale() const { return scale_; }
  void setScale(double scale) { scale_ = scale; }
  virtual bool prepare(const CriticInputs& /*in*/) { return true; }
  // The raw score of `traj`; false: illegal.
  virtual bool score(const Trajectory& traj, double& out) const = 0;
  virtual void debrief(const Velocity& /*cmd*/) {}
  virtual void reset() {}

 protected:
  std::string name_;
  double scale_;
};

}  // namespace appld::dwb
