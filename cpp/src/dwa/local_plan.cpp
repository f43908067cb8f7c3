#include "appld/dwa/local_plan.hpp"

#include <algorithm>

namespace appld::dwa {

bool localPlanSpan(const std::vector<Point2>& path, double x, double y, const Costmap& map,
                   PlanSpan& span) {
  const double half =
      std::max(map.width() * map.resolution() / 2.0, map.height() * map.resolution() / 2.0);
  const double limit = half * half;
  auto squared = [&](const Point2& p) {
    const double dx = x - p.x, dy = y - p.y;
    return dx * dx + dy * dy;
  };
  std::size_t i = 0;
  while (i < path.size() && squared(path[i]) > limit) ++i;
  if (i == path.size()) return false;
  // transformGlobalPlan appends a point before testing it, so the first point past the
  // limit is the plan's last. prunePlan erases leading points until one is within 1 m.
  std::size_t first = path.size();
  std::size_t last = i;
  for (; i < path.size(); ++i) {
    last = i;
    const double d = squared(path[i]);
    if (d < 1.0 && first == path.size()) first = i;
    if (d > limit) break;
  }
  if (first == path.size()) return false;
  span = {first, last};
  return true;
}

}  // namespace appld::dwa
