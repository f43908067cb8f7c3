"""Shared fixtures. Two tiers: every test runs in CI; closed-loop runs and whole tunes are
marked ``slow`` (``pytest -m "not slow"`` is the quick tier)."""

import pathlib

import pytest

import appld
from appld.native.simulator import RunConfig, Simulator
from appld.sim import human, make_world

ROOT = pathlib.Path(__file__).resolve().parents[2]

CURVE_THETA = {
    "max_vel_x": 1.0,
    "max_vel_theta": 1.2,
    "vx_samples": 5,
    "vtheta_samples": 12,
    "occdist_scale": 0.05,
    "pdist_scale": 0.9,
    "gdist_scale": 0.6,
    "inflation_radius": 0.2,
}
"""A DWA θ, not the defaults, that drives the maze's curvy pathway."""


@pytest.fixture(scope="session")
def repo_root():
    return ROOT


@pytest.fixture(scope="session")
def maze():
    """The jackal_maze world of seed 0."""
    return make_world("jackal_maze", 0)


@pytest.fixture(scope="session")
def curve_theta():
    return dict(CURVE_THETA)


@pytest.fixture(scope="session")
def curve_demo(maze):
    """14 s of the DWA driving the maze's curvy pathway with CURVE_THETA (replaying it
    with CURVE_THETA gives loss 0)."""
    curve = maze.regions[0]
    run = Simulator(maze).run(
        appld.DwaPlanner(CURVE_THETA), curve.start, curve.goal, RunConfig(time_limit=14.0)
    )
    assert run.outcome in ("success", "timeout")
    return run.to_demonstration()


@pytest.fixture(scope="session")
def human_maze_demo(maze):
    """The human-like demonstrator's 57 s through the maze (seed 0)."""
    return human(maze, seed=0)


def halves(demo):
    """A segmenter: the demonstration cut in two equal halves."""
    t0, t1 = demo.scan_times[0], demo.cmd_times[-1] + 0.01
    mid = 0.5 * (t0 + t1)
    return [(t0, mid), (mid, t1)]


@pytest.fixture(scope="session")
def two_halves():
    return halves


def with_fields(demo, **changes):
    """`demo`'s recorded streams and goal (no static map, labels or metadata) as a new
    Demonstration, with `changes` replacing fields."""
    fields = dict(
        scan_times=demo.scan_times,
        ranges=demo.ranges,
        angle_min=demo.angle_min,
        angle_increment=demo.angle_increment,
        range_min=demo.range_min,
        range_max=demo.range_max,
        odom_times=demo.odom_times,
        poses=demo.poses,
        velocities=demo.velocities,
        cmd_times=demo.cmd_times,
        commands=demo.commands,
        goal=demo.goal,
    )
    fields.update(changes)
    return appld.Demonstration(**fields)
