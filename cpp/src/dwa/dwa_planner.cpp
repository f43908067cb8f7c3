#include "appld/dwa/dwa_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "appld/dwa/footprint_cells.hpp"
#include "appld/dwa/goal_approach.hpp"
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

void count(PlannerWork& work, int steps) {
  work.rollouts += 1;
  work.steps += steps;
  work.footprint_checks += steps;
}

}  // namespace

DwaPlanner::DwaPlanner(const DwaFixedConfig& config, const Footprint& footprint,
                       const std::vector<ParamSpec>& spec)
    : footprint_(footprint),
      generator_(config),
      spec_(spec),
      params_(DwaParams::fromVector(defaultParams(spec_), spec_)),
      values_(params_.toVector()),
      obstacle_(footprint, inflationFor(footprint, params_, config, kInitialResolution)) {}

void DwaPlanner::setParams(const std::vector<double>& values) {
  params_ = DwaParams::fromVector(values, spec_);
  values_ = values;
}

void DwaPlanner::reset() {
  state_.reset();
  rotating_to_goal_ = false;
}

DwaPlanner::Scored DwaPlanner::scoreRollout(const Costmap& map, const Grids& grids,
                                            const Pose2D& pose, const Velocity& velocity, double vx,
                                            double vtheta,
                                            const ObstacleCritic::OutlineMemo* memo) const {
  const double unit = mapGridUnit(config(), map.resolution());
  RolloutObstacleState obstacle;
  MapGridScore last{0.0, 0.0, true};
  double illegal = 0.0;
  Pose2D end = pose;
  const int steps =
      generator_.rollout(pose, velocity, vx, vtheta, [&](const Pose2D& p, double c, double s) {
        std::size_t cell;
        if (!obstacle_.visit(map, p, c, s, obstacle, cell, memo)) {
          illegal = -1.0;
          return false;
        }
        last = mapGridScore(*grids.path, *grids.goal, cell, unit);
        if (!last.reachable) {
          illegal = -2.0;
          return false;
        }
        end = p;
        return true;
      });
  if (illegal < 0.0) return {illegal, steps, end};
  const double cost = params_.pdist_scale * last.path_dist + params_.gdist_scale * last.goal_dist +
                      params_.occdist_scale * obstacle_.cost(obstacle);
  return {cost, steps, end};
}

DwaPlanner::Grids DwaPlanner::mapGrids(const PlanningFrame& frame, PlanSpan span,
                                       const Pose2D& start, const MapGridBlocking& blocking) {
  const Costmap& map = *frame.costmap;
  // findBestPath flags the cells under the footprint within_robot; they change the path
  // grid only when one of them would block the search.
  const std::vector<GridCell> cells = footprintCells(footprint_.polygon(), start, map);
  opened_.clear();
  for (const GridCell& c : cells) {
    if (!map.inBounds(c.x, c.y)) continue;
    const std::size_t i = map.index(c.x, c.y);
    if (blocking.blocked(map, i)) opened_.push_back(i);
  }
  const std::size_t n = static_cast<std::size_t>(map.width()) * map.height();
  if (!opened_.empty()) {
    if (within_robot_.size() != n) within_robot_.assign(n, 0);
    for (const GridCell& c : cells) {
      if (map.inBounds(c.x, c.y)) within_robot_[map.index(c.x, c.y)] = 1;
    }
  }
  Grids grids;
  if (frame.map_grids != nullptr) {
    const MapGrids& shared = frame.map_grids->get(map, *frame.path, blocking, span);
    grids = {&shared.path, &shared.goal};
    if (!opened_.empty() && frame.map_grids->lazy()) {
      startPathGrid(map, adjustPlanResolution(*frame.path, span, map.resolution()), blocking,
                    &within_robot_, own_.path);
      grids.path = &own_.path;
    } else if (!opened_.empty()) {
      openPathGrid(map, blocking, within_robot_, opened_, shared.path, own_.path);
      grids.path = &own_.path;
    }
  } else {
    // Lazy: a cycle reads the grids only near the robot.
    const std::vector<Point2> plan = adjustPlanResolution(*frame.path, span, map.resolution());
    startMapGrids(map, plan, blocking, own_);
    if (!opened_.empty()) startPathGrid(map, plan, blocking, &within_robot_, own_.path);
    grids = {&own_.path, &own_.goal};
  }
  if (!opened_.empty()) {
    for (const GridCell& c : cells) {
      if (map.inBounds(c.x, c.y)) within_robot_[map.index(c.x, c.y)] = 0;
    }
  }
  return grids;
}

bool DwaPlanner::rotationQualifies(const Costmap& map, const Grids& grids,
                                   const MapGridBlocking& blocking, const VelocitySample& s,
                                   const VelocityWindow& window, const Pose2D& end,
                                   double heading_dist, double& ahead) const {
  if (!(s.sampled_vtheta > window.dvtheta || s.sampled_vtheta < -window.dvtheta)) return false;
  const double ax = end.x + config().heading_lookahead * std::cos(end.theta);
  const double ay = end.y + config().heading_lookahead * std::sin(end.theta);
  int cx, cy;
  if (!map.worldToCell(ax, ay, cx, cy)) return false;
  // A blocked or unreached cell has a large but finite distance in MapGrid, so it
  // still counts.
  ahead = mapGridGoalDistance(*grids.goal, map, blocking, cx, cy);
  return ahead < heading_dist && state_.allowsRotation(s.sampled_vtheta);
}

DwaPlanner::Choice DwaPlanner::searchExhaustive(const Costmap& map, const Grids& grids,
                                                const MapGridBlocking& blocking,
                                                const Pose2D& start, const Velocity& current,
                                                const VelocityWindow& window,
                                                PlannerWork& work) const {
  Choice best;
  double heading_dist = std::numeric_limits<double>::max();
  const bool escaping = state_.escaping();
  for (const VelocitySample& s : samples_) {
    // During an escape createTrajectories does not try moving forward.
    if (!s.in_place && escaping) continue;
    const Scored scored = scoreRollout(map, grids, start, current, s.vx, s.vtheta);
    count(work, scored.steps);
    if (scored.cost < 0) continue;
    if (!s.in_place) {
      if (best.cost < 0 || scored.cost < best.cost) best = {scored.cost, s};
      continue;
    }
    // In-place rotations: taken when no worse than the best so far (and qualified).
    if (!(best.cost < 0 || scored.cost <= best.cost)) continue;
    double ahead;
    if (!rotationQualifies(map, grids, blocking, s, window, scored.end, heading_dist, ahead)) {
      continue;
    }
    heading_dist = ahead;
    best = {scored.cost, s};
  }
  return best;
}

DwaPlanner::Choice DwaPlanner::searchPruned(const Costmap& map, const Grids& grids,
                                            const MapGridBlocking& blocking, const Pose2D& start,
                                            const Velocity& current, const VelocityWindow& window,
                                            PlannerWork& work) {
  const RolloutScreener screener(generator_, obstacle_, map, *grids.path, *grids.goal, blocking,
                                 mapGridUnit(config(), map.resolution()), start, current);
  auto screen = [&](const VelocitySample& s) {
    const RolloutScreen r = screener.screen(s.vx, s.vtheta);
    count(work, r.steps);
    return r;
  };
  auto bound = [&](const RolloutScreen& r, float distance) {
    return rolloutCost(params_, r.last, obstacle_.inflation().cost(distance));
  };
  // The outline at the pose nearest to obstacles usually holds the rollout's smallest
  // distance, so measuring it there brings the bound close to the cost.
  auto raised = [&](const RolloutScreen& r) {
    return bound(r, obstacle_.outlineDistance(map, r.closest, r.closest_c, r.closest_s, r.probed));
  };
  auto cost = [&](const VelocitySample& s) {
    return scoreRollout(map, grids, start, current, s.vx, s.vtheta, &screener.memo()).cost;
  };
  Choice best;
  // Forward samples: ROS keeps the first of the smallest cost in sample order, i.e. the
  // smallest (cost, index). Visited by (bound, index), the search ends at the first
  // candidate whose bound cannot beat the best found.
  std::size_t best_index = 0;
  screens_.resize(samples_.size());
  candidates_.clear();
  // During an escape createTrajectories does not try moving forward.
  if (!state_.escaping()) {
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (samples_[i].in_place) continue;
      screens_[i] = screen(samples_[i]);
      if (screens_[i].legal) candidates_.push_back({bound(screens_[i], screens_[i].probed), i});
    }
  }
  std::sort(candidates_.begin(), candidates_.end());
  auto beats = [&](double c, std::size_t i) {
    return best.cost < 0 || c < best.cost || (c == best.cost && i < best_index);
  };
  for (const auto& [lower, i] : candidates_) {
    if (!beats(lower, i)) break;
    if (best.cost >= 0 && !beats(raised(screens_[i]), i)) continue;
    const double c = cost(samples_[i]);
    if (beats(c, i)) {
      best = {c, samples_[i]};
      best_index = i;
    }
  }
  // In-place rotations in sample order: each is measured against the best at its turn.
  double heading_dist = std::numeric_limits<double>::max();
  for (const VelocitySample& s : samples_) {
    if (!s.in_place) continue;
    const RolloutScreen r = screen(s);
    if (!r.legal) continue;
    if (best.cost >= 0 && bound(r, r.probed) > best.cost) continue;
    double ahead;
    if (!rotationQualifies(map, grids, blocking, s, window, r.end, heading_dist, ahead)) continue;
    if (best.cost >= 0 && raised(r) > best.cost) continue;
    const double c = cost(s);
    if (best.cost >= 0 && c > best.cost) continue;
    heading_dist = ahead;
    best = {c, s};
  }
  return best;
}

PlanResult DwaPlanner::bestPath(const Costmap& map, const Grids& grids,
                                const MapGridBlocking& blocking, const Pose2D& start,
                                const Velocity& current, double plan_end_distance) {
  PlanResult result;
  const VelocityWindow window = computeWindow(current, params_, config(), plan_end_distance);
  sampleVelocities(window, params_, config(), samples_);
  const Choice choice =
      config().exhaustive_search
          ? searchExhaustive(map, grids, blocking, start, current, window, result.work)
          : searchPruned(map, grids, blocking, start, current, window, result.work);
  if (choice.cost >= 0) {
    state_.afterLegal(choice.sample.vx, choice.sample.vtheta, start, config());
    result.valid = true;
    result.cmd = {choice.sample.vx, choice.sample.vtheta};
    return result;
  }
  // Nothing legal: roll out escape_vel straight back, and back up even when the
  // footprint hits (ROS turns that rollout's -1 into a cost of 1).
  const Scored backup = scoreRollout(map, grids, start, current, config().escape_vel, 0.0);
  count(result.work, backup.steps);
  state_.afterEscape(backup.cost > -2.0, start, config());
  if (backup.cost <= -2.0) {
    result.reason = grids.path->seeded ? "no legal rollout, and backing up cannot reach the plan"
                                       : "global path does not enter the local costmap";
    return result;
  }
  result.valid = true;
  result.cmd = {config().escape_vel, 0.0};
  result.reason = "no legal rollout: backing up";
  return result;
}

PlanResult DwaPlanner::plan(const PlanningFrame& frame, const Pose2D& pose,
                            const Velocity& velocity) {
  PlanResult result;
  if (frame.costmap == nullptr) {
    result.reason = "no costmap";
    return result;
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta) ||
      !std::isfinite(velocity.v) || !std::isfinite(velocity.omega)) {
    result.reason = "pose or velocity is not finite";
    return result;
  }
  const Costmap& map = *frame.costmap;
  PlanSpan span;
  if (frame.path == nullptr || !localPlanSpan(*frame.path, pose.x, pose.y, map, span)) {
    result.reason = "global path does not pass within 1 m of the robot";
    return result;
  }
  obstacle_.setInflation(inflationFor(footprint_, params_, config(), map.resolution()));
  const Pose2D start{asRosFloat(pose.x), asRosFloat(pose.y), asRosAngle(pose.theta)};
  const Velocity current{asRosFloat(velocity.v), asRosAngle(velocity.omega)};
  const Point2 plan_end = (*frame.path)[span.last];
  const MapGridBlocking blocking(obstacle_.inflation());

  if (std::hypot(plan_end.x - pose.x, plan_end.y - pose.y) > config().xy_goal_tolerance) {
    const Grids grids = mapGrids(frame, span, start, blocking);
    return bestPath(map, grids, blocking, start, current,
                    std::hypot(plan_end.x - start.x, plan_end.y - start.y));
  }
  // At the goal's position: done when facing the heading of the plan's last point (the
  // goal's, for a plan given as positions only), else stop, then turn.
  const double goal_yaw = frame.headings != nullptr && frame.headings->size() > span.last
                              ? (*frame.headings)[span.last]
                              : frame.goal.theta;
  if (std::fabs(normalizeAngle(goal_yaw - pose.theta)) <= config().yaw_goal_tolerance) {
    rotating_to_goal_ = false;
    result.valid = true;
    result.goal_reached = true;
    result.reason = "goal reached";
    return result;
  }
  // TrajectoryPlannerROS runs findBestPath here for its grids; its command is dropped but
  // its work and its effect on the oscillation state are real.
  const Grids grids = mapGrids(frame, span, start, blocking);
  result = bestPath(map, grids, blocking, start, current,
                    std::hypot(plan_end.x - start.x, plan_end.y - start.y));
  result.valid = false;
  result.reason = "";
  Velocity cmd{0.0, 0.0};
  if (!rotating_to_goal_ && !standing(velocity, config())) {
    cmd = stoppingCommand(velocity, config());
  } else {
    rotating_to_goal_ = true;
    cmd = {0.0,
           goalRotation(pose.theta, velocity.omega, goal_yaw, params_.max_vel_theta, config())};
  }
  // checkTrajectory: the command's own rollout from the unrounded pose and odometry.
  const Scored check = scoreRollout(map, grids, pose, velocity, cmd.v, cmd.omega);
  count(result.work, check.steps);
  if (check.cost < 0) {
    result.cmd = {0.0, 0.0};
    result.reason = "at the goal position, but turning to its heading is not legal";
    return result;
  }
  result.valid = true;
  result.cmd = cmd;
  return result;
}

}  // namespace appld::dwa
