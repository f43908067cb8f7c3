import math
import shutil
import subprocess
import textwrap
import warnings

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore

from appld.demonstration import Demonstration, StaticMap
from appld.io import read_bag, write_bag

SYSTEM_PYTHON = "/usr/bin/python3"
ROS1_APT = "apt-get install -y python3-rosbag python3-sensor-msgs python3-nav-msgs python3-geometry-msgs"


def make_demo():
    rng = np.random.default_rng(1)
    n, m, k, beams = 15, 40, 25, 6
    ranges = rng.uniform(0.5, 5.0, (n, beams))
    ranges[0, 0] = np.inf
    ranges[1, 2] = np.nan
    grid = np.zeros((3, 4), dtype=np.uint8)
    grid[0, 1], grid[2, 3], grid[1, 1] = 100, 255, 37
    return Demonstration(
        scan_times=1_700_000_000.0 + 0.1 * np.arange(n),
        ranges=ranges,
        angle_min=-1.2,
        angle_increment=0.4,
        range_min=0.1,
        range_max=8.0,
        odom_times=1_700_000_000.013 + 0.04 * np.arange(m),
        poses=np.c_[rng.normal(size=(m, 2)), rng.uniform(-3.1, 3.1, m)],
        velocities=rng.normal(size=(m, 2)),
        cmd_times=1_700_000_000.02 + 0.05 * np.arange(k),
        commands=rng.normal(size=(k, 2)),
        goal=[4.0, -2.0, 2.5],
        static_map=StaticMap(occupancy=grid, map_resolution=0.05, map_origin=(-1.5, 2.0)),
    )


def assert_matches(read, demo):
    """Equal arrays, up to float32 where ROS stores float32 and ns rounding of stamps."""
    for name in ("scan_times", "odom_times", "cmd_times"):
        np.testing.assert_allclose(getattr(read, name), getattr(demo, name), rtol=0, atol=1e-6, err_msg=name)
    np.testing.assert_array_equal(np.isinf(read.ranges), np.isinf(demo.ranges))
    finite = np.isfinite(demo.ranges)
    np.testing.assert_allclose(read.ranges[finite], demo.ranges[finite], rtol=1e-7)
    for name in ("angle_min", "angle_increment", "range_min", "range_max"):
        assert getattr(read, name) == pytest.approx(getattr(demo, name), rel=1e-7), name
    np.testing.assert_allclose(read.poses[:, :2], demo.poses[:, :2], rtol=0, atol=1e-12)
    yaw_error = np.angle(np.exp(1j * (read.poses[:, 2] - demo.poses[:, 2])))
    np.testing.assert_allclose(yaw_error, 0, atol=1e-12)
    np.testing.assert_array_equal(read.velocities, demo.velocities)
    np.testing.assert_array_equal(read.commands, demo.commands)
    np.testing.assert_allclose(read.goal, demo.goal, atol=1e-12)


BAG_KINDS = [(1, "sqlite3", "demo.bag"), (2, "sqlite3", "demo_sqlite3"), (2, "mcap", "demo_mcap")]


@pytest.mark.parametrize("version, storage, name", BAG_KINDS)
def test_round_trip(tmp_path, version, storage, name):
    demo = make_demo()
    path = tmp_path / name
    write_bag(demo, path, version=version, storage=storage)
    for use_header_stamps in (False, True):
        read = read_bag(
            path,
            goal="/move_base_simple/goal",
            map="/map",
            use_header_stamps=use_header_stamps,
            progress=False,
        )
        assert_matches(read, demo)
        np.testing.assert_array_equal(read.static_map.occupancy, demo.static_map.occupancy)
        assert read.static_map.map_resolution == pytest.approx(0.05, rel=1e-7)
        np.testing.assert_array_equal(read.static_map.map_origin, demo.static_map.map_origin)


def test_default_goal_is_final_pose_and_map_is_optional(tmp_path):
    demo = make_demo()
    write_bag(demo, tmp_path / "d.bag")
    read = read_bag(tmp_path / "d.bag", progress=False)
    np.testing.assert_allclose(read.goal, read.poses[-1])
    assert read.static_map is None


def test_write_refuses_to_overwrite(tmp_path):
    write_bag(make_demo(), tmp_path / "d.bag")
    with pytest.raises(ValueError, match="exists already"):
        write_bag(make_demo(), tmp_path / "d.bag")


# --- bags written by Debian's own ROS 1 tools ---------------------------------------------


def system_ros1_available():
    try:
        probe = subprocess.run(
            [SYSTEM_PYTHON, "-c", "import rosbag, rospy, sensor_msgs.msg, nav_msgs.msg, geometry_msgs.msg"],
            capture_output=True,
            timeout=60,
        )
    except (OSError, subprocess.TimeoutExpired):
        return False
    return probe.returncode == 0


needs_ros1 = pytest.mark.skipif(
    not system_ros1_available(), reason=f"Debian's ROS 1 Python packages are missing; run: {ROS1_APT}"
)

DEBIAN_WRITER = textwrap.dedent("""
    import math, sys
    import rosbag, rospy
    from sensor_msgs.msg import LaserScan
    from nav_msgs.msg import Odometry
    from geometry_msgs.msg import Twist

    with rosbag.Bag(sys.argv[1], "w") as bag:
        for i in range(10):
            t = rospy.Time(1700000000, 0) + rospy.Duration(0.1 * i)
            scan = LaserScan()
            scan.header.stamp = t - rospy.Duration(0.01)  # header stamps lag the receive time
            scan.header.frame_id = "laser"
            scan.angle_min, scan.angle_max, scan.angle_increment = -0.5, 0.5, 0.25
            scan.range_min, scan.range_max = 0.2, 10.0
            scan.ranges = [1.0 + i, 0.0, float("nan"), 30.0, float("inf")]
            bag.write("/scan", scan, t)

            odom = Odometry()
            odom.header.stamp = t - rospy.Duration(0.01)
            odom.header.frame_id = "odom"
            odom.pose.pose.position.x, odom.pose.pose.position.y = 0.1 * i, -0.2 * i
            yaw = 0.3 * i - 1.0
            odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            odom.twist.twist.linear.x, odom.twist.twist.angular.z = 0.5, 0.1 * i
            bag.write("/odom", odom, t + rospy.Duration(0.02))

            cmd = Twist()
            cmd.linear.x, cmd.angular.z = 0.05 * i, -0.1 * i
            bag.write("/cmd_vel", cmd, t + rospy.Duration(0.03))
""")


@needs_ros1
def test_reads_bag_written_by_debian_rosbag(tmp_path):
    path = tmp_path / "debian.bag"
    subprocess.run([SYSTEM_PYTHON, "-c", DEBIAN_WRITER, str(path)], check=True, timeout=120)
    demo = read_bag(path, progress=False)
    t = 1_700_000_000 + 0.1 * np.arange(10)
    np.testing.assert_allclose(demo.scan_times, t, rtol=0, atol=1e-6)
    np.testing.assert_allclose(demo.odom_times, t + 0.02, rtol=0, atol=1e-6)
    np.testing.assert_allclose(demo.cmd_times, t + 0.03, rtol=0, atol=1e-6)
    # 0 (below range_min), NaN and 30 (above range_max) are no return, as is inf.
    np.testing.assert_array_equal(demo.ranges[:, 1:], np.inf)
    np.testing.assert_allclose(demo.ranges[:, 0], 1.0 + np.arange(10))
    assert (demo.angle_min, demo.angle_increment, demo.range_min) == pytest.approx((-0.5, 0.25, 0.2))
    i = np.arange(10)
    np.testing.assert_allclose(demo.poses, np.c_[0.1 * i, -0.2 * i, 0.3 * i - 1.0], atol=1e-12)
    np.testing.assert_allclose(demo.velocities, np.c_[np.full(10, 0.5), 0.1 * i])
    np.testing.assert_allclose(demo.commands, np.c_[0.05 * i, -0.1 * i])
    np.testing.assert_allclose(demo.goal, demo.poses[-1])

    stamped = read_bag(path, use_header_stamps=True, progress=False)
    np.testing.assert_allclose(stamped.scan_times, t - 0.01, rtol=0, atol=1e-6)
    np.testing.assert_allclose(stamped.odom_times, t - 0.01, rtol=0, atol=1e-6)
    np.testing.assert_allclose(stamped.cmd_times, t + 0.03, rtol=0, atol=1e-6)  # Twist: no header


@needs_ros1
def test_debian_rosbag_reads_our_ros1_bag(tmp_path):
    demo = make_demo()
    write_bag(demo, tmp_path / "ours.bag")
    reader = textwrap.dedent("""
        import sys, rosbag
        with rosbag.Bag(sys.argv[1]) as bag:
            for topic, msg, t in bag.read_messages(topics=["/cmd_vel", "/scan"]):
                if topic == "/cmd_vel":
                    print("cmd", t.to_nsec(), repr(msg.linear.x), repr(msg.angular.z))
                else:
                    print("scan", t.to_nsec(), len(msg.ranges))
    """)
    out = subprocess.run(
        [SYSTEM_PYTHON, "-c", reader, str(tmp_path / "ours.bag")],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout.split("\n")
    cmds = np.array([[float(x) for x in line.split()[1:]] for line in out if line.startswith("cmd")])
    np.testing.assert_allclose(cmds[:, 0] * 1e-9, demo.cmd_times, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(cmds[:, 1:], demo.commands)
    assert sum(line.startswith("scan") for line in out) == len(demo.scan_times)


# --- hand-built bags ----------------------------------------------------------------------


class BagBuilder:
    """Writes arbitrary messages with rosbags, for inputs write_bag would never produce."""

    def __init__(self, version):
        self.version = version
        self.store = get_typestore(Stores.ROS1_NOETIC if version == 1 else Stores.ROS2_HUMBLE)
        self.types = self.store.types
        self.topics = {}

    def header(self, stamp_ns, frame="odom"):
        t = self.types["builtin_interfaces/msg/Time"](sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
        extra = {"seq": 0} if self.version == 1 else {}
        return self.types["std_msgs/msg/Header"](stamp=t, frame_id=frame, **extra)

    def add(self, topic, msgtype, receive_ns, msg):
        self.topics.setdefault(topic, (msgtype, []))[1].append((receive_ns, msg))

    def declare(self, topic, msgtype):
        self.topics.setdefault(topic, (msgtype, []))

    def scan(self, topic, receive_ns, stamp_ns=None, ranges=(1.0, 2.0, 3.0)):
        msg = self.types["sensor_msgs/msg/LaserScan"](
            header=self.header(receive_ns if stamp_ns is None else stamp_ns, "base_link"),
            angle_min=-0.5,
            angle_max=0.5,
            angle_increment=0.5,
            time_increment=0.0,
            scan_time=0.1,
            range_min=0.1,
            range_max=10.0,
            ranges=np.array(ranges, dtype=np.float32),
            intensities=np.empty(0, dtype=np.float32),
        )
        self.add(topic, "sensor_msgs/msg/LaserScan", receive_ns, msg)

    def odom(self, topic, receive_ns, x=0.0):
        t = self.types
        vec = t["geometry_msgs/msg/Vector3"]
        msg = t["nav_msgs/msg/Odometry"](
            header=self.header(receive_ns),
            child_frame_id="base_link",
            pose=t["geometry_msgs/msg/PoseWithCovariance"](
                pose=t["geometry_msgs/msg/Pose"](
                    position=t["geometry_msgs/msg/Point"](x=x, y=0.0, z=0.0),
                    orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                ),
                covariance=np.zeros(36),
            ),
            twist=t["geometry_msgs/msg/TwistWithCovariance"](
                twist=t["geometry_msgs/msg/Twist"](
                    linear=vec(x=0.0, y=0.0, z=0.0), angular=vec(x=0.0, y=0.0, z=0.0)
                ),
                covariance=np.zeros(36),
            ),
        )
        self.add(topic, "nav_msgs/msg/Odometry", receive_ns, msg)

    def joy(self, topic, receive_ns, axes):
        msg = self.types["sensor_msgs/msg/Joy"](
            header=self.header(receive_ns, "joy"),
            axes=np.array(axes, dtype=np.float32),
            buttons=np.zeros(4, dtype=np.int32),
        )
        self.add(topic, "sensor_msgs/msg/Joy", receive_ns, msg)

    def twist_stamped(self, topic, receive_ns, v, w):
        vec = self.types["geometry_msgs/msg/Vector3"]
        msg = self.types["geometry_msgs/msg/TwistStamped"](
            header=self.header(receive_ns, "base_link"),
            twist=self.types["geometry_msgs/msg/Twist"](
                linear=vec(x=v, y=0.0, z=0.0), angular=vec(x=0.0, y=0.0, z=w)
            ),
        )
        self.add(topic, "geometry_msgs/msg/TwistStamped", receive_ns, msg)

    def write(self, path):
        if self.version == 1:
            writer, serialize = Writer1(path), self.store.serialize_ros1
        else:
            writer = Writer2(path, version=Writer2.VERSION_LATEST, storage_plugin=StoragePlugin.SQLITE3)
            serialize = self.store.serialize_cdr
        with writer:
            for topic, (msgtype, messages) in self.topics.items():
                connection = writer.add_connection(topic, msgtype, typestore=self.store)
                for receive_ns, msg in messages:
                    writer.write(connection, receive_ns, serialize(msg, msgtype))
        return path


T0 = 1_700_000_000 * 10**9
MS = 10**6


def basic_bag(version=1, scans=5):
    bag = BagBuilder(version)
    for i in range(scans):
        bag.scan("/scan", T0 + 100 * MS * i)
        bag.odom("/odom", T0 + 100 * MS * i + 5 * MS, x=0.1 * i)
    return bag


@pytest.mark.parametrize("version", [1, 2])
def test_joy_commands(tmp_path, version):
    bag = basic_bag(version)
    axes = [(0.0, 1.0, 0.5, 0.0), (-0.5, 0.25, 0.0, 0.0), (1.0, -1.0, 0.0, 0.0)]
    for i, a in enumerate(axes):
        bag.joy("/joy", T0 + 50 * MS * i, a)
    path = bag.write(tmp_path / ("joy.bag" if version == 1 else "joy"))

    demo = read_bag(path, joy="/joy", progress=False)
    a = np.array(axes, dtype=np.float32).astype(np.float64)
    np.testing.assert_allclose(demo.commands, np.c_[0.4 * a[:, 1], 1.4 * a[:, 0]])
    np.testing.assert_allclose(demo.cmd_times, 1.7e9 + 0.05 * np.arange(3), rtol=0, atol=1e-6)

    custom = read_bag(path, joy="/joy", joy_axes=(2, 1), joy_scale=(2.0, -3.0), progress=False)
    np.testing.assert_allclose(custom.commands, np.c_[2.0 * a[:, 2], -3.0 * a[:, 1]])

    with pytest.raises(ValueError, match=r"/joy.*4 axes.*needs 6"):
        read_bag(path, joy="/joy", joy_axes=(5, 0), progress=False)


def test_twist_stamped_commands_use_header_stamps(tmp_path):
    bag = basic_bag()
    for i in range(3):
        bag.twist_stamped("/cmd_vel", T0 + 50 * MS * i, 0.1 * i, -0.2 * i)
    demo = read_bag(bag.write(tmp_path / "ts.bag"), use_header_stamps=True, progress=False)
    np.testing.assert_allclose(demo.commands, np.c_[0.1 * np.arange(3), -0.2 * np.arange(3)])


def test_missing_topic(tmp_path):
    path = tmp_path / "d.bag"
    write_bag(make_demo(), path)
    with pytest.raises(ValueError, match=r"no topic '/cmd_vel_teleop'"):
        read_bag(path, cmd="/cmd_vel_teleop", progress=False)
    with pytest.raises(ValueError, match=r"no topic '/goal'"):
        read_bag(path, goal="/goal", progress=False)


def test_empty_topic(tmp_path):
    bag = basic_bag()
    bag.declare("/cmd_vel", "geometry_msgs/msg/Twist")
    with pytest.raises(ValueError, match=r"topic '/cmd_vel'.*has no messages"):
        read_bag(bag.write(tmp_path / "empty.bag"), progress=False)


def test_wrong_message_type(tmp_path):
    path = tmp_path / "d.bag"
    write_bag(make_demo(), path)
    with pytest.raises(
        ValueError, match=r"topic '/odom'.*nav_msgs/msg/Odometry.*expected sensor_msgs/msg/LaserScan"
    ):
        read_bag(path, scan="/odom", odom="/scan", progress=False)
    with pytest.raises(ValueError, match=r"topic '/cmd_vel'.*expected sensor_msgs/msg/Joy"):
        read_bag(path, joy="/cmd_vel", progress=False)


def test_non_monotone_header_stamps(tmp_path):
    bag = BagBuilder(1)
    stamps = [0, 100, 200, 150, 300]  # one scan stamped before its predecessor
    for i, s in enumerate(stamps):
        bag.scan("/scan", T0 + 100 * MS * i, stamp_ns=T0 + s * MS)
        bag.odom("/odom", T0 + 100 * MS * i)
    bag.twist_stamped("/cmd_vel", T0, 0.0, 0.0)
    path = bag.write(tmp_path / "stamps.bag")
    with pytest.raises(ValueError, match=r"topic '/scan'.*strictly increase.*message 3"):
        read_bag(path, use_header_stamps=True, progress=False)
    assert len(read_bag(path, progress=False).scan_times) == 5  # receive times are fine


def test_inconsistent_scans(tmp_path):
    bag = basic_bag(scans=2)
    bag.scan("/scan", T0 + 300 * MS, ranges=(1.0, 2.0))
    bag.twist_stamped("/cmd_vel", T0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"topic '/scan'.*scan 2"):
        read_bag(bag.write(tmp_path / "beams.bag"), progress=False)


def test_goal_in_another_frame_warns(tmp_path):
    bag = basic_bag()
    bag.twist_stamped("/cmd_vel", T0, 0.0, 0.0)
    t = bag.types
    goal = t["geometry_msgs/msg/PoseStamped"](
        header=bag.header(T0, "map"),
        pose=t["geometry_msgs/msg/Pose"](
            position=t["geometry_msgs/msg/Point"](x=1.0, y=2.0, z=0.0),
            orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
        ),
    )
    bag.add("/goal", "geometry_msgs/msg/PoseStamped", T0, goal)
    with pytest.warns(UserWarning, match="frame 'map'"):
        read = read_bag(bag.write(tmp_path / "frames.bag"), goal="/goal", progress=False)
    np.testing.assert_allclose(read.goal, [1.0, 2.0, 0.0])


@pytest.mark.parametrize("version, storage, name", BAG_KINDS)
def test_truncated_bag(tmp_path, version, storage, name):
    path = tmp_path / name
    write_bag(make_demo(), path, version=version, storage=storage)
    files = [path] if path.is_file() else [f for f in path.iterdir() if f.name != "metadata.yaml"]
    for keep in (0.3, 0.7, 0.99):
        damaged = tmp_path / f"cut{int(keep * 100)}_{name}"
        if path.is_file():
            shutil.copy(path, damaged)
            target = damaged
        else:
            shutil.copytree(path, damaged)
            target = damaged / files[0].name
        data = target.read_bytes()
        target.write_bytes(data[: int(len(data) * keep)])
        with pytest.raises(ValueError, match="unreadable"):
            read_bag(damaged, progress=False)


def test_not_a_bag(tmp_path):
    (tmp_path / "junk.bag").write_bytes(b"#ROSBAG V2.0\n" + b"\x00" * 100)
    with pytest.raises(ValueError, match=r"junk\.bag"):
        read_bag(tmp_path / "junk.bag", progress=False)
    with pytest.raises(ValueError, match="does not exist"):
        read_bag(tmp_path / "absent.bag", progress=False)
    (tmp_path / "demo.db3").write_bytes(b"")
    with pytest.raises(ValueError, match=r"ROS 2 storage file \(give its directory\)"):
        read_bag(tmp_path / "demo.db3", progress=False)
    (tmp_path / "demo.txt").write_bytes(b"")
    with pytest.raises(ValueError, match=r"must end in \.bag"):
        read_bag(tmp_path / "demo.txt", progress=False)


def test_distinct_topics_required(tmp_path):
    write_bag(make_demo(), tmp_path / "d.bag")
    with pytest.raises(ValueError, match="distinct topics"):
        read_bag(tmp_path / "d.bag", goal="/odom", progress=False)


def test_map_round_trip_keeps_unknown(tmp_path):
    demo = make_demo()
    write_bag(demo, tmp_path / "m", version=2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        read = read_bag(tmp_path / "m", map="/map", goal="/move_base_simple/goal", progress=False)
    # Same frame for goal, map and odometry: no frame warning (the random goal is off the map).
    assert not [w for w in caught if "frame" in str(w.message)]
    assert read.meta["import"]["warnings"] == [str(w.message) for w in caught]
    assert read.static_map.occupancy[2, 3] == 255 and read.static_map.occupancy[1, 1] == 37
    assert math.isclose(read.static_map.map_resolution, 0.05, rel_tol=1e-7)
