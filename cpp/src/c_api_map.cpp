// The C ABI of the occupancy grid built from a demonstration's scans.
#include <algorithm>
#include <string>

#include "appld/occupancy_grid.hpp"
#include "c_api_support.hpp"
#include "c_api_types.hpp"

struct appld_occupancy {
  appld::OccupancyGrid grid;
};

using appld::capi::guarded;
using appld::capi::requireNonNull;

namespace {

template <typename C, typename Cpp, typename Copy>
void occupancyOptionFields(C& c, Cpp& cpp, Copy copy) {
  copy(c.resolution, cpp.resolution);
  copy(c.margin, cpp.margin);
  copy(c.l_occ, cpp.l_occ);
  copy(c.l_free, cpp.l_free);
  copy(c.l_min, cpp.l_min);
  copy(c.l_max, cpp.l_max);
  copy(c.occupied_thresh, cpp.occupied_thresh);
  copy(c.free_thresh, cpp.free_thresh);
}

void requireCells(const appld_occupancy* grid, const void* out, std::int64_t n) {
  requireNonNull(grid, "grid");
  requireNonNull(out, "out");
  const std::int64_t cells = static_cast<std::int64_t>(grid->grid.width()) * grid->grid.height();
  if (n != cells) {
    throw appld::Error("occupancy grid: out holds " + std::to_string(n) + " cells, the grid " +
                       std::to_string(cells));
  }
}

}  // namespace

extern "C" {

void appld_occupancy_options_default(appld_occupancy_options* out) {
  if (out == nullptr) return;
  const appld::OccupancyOptions d;
  occupancyOptionFields(*out, d, appld::capi::copyToC);
}

int appld_occupancy_create(const appld_demo* demo, const appld_occupancy_options* options,
                           appld_occupancy** out) {
  return guarded([&] {
    requireNonNull(demo, "demo");
    requireNonNull(out, "out");
    appld::OccupancyOptions o;
    if (options != nullptr) occupancyOptionFields(*options, o, appld::capi::copyFromC);
    *out = new appld_occupancy{appld::occupancyGridOf(appld::capi::readDemo(*demo), o)};
  });
}

void appld_occupancy_destroy(appld_occupancy* grid) { delete grid; }

int appld_occupancy_geometry(const appld_occupancy* grid, int32_t* width_out, int32_t* height_out,
                             double* resolution_out, double* origin_x_out, double* origin_y_out) {
  return guarded([&] {
    requireNonNull(grid, "grid");
    const appld::OccupancyGrid& g = grid->grid;
    if (width_out) *width_out = g.width();
    if (height_out) *height_out = g.height();
    if (resolution_out) *resolution_out = g.resolution();
    if (origin_x_out) *origin_x_out = g.origin().x;
    if (origin_y_out) *origin_y_out = g.origin().y;
  });
}

int appld_occupancy_trinary(const appld_occupancy* grid, uint8_t* out, int64_t n) {
  return guarded([&] {
    requireCells(grid, out, n);
    const std::vector<std::uint8_t> cells = grid->grid.trinary();
    std::copy(cells.begin(), cells.end(), out);
  });
}

int appld_occupancy_log_odds(const appld_occupancy* grid, float* out, int64_t n) {
  return guarded([&] {
    requireCells(grid, out, n);
    std::copy(grid->grid.logOdds().begin(), grid->grid.logOdds().end(), out);
  });
}

}  // extern "C"
