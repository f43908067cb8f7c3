"""The log-odds occupancy grid of a demonstration's scans (the C++ ``OccupancyGrid``): the
global map replay plans on when a demonstration has no static map, and a map of where the
demonstrator drove for any demonstration.

Every scan is integrated at its replay pose (the newest odometry pose at or before it): a
cell a return ends in gains ``l_occ``, a cell a beam passes through ``l_free`` (a cell
changes once per scan, and a hit beats a pass in the same scan), clamped to
[``l_min``, ``l_max``]. The trinary map is map_server's: occupied (100) above
``occupied_thresh``, free (0) below ``free_thresh``, unknown (255) otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from appld.demonstration import StaticMap
from appld.native.binding import array_ptr, c_default, check, ffi, lib
from appld.native.demo import c_demo


def _default(name):
    return c_default("appld_occupancy_options", "appld_occupancy_options_default", name)


@dataclass(frozen=True)
class OccupancyOptions:
    """The grid's settings; the defaults are the C library's
    (``appld_occupancy_options_default``): 0.05 m cells reaching 6 m past every pose and
    the goal, l_occ = log(0.7/0.3), l_free = log(0.4/0.6), clamped to [-2, 3.5], and
    map_server's thresholds 0.65 and 0.196."""

    resolution: float = _default("resolution")
    margin: float = _default("margin")
    l_occ: float = _default("l_occ")
    l_free: float = _default("l_free")
    l_min: float = _default("l_min")
    l_max: float = _default("l_max")
    occupied_thresh: float = _default("occupied_thresh")
    free_thresh: float = _default("free_thresh")

    def _c(self):
        c = ffi.new("appld_occupancy_options *")
        for f in fields(self):
            setattr(c, f.name, float(getattr(self, f.name)))
        return c


@dataclass(frozen=True, eq=False)
class OccupancyGrid:
    """A built grid: ``log_odds`` (H × W float32, 0 where never observed) and its trinary
    ``occupancy`` (H × W uint8: 0 free, 100 occupied, 255 unknown); row index is y and
    ``origin`` is the world (x, y) of cell (0, 0)'s outer corner, as in `StaticMap`."""

    log_odds: np.ndarray
    occupancy: np.ndarray
    resolution: float
    origin: np.ndarray
    options: OccupancyOptions

    def to_static_map(self) -> StaticMap:
        return StaticMap(occupancy=self.occupancy, map_resolution=self.resolution, map_origin=self.origin)


def occupancy_grid(demo, options: OccupancyOptions | None = None, **overrides) -> OccupancyGrid:
    """The occupancy grid of `demo`'s scans (its static map, if any, is not used), with
    `options` (default: the C library's) changed by `overrides` (e.g. ``resolution=0.1``).
    Bad settings raise ValueError naming the setting."""
    options = replace(options or OccupancyOptions(), **overrides)
    c, _keep = c_demo(demo)
    out = ffi.new("appld_occupancy **")
    check(lib().appld_occupancy_create(c, options._c(), out))
    handle = ffi.gc(out[0], lib().appld_occupancy_destroy)
    width, height = ffi.new("int32_t *"), ffi.new("int32_t *")
    resolution, ox, oy = ffi.new("double *"), ffi.new("double *"), ffi.new("double *")
    check(lib().appld_occupancy_geometry(handle, width, height, resolution, ox, oy))
    shape = (int(height[0]), int(width[0]))
    log_odds = np.empty(shape, np.float32)
    occupancy = np.empty(shape, np.uint8)
    check(lib().appld_occupancy_log_odds(handle, array_ptr(log_odds, "log_odds", np.float32), log_odds.size))
    check(lib().appld_occupancy_trinary(handle, array_ptr(occupancy, "occupancy", np.uint8), occupancy.size))
    origin = np.array([ox[0], oy[0]])
    for a in (log_odds, occupancy, origin):
        a.flags.writeable = False
    return OccupancyGrid(
        log_odds=log_odds,
        occupancy=occupancy,
        resolution=float(resolution[0]),
        origin=origin,
        options=options,
    )


def occupancy_map(demo, options: OccupancyOptions | None = None, **overrides) -> StaticMap:
    """The trinary map (0 free, 100 occupied, 255 unknown) of :func:`occupancy_grid`."""
    return occupancy_grid(demo, options, **overrides).to_static_map()
