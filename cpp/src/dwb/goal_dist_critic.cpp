#include "appld/dwb/goal_dist_critic.hpp"

namespace appld::dwb {

bool GoalDistCritic::prepare(const CriticInputs& in) {
  clear(*in.costmap);
  return prepareWith(*in.plan);
}

bool GoalDistCritic::prepareWith(const std::vector<Point2>& plan) {
  const Costmap& map = *map_;
  bool started = false;
  int gx = 0, gy = 0;
  for (const Point2& p : adjustPlanResolution(plan, map.resolution())) {
    int cx, cy;
    if (map.worldToCell(p.x, p.y, cx, cy)) {
      gx = cx;
      gy = cy;
      started = true;
    } else if (started) {
      break;
    }
  }
  if (!started) return false;
  addSeed(gx, gy);
  propagate();
  return true;
}

}  // namespace appld::dwb
