#include "appld/cycle.hpp"

#include <algorithm>
#include <cmath>

#include "appld/global_planner.hpp"

namespace appld {

namespace {

bool finitePose(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

}  // namespace

std::vector<Point2> localGlobalPath(const Costmap& map, const Pose2D& pose, const Pose2D& goal,
                                    double inscribed_radius) {
  const double res = map.resolution();
  const double margin = 1.5 * res;
  const double lo_x = map.origin().x + margin, hi_x = map.origin().x + map.width() * res - margin;
  const double lo_y = map.origin().y + margin, hi_y = map.origin().y + map.height() * res - margin;
  Point2 target{goal.x, goal.y};
  if (target.x < lo_x || target.x > hi_x || target.y < lo_y || target.y > hi_y) {
    // Walk back along the straight line from the goal until inside the window.
    const double dx = goal.x - pose.x, dy = goal.y - pose.y;
    double t = 1.0;
    auto scale_into = [&](double from, double delta, double lo, double hi) {
      if (delta > 0 && from + t * delta > hi) t = (hi - from) / delta;
      if (delta < 0 && from + t * delta < lo) t = (lo - from) / delta;
    };
    scale_into(pose.x, dx, lo_x, hi_x);
    scale_into(pose.y, dy, lo_y, hi_y);
    t = std::max(0.0, t);
    target = {pose.x + t * dx, pose.y + t * dy};
  }
  GlobalPlannerConfig config;
  config.inflation.inscribed_radius = inscribed_radius;
  return planGlobalPath(map, {pose.x, pose.y}, target, config);
}

PlanResult planFromScan(LocalPlanner& planner, const LaserScan& scan, const Pose2D& pose,
                        const Velocity& velocity, const Pose2D& goal,
                        const std::vector<Point2>* path, const CostmapConfig& costmap) {
  if (!finitePose(pose)) throw Error("pose is not finite");
  if (!finitePose(goal)) throw Error("goal is not finite");
  if (!std::isfinite(velocity.v) || !std::isfinite(velocity.omega))
    throw Error("velocity is not finite");
  const Costmap map = costmapFromScan(scan, pose, costmap);
  const double r_in = planner.footprint().inscribedRadius();
  std::vector<Point2> planned;
  if (path == nullptr || path->empty()) {
    planned = localGlobalPath(map, pose, goal, r_in);
    path = &planned;
  }
  const PathDistanceMaps maps = computePathDistanceMaps(map, *path, r_in);
  PlanningFrame frame;
  frame.costmap = &map;
  frame.maps = &maps;
  frame.path = path;
  frame.goal = goal;
  return planner.plan(frame, pose, velocity);
}

}  // namespace appld
