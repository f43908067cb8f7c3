// Small hand-built scenes shared by the planner tests.
#pragma once

#include <functional>
#include <vector>

#include "appld/costmap.hpp"
#include "appld/local_planner.hpp"
#include "appld/path_distance_map.hpp"

namespace scenes {

// A 10 m x 10 m local costmap at 0.05 m centred on (0, 0) whose lethal cells are
// those for which `lethal(x, y)` holds at the cell centre.
inline appld::Costmap costmap(const std::function<bool(double, double)>& lethal) {
  const int n = 200;
  std::vector<std::uint8_t> cells(n * n, 0);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      cells[y * n + x] = lethal(-5.0 + (x + 0.5) * 0.05, -5.0 + (y + 0.5) * 0.05) ? 1 : 0;
  return appld::Costmap(cells, n, n, 0.05, {-5.0, -5.0});
}

// Everything a planner needs for one cycle toward `goal` along a straight path (the
// DWA builds its MapGrid grids itself: no cache).
struct Frame {
  appld::Costmap map;
  std::vector<appld::Point2> path;
  appld::Pose2D goal;

  Frame(appld::Costmap m, appld::Point2 from, appld::Pose2D g) : map(std::move(m)), goal(g) {
    path = {from, {g.x, g.y}};
  }
  appld::PlanningFrame view() const {
    appld::PlanningFrame f;
    f.costmap = &map;
    f.path = &path;
    f.goal = goal;
    return f;
  }
};

}  // namespace scenes
