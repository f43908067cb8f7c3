"""The demonstrators: the human-like teleoperator and the planted planner run."""

import itertools

import numpy as np
import pytest

from appld.demonstration import ARRAYS
from appld.learn.replay import bc_loss
from appld.sim import PLANTED_DWA_PARAMS, DemonstrationFailed, human, make_world, planted, region_spans


@pytest.fixture(scope="module")
def human_demo(human_maze_demo):
    return human_maze_demo


@pytest.fixture(scope="module")
def planted_demo(maze):
    return planted(maze, PLANTED_DWA_PARAMS, planner="dwa", seed=0)


def _mean_speed(demo, span):
    t0, t1 = span
    keep = (demo.odom_times >= t0) & (demo.odom_times < t1)
    return float(demo.velocities[keep, 0].mean())


def test_human_completes_the_maze(maze, human_demo):
    d = human_demo
    assert 40.0 <= d.duration <= 90.0
    # stopped within 0.3 m of the goal, at rest
    assert np.hypot(*(d.poses[-1, :2] - np.asarray(maze.goal[:2]))) < 0.3
    assert abs(d.velocities[-1, 0]) < 0.05
    # every tick collision-free (re-checked on the recorded poses)
    from appld.native.simulator import Simulator

    sim = Simulator(maze)
    assert not any(sim.collides(p) for p in d.poses[::5])
    # regions visited in order, each once
    labels = d.region_labels
    order = [int(labels[0])] + [int(c) for a, c in itertools.pairwise(labels) if a != c]
    assert order == [0, 1, 2, 3]
    assert list(d.region_names) == maze.region_names()


def test_human_stream_layout(maze, human_demo):
    d = human_demo
    dt = 0.02
    np.testing.assert_allclose(d.odom_times, np.arange(len(d.odom_times)) * dt, atol=1e-12)
    np.testing.assert_array_equal(d.cmd_times, d.odom_times)
    np.testing.assert_allclose(d.scan_times, d.odom_times[::5][: len(d.scan_times)], atol=1e-12)
    assert d.scan_times[0] == 0.0 and len(d.scan_times) == (len(d.odom_times) + 4) // 5
    assert d.ranges.shape == (len(d.scan_times), 720)
    np.testing.assert_array_equal(d.goal, maze.goal)
    assert d.static_map is not None and d.static_map.occupancy.shape == maze.occupancy.shape


def test_human_speed_depends_on_the_region(human_demo):
    spans = region_spans(human_demo)
    speed = {name: _mean_speed(human_demo, span) for name, span in spans.items()}
    assert speed["corridor"] < 0.55
    assert speed["open"] > 2.5 * speed["corridor"]
    assert speed["curve"] > speed["obstacle"] > speed["corridor"]
    assert 1.1 <= speed["curve"] <= 1.7
    assert 0.5 <= speed["obstacle"] <= 1.1


def test_human_is_not_a_planner(human_demo):
    # noise, hesitations and the reaction delay: no planner θ reproduces it exactly
    assert bc_loss(human_demo, "dwa", None) > 0.01


def test_human_is_deterministic(maze, human_demo):
    again = human(maze, seed=0)
    for field in (*ARRAYS, "region_labels"):
        np.testing.assert_array_equal(getattr(again, field), getattr(human_demo, field), err_msg=field)
    other = human(maze, seed=1)
    assert len(other.cmd_times) != len(human_demo.cmd_times) or not np.array_equal(
        other.commands, human_demo.commands
    )


def test_human_bwi_hallway():
    world = make_world("bwi_hallway")
    d = human(world, seed=0)
    assert 27.0 <= d.duration <= 34.0
    cruise = d.velocities[(d.odom_times > 4.0) & (d.odom_times < d.duration - 4.0), 0]
    assert 0.35 <= cruise.mean() <= 0.45  # an office pace, below EXPERT's 0.5 m/s cap
    assert np.abs(d.velocities[:, 1]).max() < 0.3  # straight lines
    assert np.hypot(*(d.poses[-1, :2] - np.asarray(world.goal[:2]))) < 0.3
    assert d.ranges.shape[1] == 682


def test_human_time_limit_is_an_error(maze):
    with pytest.raises(DemonstrationFailed, match="within 5 s"):
        human(maze, seed=0, time_limit=5.0)


@pytest.mark.slow
def test_planted_replays_with_its_own_params(planted_demo):
    spans = region_spans(planted_demo)
    assert list(spans) == ["curve", "obstacle", "corridor", "open"]
    for name, span in spans.items():
        own = bc_loss(planted_demo, "dwa", PLANTED_DWA_PARAMS[name], segment=span)
        default = bc_loss(planted_demo, "dwa", None, segment=span)
        assert own < 1e-3, (name, own)
        assert default > max(0.01, 5 * own), (name, default)


def test_planted_params_are_distinct():
    table = PLANTED_DWA_PARAMS
    assert table["corridor"]["max_vel_x"] <= 0.35 < table["open"]["max_vel_x"]
    assert table["obstacle"]["vx_samples"] * table["obstacle"]["vtheta_samples"] > 6 * 20
    assert table["obstacle"]["occdist_scale"] > 0.1
    assert table["curve"]["pdist_scale"] >= 0.9
    assert table["corridor"]["vtheta_samples"] >= 40
    assert len({tuple(sorted(p.items())) for p in table.values()}) == 4


@pytest.mark.slow
def test_planted_bwi_hallway_eband():
    world = make_world("bwi_hallway")
    d = planted(world, None, planner="eband")
    assert np.hypot(*(d.poses[-1, :2] - np.asarray(world.goal[:2]))) < 0.4
    assert bc_loss(d, "eband", None) == pytest.approx(0.0, abs=1e-12)
    assert list(np.unique(d.region_labels)) == [0]


def test_planted_bad_input(maze):
    with pytest.raises(ValueError, match="unknown regions"):
        planted(maze, {"kitchen": {}})
    with pytest.raises(ValueError, match="unknown dwa parameter"):
        planted(maze, {"curve": {"max_speed": 1.0}})
    with pytest.raises(TypeError):
        planted("jackal_maze")
