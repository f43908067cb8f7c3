// The deployed APPLD planner (Algorithm 1, "Deployment"): a LocalPlanner decorator that
// owns the model's planner and switches its parameters to theta of the recognised
// context. Being a LocalPlanner it fits everywhere a planner does (planFromScan, the
// closed loop); the only addition is update(), the per-cycle context step.
//
// Use, once per control cycle with the newest scan:
//   appld::AdaptivePlanner planner(appld::loadModel("model.json"));
//   planner.update(scan);                       // features -> MLP -> mode filter -> theta
//   appld::PlanResult r = appld::planFromScan(planner, scan, pose, velocity, goal);
// or planner.planScan(scan, pose, velocity, goal), which does both. Feed update() one
// call per new scan: the model's window p counts scan frames.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "appld/cycle.hpp"
#include "appld/deploy/mode_filter.hpp"
#include "appld/deploy/model_file.hpp"
#include "appld/laser_scan.hpp"
#include "appld/local_planner.hpp"

namespace appld {

class APPLD_API AdaptivePlanner : public LocalPlanner {
 public:
  // Starts with theta of context 0 and an empty filter (context() == -1).
  explicit AdaptivePlanner(std::shared_ptr<const Model> model);
  explicit AdaptivePlanner(const Model& model);

  // One context step: the scan's features (the model's feature spec and range limits),
  // the classifier's raw prediction, the mode filter, and setParams(theta) when the
  // filtered context changed. Returns the filtered context. Throws appld::Error when the
  // scan's beam count differs from the model's.
  int update(const LaserScan& scan);
  int update(const double* ranges, int beams);

  // update(scan), then planFromScan(*this, ...).
  PlanResult planScan(const LaserScan& scan, const Pose2D& pose, const Velocity& velocity,
                      const Pose2D& goal, const std::vector<Point2>* path = nullptr,
                      const CostmapConfig& costmap = CostmapConfig());

  int context() const { return filter_.active(); }  // -1 before the first update
  int rawContext() const { return raw_; }           // the last unfiltered prediction
  long switches() const { return switches_; }       // theta changes after the first update
  const Model& model() const { return *model_; }
  LocalPlanner& inner() { return *planner_; }

  // LocalPlanner: forwarded to the owned planner. setParams lasts until the next switch.
  std::string kind() const override { return planner_->kind(); }
  const std::vector<ParamSpec>& spec() const override { return planner_->spec(); }
  void setParams(const std::vector<double>& values) override { planner_->setParams(values); }
  const std::vector<double>& params() const override { return planner_->params(); }
  const Footprint& footprint() const override { return planner_->footprint(); }
  PlanResult plan(const PlanningFrame& frame, const Pose2D& pose,
                  const Velocity& velocity) override {
    return planner_->plan(frame, pose, velocity);
  }
  // Also forgets the filter and the switch count and goes back to theta of context 0.
  void reset() override;

 private:
  std::shared_ptr<const Model> model_;
  std::unique_ptr<LocalPlanner> planner_;
  ModeFilter filter_;
  std::vector<double> features_;
  int raw_ = -1;
  long switches_ = 0;
};

}  // namespace appld
