"""Bags as real robots record them: an offset laser, keyboard teleop, idle time, other clocks.

Every bag is made here from a simulated drive (appld.sim.human in jackal_maze): the laser
scans of a mounted laser are ray cast by the simulator from the laser's own pose.
"""

import math

import numpy as np
import pytest
from conftest import with_fields

from appld.demonstration import Demonstration
from appld.io import read_bag, write_bag
from appld.io.mount import chain, mount_summary, planar_pose, scans_in_base_frame, transform_matrix
from appld.io.teleop import hold_commands
from appld.native.simulator import Simulator
from appld.sim import human, make_world

BACKWARD = (-0.1, 0.0, math.pi)  # 0.1 m behind the base, facing backwards
ROBOT_RADIUS = 0.15  # metres kept clear around the base: inside the Jackal's 0.21 × 0.165 half-body


@pytest.fixture(scope="module")
def world():
    return make_world("jackal_maze", 0)


@pytest.fixture(scope="module")
def drive(world):
    return human(world, seed=0)


def pose_at(demo, t):
    i = np.clip(np.searchsorted(demo.odom_times, t), 0, len(demo.odom_times) - 1)
    return demo.poses[i]


def mounted_scans(world, demo, mount):
    """The scans a laser at ``mount`` (x, y, yaw in the base frame) sees along the drive."""
    sim = Simulator(world)
    x, y, yaw = mount
    ranges = np.empty_like(demo.ranges)
    for i, t in enumerate(demo.scan_times):
        px, py, pyaw = pose_at(demo, t)
        c, s = math.cos(pyaw), math.sin(pyaw)
        sim.reset((px + c * x - s * y, py + s * x + c * y, pyaw + yaw))
        ranges[i] = sim.scan(seed=i)
    return ranges


def end_points(demo):
    """World (x, y) of every return, placed by the odometry pose at the scan's time."""
    poses = np.array([pose_at(demo, t) for t in demo.scan_times])
    bearing = poses[:, 2:3] + demo.angles[None, :]
    finite = np.isfinite(demo.ranges)
    r = np.where(finite, demo.ranges, 0.0)
    return poses, (poses[:, 0:1] + r * np.cos(bearing))[finite], (poses[:, 1:2] + r * np.sin(bearing))[finite]


def own_cell_free(demo, cell=0.05):
    """Fraction of scan frames whose robot disc (ROBOT_RADIUS) holds no return of any scan:
    mis-mounted scans map walls where the robot drives."""
    poses, x, y = end_points(demo)
    hits = set(zip(np.floor(x / cell).astype(int), np.floor(y / cell).astype(int)))
    reach = int(math.ceil(ROBOT_RADIUS / cell))
    free = 0
    for px, py, _ in poses:
        cx, cy = int(math.floor(px / cell)), int(math.floor(py / cell))
        free += not any(
            (cx + dx, cy + dy) in hits
            for dx in range(-reach, reach + 1)
            for dy in range(-reach, reach + 1)
            if math.hypot(dx * cell, dy * cell) <= ROBOT_RADIUS
        )
    return free / len(poses)


def on_walls(world, demo):
    """Fraction of returns that end on a wall of the known world: just inside is free, just
    beyond (along the beam) occupied."""
    poses, x, y = end_points(demo)
    bearing = np.arctan2(
        y - np.repeat(poses[:, 1], np.isfinite(demo.ranges).sum(1)),
        x - np.repeat(poses[:, 0], np.isfinite(demo.ranges).sum(1)),
    )
    out = world.occupied_at(x + 0.05 * np.cos(bearing), y + 0.05 * np.sin(bearing))
    inside = ~world.occupied_at(x - 0.05 * np.cos(bearing), y - 0.05 * np.sin(bearing))
    return float((out & inside).mean())


@pytest.fixture(scope="module")
def backward_bag(world, drive, tmp_path_factory):
    demo = drive.slice(drive.scan_times[0], drive.scan_times[0] + 20.0)
    laser = with_fields(demo, ranges=mounted_scans(world, demo, BACKWARD))
    path = tmp_path_factory.mktemp("mount") / "backward.bag"
    write_bag(laser, path, laser_pose=BACKWARD)
    return demo, laser, path


def test_backward_laser_is_moved_into_the_base_frame(world, backward_bag):
    _, laser, path = backward_bag
    imported = read_bag(path, progress=False)
    mount = imported.meta["import"]["laser_mount"]
    assert mount["source"] == "tf" and mount["frames"] == ["base_link", "base_laser"]
    assert (mount["x"], mount["y"], abs(mount["yaw"])) == pytest.approx((-0.1, 0.0, math.pi))
    # The grid turns with the laser: its first beam, -135° on the laser, looks 45° left of the base.
    assert imported.angle_min == pytest.approx(laser.angle_min + math.pi)
    before, after = own_cell_free(laser), own_cell_free(imported)
    print(f"own cell free: {before:.3f} as recorded, {after:.3f} in the base frame")
    assert before < 0.5 and after >= 0.95
    assert on_walls(world, laser) < 0.5 and on_walls(world, imported) > 0.95
    # A return of the laser is within the mount's 0.1 m of its base-frame range.
    assert imported.range_max == pytest.approx(laser.range_max + 0.1)


def test_mount_published_only_on_tf(world, backward_bag, tmp_path):
    _, laser, _ = backward_bag
    path = tmp_path / "tf_only.bag"
    write_bag(laser, path, laser_pose=BACKWARD, tf_topic="/tf")
    imported = read_bag(path, progress=False)
    mount = imported.meta["import"]["laser_mount"]
    assert mount["frames"] == ["base_link", "base_laser"]
    assert (mount["x"], mount["y"], abs(mount["yaw"])) == pytest.approx((-0.1, 0.0, math.pi))
    assert own_cell_free(imported) >= 0.95


def test_laser_pose_overrides_the_bag(backward_bag):
    _, _, path = backward_bag
    given = read_bag(path, laser_pose=BACKWARD, progress=False)
    assert given.meta["import"]["laser_mount"]["source"] == "laser_pose"
    np.testing.assert_array_equal(given.ranges, read_bag(path, progress=False).ranges)
    level = read_bag(path, laser_pose=(0, 0, 0), progress=False)
    assert level.angle_min == pytest.approx(-3 * math.pi / 4)


def test_pure_rotations_are_exact():
    ranges = np.array([[1.0, 2.0, np.inf, 4.0]])
    flip = transform_matrix((0, 0, 0.3), (1.0, 0.0, 0.0, 0.0))  # 180° about x: upside down
    out = scans_in_base_frame(ranges, -0.6, 0.4, 0.1, 10.0, flip)
    np.testing.assert_array_equal(out["ranges"], [[4.0, np.inf, 2.0, 1.0]])
    assert out["angle_min"] == pytest.approx(-0.6)  # symmetric grid: yaw 0 - angle_max
    turned = scans_in_base_frame(ranges, -0.6, 0.4, 0.1, 10.0, planar_pose(0, 0, math.pi / 2))
    np.testing.assert_array_equal(turned["ranges"], ranges)
    assert turned["angle_min"] == pytest.approx(math.pi / 2 - 0.6)


def test_translated_wall_is_re_projected():
    # A laser 1 m ahead of the base sees a wall x = 3 (base frame) straight ahead at 2 m.
    angles = np.linspace(-0.3, 0.3, 61)
    ranges = (2.0 / np.cos(angles))[None, :]
    out = scans_in_base_frame(ranges, -0.3, 0.01, 0.1, 10.0, planar_pose(1.0, 0.0, 0.0))
    bearing = -0.3 + 0.01 * np.arange(61)
    seen = np.abs(bearing) <= math.atan(2.0 * math.tan(0.3) / 3.0)  # the wall's part the laser saw
    np.testing.assert_allclose(out["ranges"][0, seen], 3.0 / np.cos(bearing[seen]), rtol=1e-9)
    assert np.isinf(out["ranges"][0, ~seen]).all()
    assert (out["range_min"], out["range_max"]) == (0.0, 11.0)


def test_tilted_laser_is_refused():
    tilted = transform_matrix((0, 0, 0), (math.sin(0.1), 0.0, 0.0, math.cos(0.1)))
    with pytest.raises(ValueError, match=r"tilted 11\.5°"):
        scans_in_base_frame(np.ones((1, 3)), -0.5, 0.5, 0.1, 10.0, tilted)


# --- keyboard teleop ----------------------------------------------------------------------


def keyboard(demo, period=0.5):
    """The drive's commands as a keyboard teleop publishes them: one message per ``period``."""
    keep = np.r_[True, np.diff(np.floor((demo.cmd_times - demo.cmd_times[0]) / period)) > 0]
    return with_fields(demo, cmd_times=demo.cmd_times[keep], commands=demo.commands[keep])


def test_hold_rule_by_hand():
    cmd_times, commands = np.array([0.0, 3.0]), np.array([[0.5, 0.0], [0.2, 0.1]])
    odom_times = np.round(0.1 * np.arange(51), 9)
    rest = (odom_times < 0.2) | (odom_times >= 1.5) & (odom_times < 3.2)
    velocities = np.where(rest[:, None], 0.0, 0.4) * np.array([1.0, 0.0])
    times, held, info = hold_commands(cmd_times, commands, odom_times, velocities)
    np.testing.assert_array_equal(times, odom_times)  # the messages fall on odometry stamps
    # Command 0 holds until the robot's 1.7 s rest from 1.5 s; command 1 (a 0.2 s rest) to the end.
    expected = np.where(times[:, None] < 1.5, commands[0], np.where(times[:, None] >= 3.0, commands[1], 0.0))
    np.testing.assert_array_equal(held, expected)
    # Moving: 0.2-1.4 s and 3.2-5.0 s (32 samples); 0.2 s and 3.2 s are within 0.25 s of a message.
    assert info["scored_before"] == pytest.approx(2 / 32) and info["scored_after"] == 1.0
    times, held, _ = hold_commands(cmd_times, commands, odom_times, velocities, hold=1.0)
    inside = (times < 1.0) | (times >= 3.0) & (times < 4.0)
    np.testing.assert_array_equal(np.any(held != 0, axis=1), inside)
    np.testing.assert_array_equal(
        hold_commands(cmd_times, commands, odom_times, velocities, hold=0)[0], cmd_times
    )


def test_keyboard_commands_hold_between_messages(tmp_path, drive):
    demo = drive.slice(drive.scan_times[0], drive.scan_times[0] + 20.0)
    keys = keyboard(demo)
    write_bag(keys, tmp_path / "keys.bag")
    imported = read_bag(tmp_path / "keys.bag", progress=False)
    info = imported.meta["import"]["commands"]
    print(f"scored: {info['scored_before']:.3f} as recorded, {info['scored_after']:.3f} held")
    assert info["messages"] == len(keys.cmd_times) == 40
    assert info["scored_before"] < 0.55 and info["scored_after"] == 1.0
    # The odometry follows the drive's commands, so the robot never rests: every sample holds
    # the newest message.
    source = np.searchsorted(keys.cmd_times, imported.cmd_times + 1e-7, side="right") - 1
    np.testing.assert_allclose(imported.commands, keys.commands[source])
    np.testing.assert_allclose(
        imported.cmd_times, demo.odom_times[demo.odom_times >= keys.cmd_times[0] - 1e-7]
    )


def test_joystick_rate_commands_are_unchanged(tmp_path, drive):
    demo = drive.slice(drive.scan_times[0], drive.scan_times[0] + 10.0)
    joystick = keyboard(demo, period=0.1)  # 10 Hz, evenly spaced
    write_bag(joystick, tmp_path / "joy.bag")
    imported = read_bag(tmp_path / "joy.bag", progress=False)
    as_recorded = read_bag(tmp_path / "joy.bag", cmd_hold=0, progress=False)
    assert imported.meta["import"]["commands"]["rule"] == "regular stream, as recorded"
    np.testing.assert_array_equal(imported.cmd_times, as_recorded.cmd_times)
    np.testing.assert_array_equal(imported.commands, as_recorded.commands)
    np.testing.assert_allclose(imported.commands, joystick.commands)


# --- idle time, goal, data quality --------------------------------------------------------


def on_ros_clock(demo, offset=1.7e9):
    return with_fields(
        demo,
        scan_times=demo.scan_times + offset,
        odom_times=demo.odom_times + offset,
        cmd_times=demo.cmd_times + offset,
    )


def parked(demo, before, after):
    """``demo`` with the robot parked ``before`` s ahead of it and ``after`` s behind it: scans
    and odometry keep coming, the operator sends one zero command when parking."""
    scan_dt, odom_dt = 0.1, 0.02
    t0, t1 = demo.scan_times[0], demo.odom_times[-1]

    def pad(times, values, dt, first, last):
        ahead = t0 - dt * np.arange(round(before / dt), 0, -1)
        behind = t1 + dt * np.arange(1, round(after / dt) + 1)
        return np.r_[ahead, times, behind], np.r_[[first] * len(ahead), values, [last] * len(behind)]

    scan_times, ranges = pad(demo.scan_times, demo.ranges, scan_dt, demo.ranges[0], demo.ranges[-1])
    odom_times, poses = pad(demo.odom_times, demo.poses, odom_dt, demo.poses[0], demo.poses[-1])
    _, velocities = pad(demo.odom_times, demo.velocities, odom_dt, np.zeros(2), np.zeros(2))
    return with_fields(
        demo,
        scan_times=scan_times,
        ranges=ranges,
        odom_times=odom_times,
        poses=poses,
        velocities=velocities,
        cmd_times=np.r_[demo.cmd_times, t1 + odom_dt],
        commands=np.r_[demo.commands, [[0.0, 0.0]]],
    )


def test_parked_ends_are_trimmed(tmp_path, drive):
    demo = keyboard(drive.slice(5.0, 20.0))
    bag = tmp_path / "parked.bag"
    write_bag(parked(demo, before=3.0, after=6.0), bag)
    imported = read_bag(bag, progress=False)
    window = imported.meta["import"]["window"]
    print(f"trimmed {window['idle_leading_s']:.2f} s ahead, {window['idle_trailing_s']:.2f} s behind")
    # Activity runs from the drive's first command (5.0 s) to its last moving odometry sample.
    last_moving = demo.odom_times[np.abs(demo.velocities).max(axis=1) > 0.02][-1]
    assert window["idle_leading_s"] == pytest.approx(3.0 - 0.5, abs=1e-6)
    assert window["idle_trailing_s"] == pytest.approx(demo.odom_times[-1] + 6.0 - last_moving - 0.5, abs=1e-6)
    assert imported.scan_times[0] >= 4.5 - 1e-6 and imported.odom_times[-1] <= last_moving + 0.5 + 1e-6
    kept = read_bag(bag, trim_idle=False, progress=False)
    assert kept.duration == pytest.approx(demo.duration + 9.0, abs=1e-6)
    cut = read_bag(bag, trim_idle=False, start=1.0, end=10.0, progress=False)
    assert cut.odom_times[0] == pytest.approx(2.0 + 1.0, abs=1e-6) and cut.odom_times[-1] == pytest.approx(
        12.0
    )
    with pytest.raises(ValueError, match="keeps nothing"):
        read_bag(bag, start=8.0, end=3.0, progress=False)


def test_goal_coordinates(tmp_path, drive):
    demo = drive.slice(0.0, 5.0)
    write_bag(demo, tmp_path / "g.bag")
    given = read_bag(tmp_path / "g.bag", goal_pose="1.5,-2", progress=False)
    np.testing.assert_allclose(given.goal, [1.5, -2.0, given.poses[-1, 2]])
    assert given.meta["import"]["goal"]["source"] == "given (heading of the final pose)"
    assert any("goal (1.500, -2.000) is" in w for w in given.meta["import"]["warnings"])
    final = read_bag(tmp_path / "g.bag", progress=False)
    assert final.meta["import"]["goal"]["source"].startswith("the final odometry pose")
    topic = read_bag(tmp_path / "g.bag", goal="/move_base_simple/goal", progress=False)
    assert topic.meta["import"]["goal"]["source"] == "last message on /move_base_simple/goal"
    with pytest.raises(ValueError, match=r"goal \(1, nan\) must be finite"):
        read_bag(tmp_path / "g.bag", goal_pose=(1.0, float("nan")), progress=False)
    with pytest.raises(ValueError, match=r"x,y or x,y,yaw.*'1,2,3,4'"):
        read_bag(tmp_path / "g.bag", goal_pose="1,2,3,4", progress=False)
    with pytest.raises(ValueError, match="not both"):
        read_bag(tmp_path / "g.bag", goal="/move_base_simple/goal", goal_pose=(0, 0), progress=False)


def test_header_stamps_from_another_clock(tmp_path, drive):
    demo = on_ros_clock(drive.slice(0.0, 5.0))
    bag = tmp_path / "clock"
    write_bag(demo, bag, version=2, stamp_offset=100.0 - 1.7e9)  # sensors stamp with sim time
    with pytest.warns(
        UserWarning, match=r"'/scan': header stamps and receive times differ by up to 1699999900"
    ):
        read = read_bag(bag, progress=False)
    assert read.meta["import"]["quality"]["stamp_skew_s"]["/scan"] == pytest.approx(1.7e9 - 100.0, abs=1e-3)
    # Header stamps for scans and odometry, receive times for the headerless Twist commands.
    with pytest.raises(ValueError, match=r"span 472222\.2 h .*different clocks"):
        read_bag(bag, use_header_stamps=True, progress=False)


def test_streams_that_do_not_overlap(tmp_path, drive):
    demo = drive.slice(0.0, 5.0)
    late = with_fields(demo, cmd_times=demo.cmd_times + 10.0)
    write_bag(late, tmp_path / "late.bag")
    with pytest.raises(ValueError, match=r"do not overlap in time: scans /scan \[0\.000, 4\.900\]"):
        read_bag(tmp_path / "late.bag", progress=False)


@pytest.mark.parametrize("blind, message", [(1.0, "no returns at all"), (0.75, "75 % of the scans' beams")])
def test_blind_lidar_warns(tmp_path, drive, blind, message):
    demo = drive.slice(0.0, 5.0)
    ranges = demo.ranges.copy()
    ranges[:, : int(blind * ranges.shape[1])] = np.inf
    write_bag(with_fields(demo, ranges=ranges), tmp_path / "blind.bag")
    with pytest.warns(UserWarning, match=message):
        read = read_bag(tmp_path / "blind.bag", progress=False)
    assert read.meta["import"]["quality"]["no_return_fraction"] >= blind
    saved = tmp_path / "blind.npz"
    read.save(saved)
    assert any(message in w for w in Demonstration.load(saved).meta["import"]["warnings"])


def test_keyboard_mcap_bag_imports(tmp_path, drive):
    keys = keyboard(on_ros_clock(drive.slice(0.0, 10.0)))
    write_bag(keys, tmp_path / "keys.bag")
    write_bag(keys, tmp_path / "keys_mcap", version=2, storage="mcap")
    with pytest.warns(UserWarning, match="commands are sparse: 20 messages at 2.0 Hz"):
        mcap = read_bag(tmp_path / "keys_mcap", progress=False)
    ros1 = read_bag(tmp_path / "keys.bag", progress=False)
    np.testing.assert_allclose(mcap.cmd_times, ros1.cmd_times, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(mcap.commands, ros1.commands)
    assert mcap.meta["import"]["commands"]["scored_after"] == 1.0


# --- output files and the command line ----------------------------------------------------


def test_wrong_kinds_of_file(tmp_path, drive):
    demo = drive.slice(0.0, 2.0)
    demo.save(tmp_path / "demo.npz")
    (tmp_path / "model.json").write_text('{"planner": "dwa"}')
    write_bag(demo, tmp_path / "demo.bag")
    write_bag(demo, tmp_path / "ros2", version=2)
    for given, kind in (("demo.npz", "a demonstration .npz"), ("model.json", "a model .json")):
        with pytest.raises(
            ValueError, match=rf"is {kind}.*expected a ROS 1 \.bag file or a ROS 2 bag directory"
        ):
            read_bag(tmp_path / given, progress=False)
    with pytest.raises(ValueError, match=r"directory without metadata\.yaml"):
        read_bag(tmp_path, progress=False)
    with pytest.raises(ValueError, match=r"is a ROS 1 bag, not a demonstration \.npz.*appld import-bag"):
        Demonstration.load(tmp_path / "demo.bag")
    with pytest.raises(ValueError, match=r"\(a ROS 2 bag\), not a demonstration \.npz"):
        Demonstration.load(tmp_path / "ros2")
    with pytest.raises(ValueError, match=r"looks like JSON \(a model"):
        Demonstration.load(tmp_path / "model.json")


def test_save_is_atomic(tmp_path, drive, monkeypatch):
    demo = drive.slice(0.0, 2.0)
    target = tmp_path / "demo.npz"
    target.write_bytes(b"old")

    def fail(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez_compressed", fail)
    with pytest.raises(OSError, match="disk full"):
        demo.save(target)
    assert target.read_bytes() == b"old" and sorted(p.name for p in tmp_path.iterdir()) == ["demo.npz"]
    monkeypatch.undo()
    demo.save(target)
    assert Demonstration.load(target).duration == pytest.approx(demo.duration)
    with pytest.raises(ValueError, match="is a directory"):
        demo.save(tmp_path)


def test_cli_import_of_a_keyboard_recording(tmp_path, drive, capsys):
    from appld.cli import EXIT_OK, EXIT_USAGE, main

    bag = tmp_path / "parked.bag"
    write_bag(parked(keyboard(drive.slice(5.0, 20.0)), before=3.0, after=6.0), bag)
    out = tmp_path / "demo.npz"
    for target, message in (
        (tmp_path, "is a directory"),
        (tmp_path / "no" / "demo.npz", "does not exist"),
        (tmp_path / "demo.bag", "the output is a demonstration .npz"),
    ):
        assert main(["import-bag", str(bag), "-o", str(target)]) == EXIT_USAGE
        assert message in capsys.readouterr().err
    assert (
        main(["import-bag", str(bag), "-o", str(out), "--goal", "3,4.5", "--laser-pose", "0,0,0"]) == EXIT_OK
    )
    captured = capsys.readouterr()
    assert "idle trimmed: 2.50 s at the start" in captured.out
    assert "goal from  given (heading of the final pose)" in captured.out
    assert "laser      laser_pose: (0.000, 0.000) m, yaw 0.000 rad" in captured.out
    # 2 Hz messages, each matched for 0.25 s: 13 of every 25 odometry samples.
    assert "drive time scored 52 % -> 100 %" in captured.out
    assert "appld: warning: commands are sparse: 31 messages at 2.0 Hz" in captured.err
    assert "appld: warning: goal (3.000, 4.500) is" in captured.err
    saved = Demonstration.load(out)
    np.testing.assert_allclose(saved.goal[:2], [3.0, 4.5])
    assert saved.meta["import"]["window"]["idle_leading_s"] == pytest.approx(2.5)
    assert main(["import-bag", str(bag), "-o", str(out), "--goal", "1,nan"]) == EXIT_USAGE
    assert "goal (1, nan) must be finite" in capsys.readouterr().err


def test_imported_keyboard_drive_tunes_below_the_defaults(tmp_path, drive):
    import appld
    from appld.learn.optimize import optimize

    keys = keyboard(parked(drive.slice(10.0, 18.0), before=2.0, after=3.0))
    write_bag(keys, tmp_path / "keys.bag")
    demo = read_bag(tmp_path / "keys.bag", progress=False)
    assert demo.meta["import"]["commands"]["scored_after"] == 1.0
    default = appld.bc_loss(demo, "dwa")
    tuned = optimize(demo, "dwa", max_evals=20, workers=2, progress=False)
    print(f"BC loss: defaults {default:.4f}, tuned {tuned.loss:.4f} ({tuned.evaluations} evaluations)")
    assert tuned.loss < default
    assert appld.bc_loss(demo, "dwa", tuned.params) == pytest.approx(tuned.loss)


def test_transform_chain_over_several_links():
    # base_footprint -> base_link (0.2 m up), base_link -> mast (0.3 m ahead, turned 90°), and
    # laser -> mast recorded the other way round (the laser as parent): chained and inverted.
    edges = {
        ("base_footprint", "base_link"): transform_matrix((0.0, 0.0, 0.2), (0, 0, 0, 1)),
        ("base_link", "mast"): planar_pose(0.3, 0.0, math.pi / 2),
        ("laser", "mast"): np.linalg.inv(planar_pose(0.0, -0.1, 0.0)),
        ("odom", "base_footprint"): planar_pose(5.0, 5.0, 1.0),
    }
    matrix, path = chain(edges, "base_footprint", "laser")
    assert path == ["base_footprint", "base_link", "mast", "laser"]
    # 0.1 m to the right of the mast, which faces +y: at x = 0.3 + 0.1, y = 0, turned 90°.
    np.testing.assert_allclose(matrix[:3, 3], [0.4, 0.0, 0.2], atol=1e-12)
    assert mount_summary(matrix)["yaw"] == pytest.approx(math.pi / 2)
    assert chain(edges, "base_footprint", "camera") == (None, None)
