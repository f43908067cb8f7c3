#include "appld/dwb/path_dist_critic.hpp"

namespace appld::dwb {

bool PathDistCritic::prepare(const CriticInputs& in) {
  const Costmap& map = *in.costmap;
  clear(map);
  bool started = false;
  for (const Point2& p : adjustPlanResolution(*in.plan, map.resolution())) {
    int cx, cy;
    if (map.worldToCell(p.x, p.y, cx, cy)) {
      addSeed(cx, cy);
      started = true;
    } else if (started) {
      break;
    }
  }
  if (!started) return false;
  propagate();
  return true;
}

}  // namespace appld::dwb
