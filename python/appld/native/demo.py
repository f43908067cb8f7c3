"""A `Demonstration` as the C library's ``appld_demo`` struct, which the replay cache and
the occupancy grid both read; its pointers view the demonstration's own arrays."""

from __future__ import annotations

import functools

import numpy as np

from appld.native.binding import array_ptr, ffi, lib


@functools.cache
def demo_limits() -> tuple[float, int, int]:
    """The C library's bounds on a demonstration (``appld_demo_limits``): seconds from the
    first to the last stamp, beams per scan, samples per stream."""
    duration, beams, samples = ffi.new("double *"), ffi.new("int32_t *"), ffi.new("int64_t *")
    lib().appld_demo_limits(duration, beams, samples)
    return float(duration[0]), int(beams[0]), int(samples[0])


@functools.cache
def grid_limits() -> tuple[float, float, int]:
    """The C library's bounds on a grid (``appld_grid_limits``): the finest and the coarsest
    resolution in metres per cell, and the most cells."""
    finest, coarsest, cells = ffi.new("double *"), ffi.new("double *"), ffi.new("int64_t *")
    lib().appld_grid_limits(finest, coarsest, cells)
    return float(finest[0]), float(coarsest[0]), int(cells[0])


def c_demo(demo):
    """The ``appld_demo *`` of `demo`, and the arrays its pointers point into: keep that
    list alive for as long as the struct is used (the C calls copy what they keep)."""
    keep = []

    def ptr(array, name, dtype=np.float64):
        array = np.ascontiguousarray(array, dtype=dtype)
        keep.append(array)
        return array_ptr(array, name, dtype)

    c = ffi.new("appld_demo *")
    c.scan_times, c.n_scans = ptr(demo.scan_times, "scan_times"), len(demo.scan_times)
    c.ranges, c.beams = ptr(demo.ranges, "ranges"), demo.ranges.shape[1]
    c.angle_min, c.angle_increment = demo.angle_min, demo.angle_increment
    c.range_min, c.range_max = demo.range_min, demo.range_max
    c.odom_times, c.n_odom = ptr(demo.odom_times, "odom_times"), len(demo.odom_times)
    c.poses, c.velocities = ptr(demo.poses, "poses"), ptr(demo.velocities, "velocities")
    c.cmd_times, c.n_cmds = ptr(demo.cmd_times, "cmd_times"), len(demo.cmd_times)
    c.commands = ptr(demo.commands, "commands")
    c.goal3 = ptr(demo.goal, "goal")
    if demo.static_map is not None:
        m = demo.static_map
        c.map = ptr(m.occupancy, "static map", np.uint8)
        c.map_height, c.map_width = m.occupancy.shape
        c.map_resolution = m.map_resolution
        c.map_origin_x, c.map_origin_y = float(m.map_origin[0]), float(m.map_origin[1])
    return c, keep
