#include "appld/dwb/dwb_planner.hpp"

#include <algorithm>
#include <cmath>

#include "appld/dwb/goal_align_critic.hpp"
#include "appld/dwb/goal_dist_critic.hpp"
#include "appld/dwb/oscillation_critic.hpp"
#include "appld/dwb/path_align_critic.hpp"
#include "appld/dwb/path_dist_critic.hpp"
#include "appld/dwb/rotate_to_goal_critic.hpp"
#include "appld/dwb/velocity_iterator.hpp"

namespace appld::dwb {

namespace {

// Positions of the tuned scales' critics in critics_ (Nav2's default order).
enum CriticIndex {
  kRotateToGoal,
  kOscillation,
  kBaseObstacle,
  kGoalAlign,
  kPathAlign,
  kPathDist,
  kGoalDist
};

bool finite(const Pose2D& p, const Velocity& v) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) && std::isfinite(v.v) &&
         std::isfinite(v.omega);
}

}  // namespace

DwbPlanner::DwbPlanner(const DwbFixedConfig& config, const Footprint& footprint,
                       const std::vector<ParamSpec>& spec)
    : config_(config),
      footprint_(footprint),
      spec_(spec),
      params_(DwbParams::fromVector(defaultParams(spec_), spec_)),
      values_(params_.toVector()),
      generator_(config),
      goal_checker_(config.goal_xy_tolerance, config.goal_yaw_tolerance,
                    config.goal_path_length_tolerance, config.goal_checker_stateful) {
  const DwbFixedConfig& c = config_;
  critics_.push_back(std::make_unique<RotateToGoalCritic>(
      c.rotate_to_goal_scale, c.xy_goal_tolerance, c.rotate_to_goal_path_length_tolerance,
      c.trans_stopped_velocity, c.rotate_to_goal_slowing_factor));
  critics_.push_back(
      std::make_unique<OscillationCritic>(c.oscillation_scale, c.oscillation_reset_dist,
                                          c.oscillation_reset_angle, c.x_only_threshold));
  auto obstacle = std::make_unique<BaseObstacleCritic>(params_.base_obstacle_scale);
  obstacle_ = obstacle.get();
  critics_.push_back(std::move(obstacle));
  critics_.push_back(std::make_unique<GoalAlignCritic>(params_.goal_align_scale,
                                                       c.goal_align_forward_point_distance));
  critics_.push_back(std::make_unique<PathAlignCritic>(params_.path_align_scale,
                                                       c.path_align_forward_point_distance));
  critics_.push_back(std::make_unique<PathDistCritic>(params_.path_dist_scale));
  critics_.push_back(std::make_unique<GoalDistCritic>(params_.goal_dist_scale));
  applyScales();
}

void DwbPlanner::applyScales() {
  critics_[kBaseObstacle]->setScale(params_.base_obstacle_scale);
  critics_[kGoalAlign]->setScale(params_.goal_align_scale);
  critics_[kPathAlign]->setScale(params_.path_align_scale);
  critics_[kPathDist]->setScale(params_.path_dist_scale);
  critics_[kGoalDist]->setScale(params_.goal_dist_scale);
}

void DwbPlanner::setParams(const std::vector<double>& values) {
  params_ = DwbParams::fromVector(values, spec_);
  values_ = values;
  applyScales();
}

void DwbPlanner::reset() {
  for (auto& critic : critics_) critic->reset();
  goal_checker_.reset();
  have_goal_ = false;
}

PlanResult DwbPlanner::plan(const PlanningFrame& frame, const Pose2D& pose,
                            const Velocity& velocity) {
  PlanResult result;
  if (frame.costmap == nullptr) {
    result.reason = "no costmap";
    return result;
  }
  if (!finite(pose, velocity)) {
    result.reason = "pose or velocity is not finite";
    return result;
  }
  if (frame.path == nullptr || frame.path->empty()) {
    result.reason = "no global path";
    return result;
  }
  const Costmap& map = *frame.costmap;
  const std::vector<Point2>& path = *frame.path;
  // The controller server's goal is the path's last pose; its heading is the plan's
  // orientation there, or the goal's for a plan of positions only.
  const double goal_yaw = frame.headings != nullptr && frame.headings->size() == path.size()
                              ? frame.headings->back()
                              : frame.goal.theta;
  const Pose2D goal{path.back().x, path.back().y, goal_yaw};
  // A new goal means a new path in Nav2: the critics and the goal checker start over.
  if (!have_goal_ || goal.x != last_goal_.x || goal.y != last_goal_.y ||
      goal.theta != last_goal_.theta) {
    reset();
    have_goal_ = true;
    last_goal_ = goal;
  }
  const double extent =
      std::max(map.width(), map.height()) * map.resolution() / 2.0;  // max_robot_pose_search_dist
  segment_ = planSegment(path, pose, extent, config_.prune_distance);
  if (goal_checker_.reached(pose, goal, segment_)) {
    result.valid = true;
    result.goal_reached = true;
    result.reason = "goal reached";
    return result;
  }

  const InflationModel inflation(
      {footprint_.inscribedRadius(), params_.inflation_radius, config_.cost_scaling_factor},
      map.resolution());
  CriticInputs in;
  in.costmap = &map;
  in.inflation = &inflation;
  in.pose = pose;
  in.velocity = velocity;
  in.goal = goal;
  in.plan = &segment_;
  // A failed prepare is a warning in DWB; the critic scores with what it has.
  for (auto& critic : critics_) critic->prepare(in);

  const KinematicParameters kin = KinematicParameters::from(params_, config_);
  sampleTwists(velocity, kin, generator_.windowTime(params_.sim_time), params_.vx_samples,
               params_.vtheta_samples, twists_);
  double best_total = -1.0;
  Velocity best{0.0, 0.0};
  for (const Velocity& twist : twists_) {
    result.work.rollouts += 1;
    result.work.steps += generator_.generate(pose, velocity, twist, kin, params_.sim_time, traj_);
    double total = 0.0;
    bool legal = true;
    for (const auto& critic : critics_) {
      const double scale = critic->scale();
      if (scale == 0.0) continue;
      double raw;
      if (!critic->score(traj_, raw)) {
        legal = false;
        break;
      }
      total += raw * scale;
      // Critics only add, so a total past a positive best stays worse; a best of exactly
      // 0 never short-circuits (DWB's test is best > 0).
      if (config_.short_circuit_trajectory_evaluation && best_total > 0 && total > best_total) {
        break;
      }
    }
    if (!legal) continue;
    if (best_total < 0 || total < best_total) {
      best_total = total;
      best = twist;
    }
  }
  result.work.footprint_checks = obstacle_->checks();
  if (best_total < 0) {
    for (auto& critic : critics_) critic->debrief({0.0, 0.0});
    result.reason = "no legal trajectory";
    return result;
  }
  for (auto& critic : critics_) critic->debrief(best);
  result.valid = true;
  result.cmd = best;
  return result;
}

}  // namespace appld::dwb
