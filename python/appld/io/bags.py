"""Read and write ROS bags as :class:`~appld.demonstration.Demonstration` objects.

Demonstrations are recorded on robots, so they arrive as bags: ROS 1 ``.bag`` files or ROS 2
bag directories (sqlite3 or mcap storage).  The pure-Python ``rosbags`` library reads both
without a ROS installation, which keeps APPLD installable on a plain Debian machine.

Conventions (the same for reading and writing):

- Time stamps are absolute seconds as float64 (ROS time; not shifted to start at zero), from
  the bag's receive time, or from ``header.stamp`` when ``use_header_stamps=True``.  Messages
  without a header (``geometry_msgs/Twist``) always use the receive time.
- Laser ranges follow ``sensor_msgs/LaserScan``: a reading below ``range_min``, above
  ``range_max`` or NaN is no return (many drivers report 0 or NaN for it) and becomes
  ``+inf``.  Consequently finite readings outside that interval do not survive a write/read
  round trip; they come back as ``+inf``.
- Scans are moved into the base frame (the odometry's ``child_frame_id``) with the laser's
  mount from ``/tf_static`` or ``/tf`` (:mod:`appld.io.mount` says how).  Poses, goal and
  map are taken in the frames they were recorded in, and a goal or map whose ``frame_id``
  differs from the odometry's is reported with a warning.
- What the import did and warned about is kept in the demonstration's
  ``meta["import"]`` (saved with it).
- ``region_labels`` are evaluation-only ground truth with no ROS message; ``write_bag`` does
  not store them.
"""

from __future__ import annotations

import heapq
import math
import sys
import warnings
from pathlib import Path

import numpy as np

from appld.extras import missing_extra

try:
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as Writer2
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
except ImportError as e:
    raise missing_extra("rosbags", "bags", "reading and writing ROS bags") from e
from tqdm import tqdm

from appld.demonstration import ARRAYS, SCAN_GEOMETRY, Demonstration, StaticMap, first_non_increasing
from appld.io.mount import chain, mount_summary, planar_pose, scans_in_base_frame, transform_matrix
from appld.io.quality import check_streams
from appld.io.teleop import IDLE_MIN, IDLE_PAD, active_span, hold_commands, is_regular

LASER_SCAN = "sensor_msgs/msg/LaserScan"
ODOMETRY = "nav_msgs/msg/Odometry"
TWIST = "geometry_msgs/msg/Twist"
TWIST_STAMPED = "geometry_msgs/msg/TwistStamped"
JOY = "sensor_msgs/msg/Joy"
POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
OCCUPANCY_GRID = "nav_msgs/msg/OccupancyGrid"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
TF_TOPICS = ("/tf_static", "/tf")

JACKAL_JOY_SCALE = (0.4, 1.4)
"""(m/s, rad/s) per unit axis deflection: Jackal's teleop_twist_joy configuration."""


class _TopicError(ValueError):
    """A problem found in a readable bag, already described with bag and topic."""


def read_bag(
    path,
    scan="/scan",
    odom="/odom",
    cmd="/cmd_vel",
    goal=None,
    map=None,
    joy=None,
    joy_axes=(1, 0),
    joy_scale=JACKAL_JOY_SCALE,
    use_header_stamps=False,
    progress=None,
    *,
    laser_pose=None,
    cmd_hold=None,
    trim_idle=True,
    start=None,
    end=None,
    goal_pose=None,
) -> Demonstration:
    """Build a demonstration from a ROS 1 ``.bag`` file or a ROS 2 bag directory.

    ``scan`` (LaserScan), ``odom`` (Odometry) and the command source are required.  Commands
    come from ``cmd`` (Twist or TwistStamped: ``linear.x``, ``angular.z``) unless ``joy``
    names a ``sensor_msgs/Joy`` topic, for bags that recorded the joystick instead: then
    ``v = joy_scale[0]·axes[joy_axes[0]]`` and ``ω = joy_scale[1]·axes[joy_axes[1]]``, as
    teleop_twist_joy computes them (defaults: left stick, Jackal's scales).  Every Joy
    message becomes a command; enable and turbo buttons are not interpreted.

    ``goal`` names a PoseStamped topic whose last message is the goal (an operator may
    re-send it); without it the goal is the final odometry pose, which is where a complete
    demonstration ended.  ``map`` names an OccupancyGrid topic whose last message becomes the
    static map.  ``progress`` shows a tqdm bar; ``None`` means "when stderr is a terminal".

    The scans are moved into the base frame (the odometry's ``child_frame_id``) using the
    chain of transforms from the scan's ``frame_id`` found in ``/tf_static`` (and, for
    links only published there, the first ``/tf`` message carrying them).  ``laser_pose``
    (x, y, yaw of an upright laser in the base frame) overrides the bag's transforms.  A scan
    in another frame with no transform to the base frame is used as it is, with a warning.

    Sparse (keyboard) commands are held between messages and resampled at the odometry's
    stamps; ``cmd_hold`` (seconds) caps each hold, 0 keeps the messages as recorded, and a
    regular stream (no gap over 0.25 s, e.g. a joystick at ≥ 10 Hz) is always kept as
    recorded by default.  :mod:`appld.io.teleop` states the rule.

    ``start`` / ``end`` cut the recording by hand, in seconds from its start (the earliest
    scan, odometry or command sample on the clock in use).  Then, with ``trim_idle``, idle
    time longer than 1 s at either end (no command asking for motion and the robot at rest)
    is trimmed to 0.5 s before the first and after the last activity.

    ``goal_pose`` (x, y[, yaw]) gives the goal in the odometry frame; without a yaw it takes
    the final pose's heading.  It and ``goal`` exclude each other.  A goal more than 1 m from
    where the drive ended is reported with a warning.

    Data-quality problems (:mod:`appld.io.quality`) are warnings, except streams that do not
    overlap in time or span more than 24 h, which are errors.  Every warning, the mount,
    the command rule, the trimmed seconds and the goal's source are recorded in the
    result's ``meta["import"]``.

    Every problem with the bag — unreadable, missing or empty topic, wrong message type,
    time stamps that do not strictly increase, inconsistent scans — is a ``ValueError``
    naming the bag and the topic.
    """
    path = Path(path)
    if not path.exists():
        raise ValueError(f"bag {str(path)!r} does not exist")
    _refuse_other_kinds(path)
    command_topic = joy if joy is not None else cmd
    if command_topic is None:
        raise ValueError("read_bag needs a command topic: cmd (Twist) or joy (Joy)")
    wanted = {
        scan: (LASER_SCAN,),
        odom: (ODOMETRY,),
        command_topic: (JOY,) if joy is not None else (TWIST, TWIST_STAMPED),
        goal: (POSE_STAMPED,),
        map: (OCCUPANCY_GRID,),
    }
    wanted.pop(None, None)
    named = [t for t in (scan, odom, command_topic, goal, map) if t is not None]
    if len(wanted) != len(named):
        raise ValueError(
            f"read_bag needs distinct topics, got scan={scan!r} odom={odom!r} "
            f"{'joy' if joy is not None else 'cmd'}={command_topic!r} goal={goal!r} map={map!r}"
        )

    if goal is not None and goal_pose is not None:
        raise ValueError(f"give a goal topic ({goal!r}) or goal coordinates ({goal_pose!r}), not both")
    given_goal = None if goal_pose is None else _goal_coordinates(goal_pose)
    try:
        messages, skew = _read_topics(
            path, wanted, dict.fromkeys(TF_TOPICS, (TF_MESSAGE,)), use_header_stamps, progress
        )
    except _TopicError:
        raise
    except Exception as e:
        # A damaged file makes rosbags (and apsw, numpy, the mcap parser below it) raise
        # nearly anything — fuzzing found a dozen exception types, including MemoryError for
        # a corrupted length field — so everything from reading is reported as one kind.
        raise ValueError(
            f"bag {str(path)!r} is unreadable (corrupt or truncated?): {type(e).__name__}: {e}"
        ) from e

    info = {"warnings": []}
    fields = _topic(scan, lambda: _scans(messages[scan]))
    base_frame = _frame(messages[odom][0][1].child_frame_id)
    mount = _mount(messages, _frame(messages[scan][0][1].header.frame_id), base_frame, laser_pose, info)
    if mount is not None:
        fields.update(
            _topic(
                scan,
                lambda: scans_in_base_frame(
                    fields["ranges"],
                    fields["angle_min"],
                    fields["angle_increment"],
                    fields["range_min"],
                    fields["range_max"],
                    mount,
                ),
            )
        )
    fields.update(_topic(odom, lambda: _odometry(messages[odom])))
    if joy is not None:
        fields.update(_topic(joy, lambda: _joy_commands(messages[joy], joy_axes, joy_scale)))
    else:
        fields.update(_topic(cmd, lambda: _twist_commands(messages[cmd])))
    cmd_times = fields["cmd_times"]
    # A held command stream lasts as long as its last command is held (hold_commands' rule).
    as_recorded = cmd_hold == 0 or (cmd_hold is None and is_regular(cmd_times))
    held_until = cmd_times[-1] + (0.0 if as_recorded else math.inf if cmd_hold is None else cmd_hold)
    spans = {
        f"scans {scan}": (fields["scan_times"][0], fields["scan_times"][-1]),
        f"odometry {odom}": (fields["odom_times"][0], fields["odom_times"][-1]),
        f"commands {command_topic}" + ("" if as_recorded else " (held)"): (cmd_times[0], held_until),
    }
    try:
        found, info["quality"] = check_streams(spans, cmd_times, fields["ranges"], skew)
    except ValueError as e:
        raise ValueError(f"bag {str(path)!r}: {e}") from e
    for message in found:
        _warn(info, message)

    t0, t1 = _window(fields, start, end, trim_idle, info)
    times, held, info["commands"] = hold_commands(
        fields["cmd_times"], fields["commands"], fields["odom_times"], fields["velocities"], cmd_hold
    )
    fields["cmd_times"], fields["commands"] = times, held
    odom_frame = messages[odom][0][1].header.frame_id
    if map is not None:
        fields["static_map"] = _topic(map, lambda: _static_map(messages[map], odom_frame, info))
    try:
        demo = Demonstration(**fields, goal=fields["poses"][-1], meta={"import": info})
        if t0 is not None:
            demo = demo.slice(t0, t1)
    except ValueError as e:
        raise ValueError(f"bag {str(path)!r}: {e}") from e

    if given_goal is not None:
        x, y, yaw = given_goal
        source = "given"
        if yaw is None:
            yaw, source = float(demo.poses[-1, 2]), "given (heading of the final pose)"
    elif goal is not None:
        x, y, yaw = _topic(goal, lambda: _goal(messages[goal], odom_frame, info))
        source = f"last message on {goal}"
    else:
        x, y, yaw = (float(v) for v in demo.poses[-1])
        source = "the final odometry pose (no goal topic or coordinates given)"
    _check_goal(x, y, demo, info)
    info["goal"] = dict(source=source, x=float(x), y=float(y), yaw=float(yaw))
    return _replace(demo, goal=(x, y, yaw), meta={"import": info})


def write_bag(
    demo: Demonstration,
    path,
    version=1,
    storage="sqlite3",
    *,
    laser_pose=(0.0, 0.0, 0.0),
    stamp_offset=0.0,
    tf_topic="/tf_static",
) -> None:
    """Write ``demo`` as a bag that :func:`read_bag` (and ROS tools) read back.

    ``version=1`` writes a ROS 1 ``.bag`` file (``storage`` is then ignored); ``version=2`` a
    ROS 2 bag directory with ``storage`` ``"sqlite3"`` or ``"mcap"``.  Topics: ``/scan``
    (LaserScan, ranges as float32), ``/odom`` (Odometry), ``/cmd_vel`` (Twist),
    ``/move_base_simple/goal`` (PoseStamped, at the first time stamp) and ``/map``
    (OccupancyGrid, if the demonstration has one) and ``/tf_static`` (TFMessage: the laser
    frame ``base_laser`` at ``laser_pose`` = (x, y, yaw) in ``base_link``).  The scans are
    written as they are, i.e. as a laser at ``laser_pose`` saw them; with the default
    (at the base origin, facing forward) reading gives the demonstration back.  Header stamps
    are the receive times plus ``stamp_offset`` seconds, so by default either reading mode
    gives the same clock (a non-zero offset imitates a sensor on another clock).  ``tf_topic``
    ``"/tf"`` publishes the mount on ``/tf`` only, as robots without a static publisher do.
    Existing paths are not overwritten.
    """
    if tf_topic not in TF_TOPICS:
        raise ValueError(f"tf_topic must be one of {', '.join(TF_TOPICS)}, got {tf_topic!r}")
    path = Path(path)
    if path.exists():
        raise ValueError(f"{str(path)!r} exists already; write_bag does not overwrite")
    if version == 1:
        if path.suffix != ".bag":
            raise ValueError(f"a ROS 1 bag path must end in .bag (readers rely on it), got {str(path)!r}")
        typestore = get_typestore(Stores.ROS1_NOETIC)
        # Noetic's store lacks tf2_msgs; its ROS 1 definition is this one line.
        typestore.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", TF_MESSAGE))
        writer = Writer1(path)
        serialize = typestore.serialize_ros1
    elif version == 2:
        plugins = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
        if storage not in plugins:
            raise ValueError(f"storage must be 'sqlite3' or 'mcap', got {storage!r}")
        typestore = get_typestore(Stores.ROS2_HUMBLE)
        writer = Writer2(path, version=Writer2.VERSION_LATEST, storage_plugin=plugins[storage])
        serialize = typestore.serialize_cdr
    else:
        raise ValueError(f"version must be 1 (ROS 1 .bag) or 2 (ROS 2 bag directory), got {version!r}")

    make = _MessageFactory(typestore, float(stamp_offset))
    start = min(demo.scan_times[0], demo.odom_times[0], demo.cmd_times[0])
    mount = _pose_triple(laser_pose, "laser_pose")
    streams = [
        ("/scan", LASER_SCAN, demo.scan_times, make.scans(demo)),
        ("/odom", ODOMETRY, demo.odom_times, make.odometry(demo)),
        ("/cmd_vel", TWIST, demo.cmd_times, make.twists(demo)),
        ("/move_base_simple/goal", POSE_STAMPED, [start], [make.goal(demo, start)]),
        (tf_topic, TF_MESSAGE, [start], [make.tf_static("base_link", "base_laser", mount, start)]),
    ]
    if demo.static_map is not None:
        streams.append(("/map", OCCUPANCY_GRID, [start], [make.static_map(demo.static_map, start)]))

    with writer:
        connections = [
            writer.add_connection(topic, msgtype, typestore=typestore) for topic, msgtype, _, _ in streams
        ]
        # Written in global time order, as a recorder would, so every storage's index is sorted.
        timed = [[(_nanoseconds(t), i) for t in times] for i, (_, _, times, _) in enumerate(streams)]
        messages = [iter(msgs) for _, _, _, msgs in streams]
        for ns, i in heapq.merge(*timed):
            msg = next(messages[i])
            writer.write(connections[i], ns, serialize(msg, connections[i].msgtype))


def _read_topics(path, wanted, optional, use_header_stamps, progress):
    """``{topic: [(time, message), ...]}`` for the wanted topics, after checking their types,
    and for those ``optional`` topics the bag has with the expected type; and for each wanted
    topic with headers the largest |header.stamp - receive time|."""
    with AnyReader([path], default_typestore=get_typestore(Stores.LATEST)) as reader:
        topics = reader.topics
        for topic, types in wanted.items():
            if topic not in topics:
                raise _TopicError(f"bag {str(path)!r} has no topic {topic!r}; it has {sorted(topics)}")
            found = topics[topic].msgtype
            if found not in types:
                raise _TopicError(
                    f"topic {topic!r} in bag {str(path)!r} carries "
                    f"{found or 'several message types'}, expected {' or '.join(types)}"
                )
        present = {t for t, types in optional.items() if t in topics and topics[t].msgtype in types}
        connections = [c for c in reader.connections if c.topic in wanted or c.topic in present]
        messages = {topic: [] for topic in [*wanted, *present]}
        skew = {}
        total = sum(topics[topic].msgcount for topic in messages)
        show = sys.stderr.isatty() if progress is None else bool(progress)
        for connection, receive_ns, raw in tqdm(
            reader.messages(connections=connections),
            total=total,
            disable=not show,
            unit="msg",
            desc=f"reading {path.name}",
        ):
            msg = reader.deserialize(raw, connection.msgtype)
            t = receive_ns // 1_000_000_000 + (receive_ns % 1_000_000_000) * 1e-9
            if hasattr(msg, "header"):
                stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
                skew[connection.topic] = max(skew.get(connection.topic, 0.0), abs(stamp - t))
                if use_header_stamps:
                    t = stamp
            messages[connection.topic].append((t, msg))
    for topic in wanted:
        if not messages[topic]:
            raise _TopicError(f"topic {topic!r} in bag {str(path)!r} has no messages")
    return messages, skew


BAG_KINDS = "a ROS 1 .bag file or a ROS 2 bag directory (metadata.yaml with .db3 or .mcap files)"

_OTHER_KINDS = {
    ".npz": "a demonstration .npz (already imported)",
    ".json": "a model .json from appld tune",
    ".yaml": "a YAML file (a ROS 2 bag's metadata.yaml? give its directory)",
    ".db3": "a ROS 2 storage file (give its directory)",
    ".mcap": "a ROS 2 storage file (give its directory)",
}


def _refuse_other_kinds(path):
    """A clear message naming the expected kinds for a path that is evidently no bag."""
    if path.is_file():
        if path.suffix in _OTHER_KINDS:
            raise ValueError(f"bag {str(path)!r} is {_OTHER_KINDS[path.suffix]}; expected {BAG_KINDS}")
        if path.suffix != ".bag":
            raise ValueError(
                f"bag {str(path)!r}: a ROS 1 bag file must end in .bag; a ROS 2 bag is read from its "
                f"directory (expected {BAG_KINDS})"
            )
    elif path.is_dir() and not (path / "metadata.yaml").is_file():
        raise ValueError(f"bag {str(path)!r} is a directory without metadata.yaml; expected {BAG_KINDS}")


def _topic(topic, convert):
    """Run one topic's conversion, naming the topic in any ``ValueError`` it raises."""
    try:
        return convert()
    except ValueError as e:
        raise ValueError(f"topic {topic!r}: {e}") from e


def _times(received):
    times = np.array([t for t, _ in received], dtype=np.float64)
    i = first_non_increasing(times)
    if i is not None:
        raise ValueError(
            f"time stamps must strictly increase; message {i + 1} at {times[i + 1]:.9f} s "
            f"follows message {i} at {times[i]:.9f} s"
        )
    return times


def _scans(received):
    first = received[0][1]
    geometry = (first.angle_min, first.angle_increment, first.range_min, first.range_max, len(first.ranges))
    ranges = np.empty((len(received), geometry[-1]), dtype=np.float64)
    for i, (_, msg) in enumerate(received):
        here = (msg.angle_min, msg.angle_increment, msg.range_min, msg.range_max, len(msg.ranges))
        if here != geometry:
            raise ValueError(
                f"scan {i} has (angle_min, angle_increment, range_min, range_max, beams) "
                f"= {here}, but the first scan has {geometry}"
            )
        ranges[i] = msg.ranges
    with np.errstate(invalid="ignore"):
        no_return = ~((ranges >= first.range_min) & (ranges <= first.range_max))
    ranges[no_return] = np.inf
    angle_min, angle_increment, range_min, range_max, _ = (float(x) for x in geometry)
    return dict(
        scan_times=_times(received),
        ranges=ranges,
        angle_min=angle_min,
        angle_increment=angle_increment,
        range_min=range_min,
        range_max=range_max,
    )


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _odometry(received):
    poses = np.array(
        [(m.pose.pose.position.x, m.pose.pose.position.y, _yaw(m.pose.pose.orientation)) for _, m in received]
    )
    velocities = np.array([(m.twist.twist.linear.x, m.twist.twist.angular.z) for _, m in received])
    return dict(odom_times=_times(received), poses=poses, velocities=velocities)


def _twist_commands(received):
    twists = [m.twist if hasattr(m, "twist") else m for _, m in received]
    return dict(cmd_times=_times(received), commands=np.array([(t.linear.x, t.angular.z) for t in twists]))


def _joy_commands(received, axes, scale):
    axes = tuple(int(a) for a in axes)
    scale = tuple(float(s) for s in scale)
    if len(axes) != 2 or len(scale) != 2 or min(axes) < 0:
        raise ValueError(
            f"joy_axes and joy_scale must be (v, ω) pairs of non-negative axis indices "
            f"and scales, got {axes} and {scale}"
        )
    commands = np.empty((len(received), 2))
    for i, (_, msg) in enumerate(received):
        if max(axes) >= len(msg.axes):
            raise ValueError(
                f"Joy message {i} has {len(msg.axes)} axes; joy_axes={axes} needs {max(axes) + 1}"
            )
        commands[i] = scale[0] * msg.axes[axes[0]], scale[1] * msg.axes[axes[1]]
    return dict(cmd_times=_times(received), commands=commands)


def _frame(name):
    # tf2 frame ids carry no leading slash; ROS 1 recordings often do.
    return name.lstrip("/")


def _pose_triple(value, name):
    try:
        pose = [float(v) for v in value]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers (x, y, yaw), got {value!r}") from None
    if len(pose) != 3 or not all(math.isfinite(v) for v in pose):
        raise ValueError(f"{name} must be three finite numbers (x, y, yaw), got {value!r}")
    return pose


def _mount(messages, scan_frame, base_frame, laser_pose, info):
    """The laser's 4 × 4 pose in the base frame, or None when the scans are already there."""
    if laser_pose is not None:
        matrix = planar_pose(*_pose_triple(laser_pose, "laser_pose"))
        info["laser_mount"] = dict(source="laser_pose", **mount_summary(matrix))
        return matrix
    if not scan_frame or scan_frame == base_frame:
        info["laser_mount"] = dict(source="scan already in the base frame")
        return None
    edges = {}
    for topic in TF_TOPICS:  # /tf_static first: its links win over /tf's
        for _, msg in messages.get(topic, ()):
            for tf in msg.transforms:
                key = (_frame(tf.header.frame_id), _frame(tf.child_frame_id))
                if key not in edges:
                    t, q = tf.transform.translation, tf.transform.rotation
                    edges[key] = transform_matrix((t.x, t.y, t.z), (q.x, q.y, q.z, q.w))
    matrix, path = chain(edges, base_frame, scan_frame)
    if matrix is None:
        _warn(
            info,
            f"scans are in frame {scan_frame!r} but the robot's base frame (the odometry's child_frame_id) "
            f"is {base_frame or '(not named)'!r}, and no /tf_static or /tf transform connects them; "
            f"the scans are used as if the laser sat at the base origin facing forward "
            f"(give its mount with laser_pose / --laser-pose x,y,yaw)",
        )
        info["laser_mount"] = dict(source="none (no transform found)")
        return None
    info["laser_mount"] = dict(source="tf", frames=path, **mount_summary(matrix))
    return matrix


def _warn(info, message):
    info["warnings"].append(message)
    warnings.warn(message, stacklevel=3)


def _check_frame(msg, odom_frame, what, info):
    if msg.header.frame_id != odom_frame:
        _warn(
            info,
            f"{what} is in frame {msg.header.frame_id!r} but odometry in {odom_frame!r}; "
            f"no transform is applied",
        )


def _goal(received, odom_frame, info):
    msg = received[-1][1]
    _check_frame(msg, odom_frame, "goal", info)
    return msg.pose.position.x, msg.pose.position.y, _yaw(msg.pose.orientation)


def _goal_coordinates(value):
    """(x, y, yaw or None) from a sequence or an "x,y[,yaw]" string."""
    parts = value.split(",") if isinstance(value, str) else value
    try:
        numbers = [float(v) for v in parts]
    except (TypeError, ValueError):
        raise ValueError(f"goal must be x,y or x,y,yaw (numbers, odometry frame), got {value!r}") from None
    if len(numbers) not in (2, 3):
        raise ValueError(f"goal must be x,y or x,y,yaw, got {len(numbers)} numbers: {value!r}")
    if not all(math.isfinite(v) for v in numbers):
        raise ValueError(f"goal ({', '.join(f'{v:g}' for v in numbers)}) must be finite")
    return numbers[0], numbers[1], numbers[2] if len(numbers) == 3 else None


GOAL_DISTANCE = 1.0
"""Metres between goal and the drive's end beyond which the goal is reported."""


def _check_goal(x, y, demo, info):
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"goal ({x:g}, {y:g}) must be finite")
    grid = demo.static_map
    if grid is not None:
        height, width = grid.occupancy.shape
        x0, y0 = grid.map_origin
        x1, y1 = x0 + width * grid.map_resolution, y0 + height * grid.map_resolution
        if not (x0 <= x < x1 and y0 <= y < y1):
            _warn(
                info,
                f"goal ({x:.3f}, {y:.3f}) lies outside the static map "
                f"[{x0:.3f}, {x1:.3f}) × [{y0:.3f}, {y1:.3f})",
            )
    ex, ey = demo.poses[-1, :2]
    distance = math.hypot(x - ex, y - ey)
    if distance > GOAL_DISTANCE:
        _warn(
            info,
            f"goal ({x:.3f}, {y:.3f}) is {distance:.2f} m from where the drive ended ({ex:.3f}, {ey:.3f})",
        )


def _window(fields, start, end, trim_idle, info):
    """[t0, t1) to keep: the hand cut, then idle ends trimmed; (None, None) keeps everything."""
    names = ("scan_times", "odom_times", "cmd_times")
    first = min(float(fields[n][0]) for n in names)
    last = max(float(fields[n][-1]) for n in names)
    for value, name in ((start, "start"), (end, "end")):
        if value is not None and not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number of seconds, got {value}")
    t0 = first if start is None else first + float(start)
    t1 = last if end is None else first + float(end)
    if not t0 < t1:
        raise ValueError(
            f"the cut [start {start} s, end {end} s] keeps nothing of the recording's {last - first:.2f} s "
            f"(seconds from its first sample)"
        )
    lead = tail = 0.0
    if trim_idle:
        cmd = (fields["cmd_times"] >= t0) & (fields["cmd_times"] <= t1)
        odo = (fields["odom_times"] >= t0) & (fields["odom_times"] <= t1)
        span = active_span(
            fields["cmd_times"][cmd],
            fields["commands"][cmd],
            fields["odom_times"][odo],
            fields["velocities"][odo],
        )
        if span is None:
            _warn(info, "the robot never moves and no command asks it to: nothing was demonstrated")
        else:
            if span[0] - t0 > IDLE_MIN:
                lead = span[0] - IDLE_PAD - t0
                t0 = span[0] - IDLE_PAD
            if t1 - span[1] > IDLE_MIN:
                tail = t1 - span[1] - IDLE_PAD
                t1 = span[1] + IDLE_PAD
    info["window"] = dict(
        start_s=t0 - first,
        end_s=t1 - first,
        recording_s=last - first,
        idle_leading_s=lead,
        idle_trailing_s=tail,
    )
    if (t0, t1) == (first, last):
        return None, None
    return t0, float(np.nextafter(t1, np.inf))


def _replace(demo, **changes):
    fields = {name: getattr(demo, name) for name in ARRAYS + SCAN_GEOMETRY}
    fields.update(
        static_map=demo.static_map, region_labels=demo.region_labels, region_names=demo.region_names
    )
    fields.update(changes)
    return Demonstration(**fields)


def _static_map(received, odom_frame, info):
    msg = received[-1][1]
    _check_frame(msg, odom_frame, "map", info)
    info = msg.info
    if abs(_yaw(info.origin.orientation)) > 1e-9:
        raise ValueError(
            f"map origin is rotated by {_yaw(info.origin.orientation)} rad; rotated maps are not supported"
        )
    data = np.asarray(msg.data, dtype=np.int8)
    if data.size != info.width * info.height:
        raise ValueError(f"map data has {data.size} cells, info says {info.width} × {info.height}")
    return StaticMap(
        occupancy=data.reshape(info.height, info.width),
        map_resolution=float(info.resolution),
        map_origin=(info.origin.position.x, info.origin.position.y),
    )


def _nanoseconds(t):
    """Seconds → integer nanoseconds without the float64 rounding of ``t · 1e9``."""
    seconds = math.floor(t)
    return seconds * 1_000_000_000 + round((t - seconds) * 1e9)


class _MessageFactory:
    """Builds typestore message objects, hiding the ROS 1 / ROS 2 header difference."""

    def __init__(self, typestore, stamp_offset=0.0):
        self.types = typestore.types
        self.ros1 = "seq" in self.types["std_msgs/msg/Header"].__dataclass_fields__
        self.stamp_offset = stamp_offset

    def _header(self, t, frame, seq=0):
        ns = _nanoseconds(t + self.stamp_offset)
        stamp = self.types["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        extra = {"seq": seq} if self.ros1 else {}
        return self.types["std_msgs/msg/Header"](stamp=stamp, frame_id=frame, **extra)

    def _vector(self, x=0.0, y=0.0, z=0.0):
        return self.types["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    def _pose(self, x, y, yaw):
        t = self.types
        return t["geometry_msgs/msg/Pose"](
            position=t["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
            orientation=t["geometry_msgs/msg/Quaternion"](
                x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)
            ),
        )

    def scans(self, demo):
        scan_time = float(np.median(np.diff(demo.scan_times))) if len(demo.scan_times) > 1 else 0.0
        angle_max = demo.angle_min + demo.angle_increment * (demo.ranges.shape[1] - 1)
        for i, (t, ranges) in enumerate(zip(demo.scan_times, demo.ranges)):
            yield self.types[LASER_SCAN](
                header=self._header(t, "base_laser", i),
                angle_min=demo.angle_min,
                angle_max=angle_max,
                angle_increment=demo.angle_increment,
                time_increment=0.0,
                scan_time=scan_time,
                range_min=demo.range_min,
                range_max=demo.range_max,
                ranges=ranges.astype(np.float32),
                intensities=np.empty(0, dtype=np.float32),
            )

    def odometry(self, demo):
        t = self.types
        zeros = np.zeros(36)
        for i, (stamp, (x, y, yaw), (v, w)) in enumerate(zip(demo.odom_times, demo.poses, demo.velocities)):
            yield t[ODOMETRY](
                header=self._header(stamp, "odom", i),
                child_frame_id="base_link",
                pose=t["geometry_msgs/msg/PoseWithCovariance"](pose=self._pose(x, y, yaw), covariance=zeros),
                twist=t["geometry_msgs/msg/TwistWithCovariance"](
                    twist=t[TWIST](linear=self._vector(x=v), angular=self._vector(z=w)), covariance=zeros
                ),
            )

    def tf_static(self, parent, child, pose, t):
        x, y, yaw = pose
        q = self._pose(x, y, yaw).orientation
        transform = self.types["geometry_msgs/msg/Transform"](translation=self._vector(x=x, y=y), rotation=q)
        stamped = self.types["geometry_msgs/msg/TransformStamped"](
            header=self._header(t, parent), child_frame_id=child, transform=transform
        )
        return self.types[TF_MESSAGE](transforms=[stamped])

    def twists(self, demo):
        for v, w in demo.commands:
            yield self.types[TWIST](linear=self._vector(x=v), angular=self._vector(z=w))

    def goal(self, demo, t):
        return self.types[POSE_STAMPED](header=self._header(t, "odom"), pose=self._pose(*demo.goal))

    def static_map(self, grid, t):
        height, width = grid.occupancy.shape
        info = self.types["nav_msgs/msg/MapMetaData"](
            map_load_time=self._header(t, "odom").stamp,
            resolution=grid.map_resolution,
            width=width,
            height=height,
            origin=self._pose(*grid.map_origin, 0.0),
        )
        # uint8 255 is int8 -1, ROS's "unknown"; 0..100 are the same in both.
        data = grid.occupancy.reshape(-1).view(np.int8)
        return self.types[OCCUPANCY_GRID](header=self._header(t, "odom"), info=info, data=data)
