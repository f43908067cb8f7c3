import math

import numpy as np
import pytest

import appld


def open_world():
    grid = np.zeros((200, 200), dtype=np.uint8)
    return appld.World(grid, 0.05, (-5.0, -5.0))


def test_spec_read_from_cpp():
    spec = appld.planner_spec("dwa")
    assert [p.name for p in spec] == [
        "max_vel_x",
        "max_vel_theta",
        "vx_samples",
        "vtheta_samples",
        "occdist_scale",
        "pdist_scale",
        "gdist_scale",
        "inflation_radius",
    ]
    assert spec[2].integer and spec[2].lower == 3 and spec[2].upper == 20
    assert [p.default for p in spec] == [0.5, 1.57, 6, 20, 0.1, 0.75, 1.0, 0.30]
    assert "dwa" in appld.planner_kinds()


def test_unknown_planner_kind():
    with pytest.raises(ValueError, match="unknown planner 'teb'"):
        appld.planner_spec("teb")


def test_scan_sees_wall_at_known_distance():
    grid = np.zeros((200, 200), dtype=np.uint8)
    grid[:, 140] = 1  # wall at x = 7.0 m with origin 0
    world = appld.World(grid, 0.05, (0.0, 0.0))
    scan = world.scan((5.0, 5.0, 0.0), appld.LidarConfig(noise_std=0.0))
    assert scan.ranges.shape == (720,)
    assert scan.ranges[360] == pytest.approx(2.0, abs=0.06)
    short = world.scan((5.0, 5.0, 0.0), appld.LidarConfig(noise_std=0.0, range_max=1.0))
    assert np.isinf(short.ranges[360])


def test_dwa_open_space_forward():
    world = open_world()
    planner = appld.DwaPlanner()
    v, w = planner.plan(world.scan((0, 0, 0)), (0, 0, 0), (0.5, 0.0), (4.0, 0.0, 0.0))
    assert v == pytest.approx(0.5)
    assert w == pytest.approx(0.0)
    assert planner.last_result["work"]["rollouts"] == 6 * 20 + 20


def test_dwa_params_dict_and_bounds():
    planner = appld.DwaPlanner({"max_vel_x": 1.5, "vx_samples": 10})
    assert planner.params["max_vel_x"] == 1.5 and planner.params["vx_samples"] == 10
    with pytest.raises(ValueError, match="max_vel_x"):
        planner.set_params({"max_vel_x": 3.0})
    with pytest.raises(ValueError, match="unknown dwa parameter 'max_speed'"):
        appld.DwaPlanner({"max_speed": 1.0})
    with pytest.raises(ValueError, match="integer"):
        appld.DwaPlanner({"vx_samples": 6.5})


@pytest.mark.parametrize("pose", [(math.nan, 0, 0), (0, 0, math.inf)])
def test_nan_pose_is_a_clear_error(pose):
    scan = open_world().scan((0, 0, 0))
    with pytest.raises(ValueError, match="pose must be finite"):
        appld.DwaPlanner().plan(scan, pose, (0, 0), (4, 0, 0))


def test_wrong_length_ranges():
    with pytest.raises(ValueError, match="720 beams"):
        appld.DwaPlanner().plan(np.full(100, np.inf), (0, 0, 0), (0, 0), (4, 0, 0))


def test_float32_and_non_contiguous_ranges_rejected():
    scan = open_world().scan((0, 0, 0))
    f32 = appld.LaserScan(
        scan.ranges.astype(np.float32), scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max
    )
    with pytest.raises(TypeError, match="float64"):
        appld.DwaPlanner().plan(f32, (0, 0, 0), (0, 0), (4, 0, 0))
    strided = np.repeat(scan.ranges, 2)[::2]
    assert not strided.flags.c_contiguous
    bad = appld.LaserScan(strided, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max)
    with pytest.raises(TypeError, match="contiguous"):
        appld.DwaPlanner().plan(bad, (0, 0, 0), (0, 0), (4, 0, 0))


def test_unreachable_goal_message_from_c():
    # A closed ring around the robot, inside the costmap's marking range.
    grid = np.zeros((200, 200), dtype=np.uint8)
    yy, xx = np.mgrid[0:200, 0:200]
    r = np.hypot((xx + 0.5) * 0.05 - 5.0, (yy + 0.5) * 0.05 - 5.0)
    grid[(r > 1.5) & (r < 1.6)] = 1
    world = appld.World(grid, 0.05, (-5.0, -5.0))
    scan = world.scan((0, 0, 0), appld.LidarConfig(fov=2 * math.pi * 0.999, noise_std=0.0))
    with pytest.raises(ValueError, match="unreachable"):
        appld.DwaPlanner().plan(scan, (0, 0, 0), (0, 0), (4, 0, 0))


def test_one_version_for_library_and_package():
    from importlib import metadata

    from appld.native.binding import ffi, lib

    library = ffi.string(lib().appld_version()).decode()
    assert library.count(".") == 2 and all(p.isdigit() for p in library.split("."))
    try:
        installed = metadata.version("appld")
    except metadata.PackageNotFoundError:
        pytest.skip("the package is not installed (a source checkout on PYTHONPATH)")
    assert installed == library == appld.__version__


def test_settings_defaults_come_from_the_library():
    from appld.native.binding import struct_defaults
    from appld.native.simulator import RunConfig

    lidar = appld.LidarConfig()
    assert (lidar.beams, lidar.range_max) == (720, 30.0)
    assert lidar.angle_min == pytest.approx(-0.75 * np.pi) and lidar.angle_increment * 719 == pytest.approx(
        1.5 * np.pi
    )
    assert (
        RunConfig().epsilon
        == struct_defaults("appld_replay_options", "appld_replay_options_default")["epsilon"]
    )
    assert (RunConfig().epsilon, RunConfig().controller_frequency, RunConfig().odom_rate) == (
        0.25,
        20.0,
        50.0,
    )


def test_plan_costmap_drives_toward_the_plan_and_names_bad_input():
    lethal = np.zeros((100, 100), dtype=np.uint8)
    lethal[:, 80] = 254  # a wall 1.5 m ahead of the robot at the grid's centre
    planner = appld.DwaPlanner()
    path = np.array([[0.0, 0.0], [1.0, 0.0]])
    v, omega = planner.plan_costmap(lethal, 0.05, (-2.5, -2.5), (0.0, 0.0, 0.0), (0.0, 0.0), path)
    assert planner.last_result["valid"] and v > 0.0
    with_yaw = np.column_stack([path, np.zeros(2)])
    assert appld.DwaPlanner().plan_costmap(lethal, 0.05, (-2.5, -2.5), (0, 0, 0), (0, 0), with_yaw) == (
        v,
        omega,
    )
    with pytest.raises(ValueError, match="no plan point"):
        planner.plan_costmap(lethal, 0.05, (-2.5, -2.5), (0, 0, 0), (0, 0), [[10.0, 10.0]])
    with pytest.raises(ValueError, match="path"):
        planner.plan_costmap(lethal, 0.05, (-2.5, -2.5), (0, 0, 0), (0, 0), np.zeros((2, 4)))
    with pytest.raises(ValueError, match="resolution"):
        planner.plan_costmap(lethal, -0.05, (-2.5, -2.5), (0, 0, 0), (0, 0), path)
    with pytest.raises(ValueError, match="lethal"):
        planner.plan_costmap(np.zeros(5), 0.05, (-2.5, -2.5), (0, 0, 0), (0, 0), path)
