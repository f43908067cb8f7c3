#include "appld/dwa/local_plan.hpp"

#include <algorithm>

namespace appld::dwa {

bool localPlanEnd(const std::vector<Point2>& path, double x, double y, const Costmap& map,
                  Point2& end) {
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
  // limit is the plan's last.
  bool near = false;
  std::size_t last = i;
  for (; i < path.size(); ++i) {
    last = i;
    const double d = squared(path[i]);
    if (d < 1.0) near = true;
    if (d > limit) break;
  }
  if (!near) return false;
  end = path[last];
  return true;
}

}  // namespace appld::dwa
