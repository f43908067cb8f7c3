#include "appld/cycle.hpp"

#include <algorithm>
#include <cmath>
#include <string>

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

namespace {

PlanResult planOn(LocalPlanner& planner, const Costmap& map, const Pose2D& pose,
                  const Velocity& velocity, const Pose2D& goal, const std::vector<Point2>& path,
                  const std::vector<double>* headings = nullptr) {
  PlanningFrame frame;
  frame.costmap = &map;
  frame.path = &path;
  frame.headings = headings;
  frame.goal = goal;
  return planner.plan(frame, pose, velocity);
}

void checkInputs(const Pose2D& pose, const Velocity& velocity) {
  if (!finitePose(pose)) throw Error("pose is not finite");
  if (!std::isfinite(velocity.v) || !std::isfinite(velocity.omega))
    throw Error("velocity is not finite");
}

}  // namespace

PlanResult planFromCostmap(LocalPlanner& planner, const Costmap& map, const Pose2D& pose,
                           const Velocity& velocity, const std::vector<Point2>& path,
                           const std::vector<double>& headings) {
  checkInputs(pose, velocity);
  if (!headings.empty() && headings.size() != path.size())
    throw Error("the plan has " + std::to_string(path.size()) + " points but " +
                std::to_string(headings.size()) + " headings");
  int last = -1;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!std::isfinite(path[i].x) || !std::isfinite(path[i].y) ||
        (!headings.empty() && !std::isfinite(headings[i])))
      throw Error("plan point " + std::to_string(i) + " is not finite");
    int cx = 0, cy = 0;
    if (map.worldToCell(path[i].x, path[i].y, cx, cy)) last = static_cast<int>(i);
  }
  if (last < 0) throw Error("no plan point lies inside the costmap");
  Pose2D goal{path[last].x, path[last].y, pose.theta};
  if (!headings.empty()) {
    goal.theta = headings[last];
  } else if (last > 0) {
    goal.theta = std::atan2(path[last].y - path[last - 1].y, path[last].x - path[last - 1].x);
  }
  return planOn(planner, map, pose, velocity, goal, path, &headings);
}

PlanResult planFromScan(LocalPlanner& planner, const LaserScan& scan, const Pose2D& pose,
                        const Velocity& velocity, const Pose2D& goal,
                        const std::vector<Point2>* path, const CostmapConfig& costmap) {
  checkInputs(pose, velocity);
  if (!finitePose(goal)) throw Error("goal is not finite");
  const Costmap map = costmapFromScan(scan, pose, costmap);
  const double r_in = planner.footprint().inscribedRadius();
  std::vector<Point2> planned;
  if (path == nullptr || path->empty()) {
    planned = localGlobalPath(map, pose, goal, r_in);
    path = &planned;
  }
  return planOn(planner, map, pose, velocity, goal, *path);
}

}  // namespace appld
