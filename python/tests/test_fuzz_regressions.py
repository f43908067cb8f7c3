"""Minimal inputs that tools/fuzz/ found crashing the process, kept so they stay fixed."""

import numpy as np
import pytest

from appld import Demonstration
from appld.native.planning import LaserScan, LocalPlanner, World


def test_dwa_rollout_from_a_huge_velocity_does_not_index_out_of_the_costmap():
    # fuzz_planner_arrays: the rollout's poses overflowed to NaN, whose cast to a cell index
    # was undefined and read outside the distance field (a segfault in RolloutScreener).
    scan = LaserScan(np.full(30, 2.0), -1.6459104047450443e308, 1e300, 0.0, -5.389185140527258e306)
    v, omega = LocalPlanner(kind="dwa").plan(
        scan, (-1.0, -1.4016900056210484, -1e300), (-1.327422731529781e308, 5e-324), (-5.0, -5.0, -5.0)
    )
    assert np.isfinite(v) and np.isfinite(omega)


def test_a_zip_asking_for_an_unknown_extract_version_is_a_value_error(curve_demo, tmp_path):
    # fuzz_demo_load: zipfile raised NotImplementedError ("zip file version 23.6") from load.
    path = tmp_path / "demo.npz"
    curve_demo.save(path)
    data = bytearray(path.read_bytes())
    entry = data.index(b"PK\x01\x02")
    data[entry + 6 : entry + 8] = (236).to_bytes(2, "little")
    path.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="not a readable demonstration"):
        Demonstration.load(path)


def test_a_zip_entry_flagged_as_encrypted_is_a_value_error(curve_demo, tmp_path):
    # fuzz_demo_load: zipfile raised RuntimeError ("... is encrypted, password required").
    path = tmp_path / "demo.npz"
    curve_demo.save(path)
    data = bytearray(path.read_bytes())
    entry = data.index(b"PK\x01\x02")
    data[entry + 8] |= 0x01
    path.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="not a readable demonstration"):
        Demonstration.load(path)


@pytest.mark.parametrize("origin", [(), (1.0,), (np.nan, 0.0)])
def test_a_world_origin_that_is_not_two_finite_numbers_is_a_value_error(origin):
    # fuzz_planner_arrays: World((...), origin=()) raised IndexError.
    with pytest.raises(ValueError, match="origin"):
        World(np.zeros((3, 3), np.uint8), 0.05, origin)


@pytest.mark.parametrize("resolution", [1e-300, 1e-5, 1e300, np.nan])
def test_a_grid_resolution_outside_the_bounds_is_a_value_error_not_a_hang(resolution):
    # A 4 x 4 costmap at 1e-300 m per cell: plan_costmap never returned (the inflation
    # radius in cells overflowed int and the blocked-cell search ran on for ever).
    path = np.array([[0.0, 0.0], [1.0, 1.0]])
    grid = np.zeros((4, 4))
    for kind in ("dwa", "eband"):
        with pytest.raises(ValueError, match="resolution"):
            LocalPlanner(kind=kind).plan_costmap(grid, resolution, (0, 0), (0, 0, 0), (0, 0), path)
    with pytest.raises(ValueError, match="resolution"):
        World(np.zeros((4, 4), np.uint8), resolution)


@pytest.mark.parametrize("kind", ["dwa", "eband", "dwb"])
def test_a_pose_too_far_from_the_origin_is_a_value_error_not_an_overflow(kind):
    # test_properties under UBSan: the rolling window's cell index of x = 1e300 overflowed
    # a long (signed overflow, undefined) while the window rolled.
    scan = LaserScan(np.full(30, 2.0), -1.5, 0.1, 0.1, 30.0)
    with pytest.raises(ValueError, match="2\\^40 cells"):
        LocalPlanner(kind=kind).plan(scan, (1e300, 0.0, 0.0), (0.0, 0.0), (1e300 + 1.0, 0.0, 0.0))
