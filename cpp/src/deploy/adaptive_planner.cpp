#include "appld/deploy/adaptive_planner.hpp"

#include <string>
#include <utility>

#include "appld/cycle.hpp"

namespace appld {

AdaptivePlanner::AdaptivePlanner(std::shared_ptr<const Model> model)
    : model_(std::move(model)),
      planner_(model_ ? makePlanner(model_->planner, model_->robot) : nullptr),
      filter_(model_ ? model_->window : 1) {
  if (!model_) throw Error("adaptive planner: the model is null");
  if (model_->contexts.empty()) throw Error("adaptive planner: the model has no contexts");
  if (model_->contexts.size() > 1 && !model_->classifier) {
    throw Error("adaptive planner: a model with several contexts needs a classifier");
  }
  features_.resize(static_cast<std::size_t>(model_->feature_spec.bins));
  planner_->setParams(model_->contexts[0].params);
}

AdaptivePlanner::AdaptivePlanner(const Model& model)
    : AdaptivePlanner(std::make_shared<const Model>(model)) {}

void AdaptivePlanner::reset() {
  planner_->reset();
  filter_.reset();
  raw_ = -1;
  switches_ = 0;
  planner_->setParams(model_->contexts[0].params);
}

int AdaptivePlanner::update(const LaserScan& scan) {
  return update(scan.ranges.data(), static_cast<int>(scan.ranges.size()));
}

int AdaptivePlanner::update(const double* ranges, int beams) {
  const Model& m = *model_;
  if (beams != m.scan.beams) {
    throw Error("adaptive planner: the scan has " + std::to_string(beams) +
                " beams, the model was trained on " + std::to_string(m.scan.beams) + "-beam scans");
  }
  if (ranges == nullptr) throw Error("adaptive planner: ranges is NULL");
  const int raw = predictScan(m, ranges, features_.data());
  const int before = filter_.active();
  const int now = filter_.update(raw);
  raw_ = raw;
  if (now != before) {
    planner_->setParams(m.contexts[static_cast<std::size_t>(now)].params);
    if (before >= 0) ++switches_;
  }
  return now;
}

PlanResult AdaptivePlanner::planScan(const LaserScan& scan, const Pose2D& pose,
                                     const Velocity& velocity, const Pose2D& goal,
                                     const std::vector<Point2>* path,
                                     const CostmapConfig& costmap) {
  update(scan);
  return planFromScan(*this, scan, pose, velocity, goal, path, costmap);
}

}  // namespace appld
