#include "appld/dwa/dwa_planner.hpp"

#include <cmath>
#include <limits>

#include "appld/dwa/local_plan.hpp"
#include "appld/dwa/map_grid_critic.hpp"

namespace appld::dwa {

namespace {

// plan() prices each frame at its own resolution; until then, costmap_2d's default.
constexpr double kInitialResolution = 0.05;

// TrajectoryPlanner::findBestPath holds the pose and the odometry twist in
// Eigen::Vector3f, so its rollouts start from float-rounded values; both angles come
// from quaternions (tf2::getYaw; OdometryHelperRos::getRobotVel stores the yaw rate as
// one), so they lie in (-pi, pi].
double asRosFloat(double v) { return static_cast<double>(static_cast<float>(v)); }
double asRosAngle(double a) { return asRosFloat(a > M_PI || a <= -M_PI ? normalizeAngle(a) : a); }

InflationModel inflationFor(const Footprint& fp, const DwaParams& p, const DwaFixedConfig& c,
                            double resolution) {
  return InflationModel({fp.inscribedRadius(), p.inflation_radius, c.cost_scaling_factor},
                        resolution);
}

}  // namespace

DwaPlanner::DwaPlanner(const DwaFixedConfig& config, const Footprint& footprint)
    : footprint_(footprint),
      generator_(config),
      params_(),
      values_(params_.toVector()),
      obstacle_(footprint, inflationFor(footprint, params_, config, kInitialResolution)) {}

void DwaPlanner::setParams(const std::vector<double>& values) {
  params_ = DwaParams::fromVector(values);
  values_ = values;
}

DwaPlanner::Scored DwaPlanner::scoreRollout(const PlanningFrame& frame, const Pose2D& pose,
                                            const Velocity& velocity,
                                            const VelocitySample& sample) const {
  const Costmap& map = *frame.costmap;
  const PathDistanceMaps& maps = *frame.maps;
  RolloutObstacleState obstacle;
  MapGridScore last{0.0, 0.0, true};
  bool legal = true;
  Pose2D end = pose;
  const int steps = generator_.rollout(pose, velocity, sample.vx, sample.vtheta,
                                       [&](const Pose2D& p, double c, double s) {
                                         std::size_t cell;
                                         if (!obstacle_.visit(map, p, c, s, obstacle, cell)) {
                                           legal = false;
                                           return false;
                                         }
                                         last = mapGridScore(maps, cell, map.resolution());
                                         if (!last.reachable) {
                                           legal = false;
                                           return false;
                                         }
                                         end = p;
                                         return true;
                                       });
  if (!legal) return {-1.0, steps, end};
  const double cost = params_.pdist_scale * last.path_dist + params_.gdist_scale * last.goal_dist +
                      params_.occdist_scale * obstacle_.cost(obstacle);
  return {cost, steps, end};
}

PlanResult DwaPlanner::plan(const PlanningFrame& frame, const Pose2D& pose,
                            const Velocity& velocity) {
  PlanResult result;
  if (frame.costmap == nullptr || frame.maps == nullptr) {
    result.reason = "no costmap";
    return result;
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta) ||
      !std::isfinite(velocity.v) || !std::isfinite(velocity.omega)) {
    result.reason = "pose or velocity is not finite";
    return result;
  }
  if (std::hypot(frame.goal.x - pose.x, frame.goal.y - pose.y) <= config().xy_goal_tolerance) {
    result.valid = true;
    result.goal_reached = true;
    result.reason = "goal reached";
    return result;
  }
  if (!frame.maps->has_path) {
    result.reason = "global path does not enter the local costmap";
    return result;
  }
  const Costmap& map = *frame.costmap;
  Point2 plan_end;
  if (frame.path == nullptr || !localPlanEnd(*frame.path, pose.x, pose.y, map, plan_end)) {
    result.reason = "global path does not pass within 1 m of the robot";
    return result;
  }
  obstacle_.setInflation(inflationFor(footprint_, params_, config(), map.resolution()));

  const Pose2D start{asRosFloat(pose.x), asRosFloat(pose.y), asRosAngle(pose.theta)};
  const Velocity current{asRosFloat(velocity.v), asRosAngle(velocity.omega)};
  const VelocityWindow window = computeWindow(
      current, params_, config(), std::hypot(plan_end.x - start.x, plan_end.y - start.y));
  sampleVelocities(window, params_, config(), samples_);

  double best_cost = -1.0;
  VelocitySample best{0.0, 0.0, false, 0.0};
  bool any_legal = false;
  double heading_dist = std::numeric_limits<double>::max();
  const double r_in = footprint_.inscribedRadius();
  for (const VelocitySample& s : samples_) {
    const Scored scored = scoreRollout(frame, start, current, s);
    result.work.rollouts += 1;
    result.work.steps += scored.steps;
    result.work.footprint_checks += scored.steps;
    if (scored.cost < 0) continue;
    any_legal = true;
    if (!s.in_place) {
      if (best_cost < 0 || scored.cost < best_cost) {
        best_cost = scored.cost;
        best = s;
      }
      continue;
    }
    // In-place rotations: taken when no worse than the best so far, turning by more
    // than one v_theta step, and looking (heading_lookahead past the end pose) at a
    // map cell with a smaller goal distance than the last rotation taken. A blocked or
    // unreached cell has a large but finite distance in MapGrid, so it still counts.
    if (!(best_cost < 0 || scored.cost <= best_cost)) continue;
    if (!(s.sampled_vtheta > window.dvtheta || s.sampled_vtheta < -window.dvtheta)) continue;
    const double ax = scored.end.x + config().heading_lookahead * std::cos(scored.end.theta);
    const double ay = scored.end.y + config().heading_lookahead * std::sin(scored.end.theta);
    int cx, cy;
    if (!map.worldToCell(ax, ay, cx, cy)) continue;
    const double ahead = mapGridGoalDistance(*frame.maps, map, cx, cy, r_in);
    // ROS takes a right (negative) or left (positive) turn unless an oscillation flag
    // forbids it (none here); a zero sample, possible only when the window's min is
    // not below its max, is never taken.
    if (ahead < heading_dist && s.sampled_vtheta != 0.0) {
      heading_dist = ahead;
      best_cost = scored.cost;
      best = s;
    }
  }
  if (best_cost < 0) {
    result.reason =
        any_legal ? "only in-place rotations are legal, and none qualifies" : "no legal rollout";
    return result;
  }
  result.valid = true;
  result.cmd = {best.vx, best.vtheta};
  return result;
}

}  // namespace appld::dwa
