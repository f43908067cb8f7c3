// The cells base_local_planner's FootprintHelper::getFootprintCells gives for the
// footprint at a pose, with fill: the closed outline rasterised edge by edge (its own
// Bresenham), then each column filled between the two outline cells its sort happens to
// pair up. findBestPath flags these cells within_robot so that the path grid's search
// crosses them. Reproduced as written, quirks included: cells repeat, the fill of a
// column can stop short of its outline, and a vertex outside the map ends the walk
// early (the cells so far are returned, unfilled).
#pragma once

#include <vector>

#include "appld/costmap.hpp"
#include "appld/types.hpp"

namespace appld::dwa {

struct GridCell {
  int x, y;
};

// FootprintHelper::getLineCells: the cells of the line from (x0, y0) to (x1, y1).
APPLD_API void lineCells(int x0, int x1, int y0, int y1, std::vector<GridCell>& out);

// `polygon` in the body frame, `pose` as findBestPath has it (float-rounded).
APPLD_API std::vector<GridCell> footprintCells(const std::vector<Point2>& polygon,
                                               const Pose2D& pose, const Costmap& map);

}  // namespace appld::dwa
