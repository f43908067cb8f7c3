"""Small, deterministic inputs the fuzz targets build their seed corpora from: everything
comes from the project's own simulator, no outside data."""

import functools

import numpy as np


@functools.cache
def short_demo(beams: int = 720):
    """Two seconds of the human-like demonstrator in the maze, with every
    ``720 // beams``-th beam kept (fewer beams: smaller files, faster executions)."""
    from appld import Demonstration
    from appld.sim import human, make_world

    demo = human(make_world("jackal_maze", 0), seed=0).slice(0, 2)
    step = 720 // beams
    return Demonstration(
        scan_times=demo.scan_times,
        ranges=np.ascontiguousarray(demo.ranges[:, ::step]),
        angle_min=demo.angle_min,
        angle_increment=demo.angle_increment * step,
        range_min=demo.range_min,
        range_max=demo.range_max,
        odom_times=demo.odom_times,
        poses=demo.poses,
        velocities=demo.velocities,
        cmd_times=demo.cmd_times,
        commands=demo.commands,
        goal=demo.goal,
        meta={"source": "appld.sim.human seed 0"},
    )
