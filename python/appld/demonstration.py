"""A teleoperated demonstration: what the robot sensed and what the operator commanded.

APPLD learns planner parameters by replaying a demonstration, so everything downstream
(segmentation, CMA-ES tuning through the C++ core, evaluation) reads it from this one
validated container.  Validation happens once, here, so that bad input is a clear
``ValueError`` naming the field instead of a crash or silent garbage inside C code.

All numeric arrays are stored as C-contiguous float64 (label codes as int64) so the C++ core
can take them zero-copy, and they are made read-only so the checks made on construction
stay true for the object's lifetime.  Time stamps are absolute seconds (whatever clock the
source used, e.g. ROS time); nothing is shifted to start at zero.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
import zipfile
import zlib
from dataclasses import dataclass

import numpy as np

from appld.native.demo import demo_limits, grid_limits

FORMAT_VERSION = 1

ARRAYS = ("scan_times", "ranges", "odom_times", "poses", "velocities", "cmd_times", "commands", "goal")
"""The array fields every demonstration has (read-only float64), as the .npz stores them."""

SCAN_GEOMETRY = ("angle_min", "angle_increment", "range_min", "range_max")
"""The scalar fields: the scans' geometry."""
"""Version of the ``.npz`` layout written by :meth:`Demonstration.save`."""

OCCUPIED = 100
UNKNOWN = 255


@dataclass(frozen=True, eq=False)
class StaticMap:
    """A static occupancy grid, laid out like ``nav_msgs/OccupancyGrid`` but stored as uint8.

    ``occupancy`` is H × W: 0 free, 1..99 occupancy probability in percent, 100 occupied,
    255 unknown.  ROS's int8 ``-1`` (unknown) is accepted and stored as 255, because uint8
    is what the C++ costmap code consumes.  Row index is y, column index is x: cell (r, c)
    covers ``[map_origin[0] + c·res, +res) × [map_origin[1] + r·res, +res)``, i.e.
    ``map_origin`` is the world (x, y) of the outer corner of cell (0, 0).  Rotated map
    origins are not represented (ROS maps essentially never use them; the bag reader rejects
    them rather than drop the rotation).
    """

    occupancy: np.ndarray
    map_resolution: float
    map_origin: np.ndarray

    def __post_init__(self):
        grid = np.asarray(self.occupancy)
        if grid.ndim != 2 or grid.shape[0] == 0 or grid.shape[1] == 0:
            raise ValueError(f"static_map.occupancy must be a non-empty 2-D array, got shape {grid.shape}")
        if not np.issubdtype(grid.dtype, np.integer):
            raise ValueError(f"static_map.occupancy must hold integers, got dtype {grid.dtype}")
        wide = grid.astype(np.int64)
        bad = ~(((wide >= 0) & (wide <= OCCUPIED)) | (wide == UNKNOWN) | (wide == -1))
        if bad.any():
            value = wide[bad].flat[0]
            raise ValueError(
                f"static_map.occupancy values must be 0..100, 255 or -1 (unknown); found {value}"
            )
        wide[wide == -1] = UNKNOWN
        object.__setattr__(self, "occupancy", _frozen(wide.astype(np.uint8)))

        resolution = _finite_float(self.map_resolution, "static_map.map_resolution")
        finest, coarsest, max_cells = grid_limits()
        if not finest <= resolution <= coarsest:
            raise ValueError(
                f"static_map.map_resolution must be within [{finest:g}, {coarsest:g}] m per cell, "
                f"got {resolution}"
            )
        if grid.size > max_cells:
            raise ValueError(
                f"static_map.occupancy has {grid.shape[1]} x {grid.shape[0]} cells, "
                f"more than the limit of {max_cells}"
            )
        object.__setattr__(self, "map_resolution", resolution)

        origin = _float_array(self.map_origin, "static_map.map_origin")
        if origin.shape != (2,):
            raise ValueError(f"static_map.map_origin must be (x, y), got shape {origin.shape}")
        _require_finite(origin, "static_map.map_origin")
        object.__setattr__(self, "map_origin", _frozen(origin))

    def __repr__(self):
        h, w = self.occupancy.shape
        return (
            f"StaticMap({w}×{h} cells @ {self.map_resolution:g} m, "
            f"origin=({self.map_origin[0]:g}, {self.map_origin[1]:g}))"
        )


class Demonstration:
    """Time-stamped scans, odometry and demonstrated commands, plus the goal.

    Streams (each needs at least one sample and strictly increasing time stamps):

    - ``scan_times`` (n) and ``ranges`` (n × beams) with ``angle_min``, ``angle_increment``,
      ``range_min``, ``range_max`` as in ``sensor_msgs/LaserScan``.  ``+inf`` means no
      return; NaN is also read as "no return" and stored as ``+inf`` (drivers use both, and
      one convention downstream is simpler).  Negative ranges are an error.  Other values
      are kept as given; the bag reader is where LaserScan's out-of-[range_min, range_max]
      convention is applied.
    - ``odom_times`` (m), ``poses`` (m × 3: x, y, yaw), ``velocities`` (m × 2: v, ω).
    - ``cmd_times`` (k), ``commands`` (k × 2: v, ω) at the joystick rate.

    Plus ``goal`` (x, y, yaw), an optional :class:`StaticMap` ``static_map``, and optional
    evaluation-only ground truth ``region_labels`` (n int codes ≥ 0, one per scan) with
    optional ``region_names`` (``region_names[c]`` names code ``c``).

    ``meta`` is a JSON-serialisable dict of provenance and data-quality notes (the bag
    importer records what it did and what it warned about under ``meta["import"]``).  It is
    saved as a JSON string, so it round-trips through :meth:`save` / :meth:`load` without
    pickle, and :meth:`slice` carries it over.
    """

    def __init__(
        self,
        *,
        scan_times,
        ranges,
        angle_min,
        angle_increment,
        range_min,
        range_max,
        odom_times,
        poses,
        velocities,
        cmd_times,
        commands,
        goal,
        static_map=None,
        region_labels=None,
        region_names=None,
        meta=None,
    ):
        self.scan_times = _time_stamps(scan_times, "scan_times")
        self.ranges = _ranges(ranges, len(self.scan_times))
        self.angle_min = _finite_float(angle_min, "angle_min")
        self.angle_increment = _finite_float(angle_increment, "angle_increment")
        self.range_min = _finite_float(range_min, "range_min")
        self.range_max = _finite_float(range_max, "range_max")
        _check_scan_geometry(self)

        self.odom_times = _time_stamps(odom_times, "odom_times")
        self.poses = _samples(poses, "poses", len(self.odom_times), 3, "odom_times")
        self.velocities = _samples(velocities, "velocities", len(self.odom_times), 2, "odom_times")

        self.cmd_times = _time_stamps(cmd_times, "cmd_times")
        self.commands = _samples(commands, "commands", len(self.cmd_times), 2, "cmd_times")
        _check_limits(self)

        goal = _float_array(goal, "goal")
        if goal.shape != (3,):
            raise ValueError(f"goal must be (x, y, yaw), got shape {goal.shape}")
        _require_finite(goal, "goal")
        self.goal = _frozen(goal)

        if static_map is not None and not isinstance(static_map, StaticMap):
            raise ValueError(f"static_map must be a StaticMap or None, got {type(static_map).__name__}")
        self.static_map = static_map

        self.region_labels = _region_labels(region_labels, len(self.scan_times))
        self.region_names = _region_names(region_names, self.region_labels)
        self.meta = _meta(meta)

    @property
    def duration(self) -> float:
        """Seconds from the earliest to the latest time stamp of any stream."""
        first = min(self.scan_times[0], self.odom_times[0], self.cmd_times[0])
        last = max(self.scan_times[-1], self.odom_times[-1], self.cmd_times[-1])
        return float(last - first)

    @property
    def angles(self) -> np.ndarray:
        """Bearing of each beam (rad), ``angle_min + i·angle_increment``."""
        return self.angle_min + self.angle_increment * np.arange(self.ranges.shape[1])

    def command_count(self, t0: float, t1: float) -> int:
        """How many demonstrated commands lie at ``t0 <= t < t1``: those a BC loss of the
        segment (t0, t1) scores."""
        i0, i1 = np.searchsorted(self.cmd_times, [float(t0), float(t1)], side="left")
        return int(max(i1 - i0, 0))

    def slice(self, t0: float, t1: float) -> Demonstration:
        """A new demonstration with every stream restricted to ``t0 <= t < t1``.

        Goal, map and scan geometry carry over unchanged.  An empty stream would make an
        invalid demonstration, so it is reported by name rather than returned.
        """
        t0, t1 = float(t0), float(t1)
        if not t0 < t1:
            raise ValueError(f"slice needs t0 < t1, got [{t0}, {t1})")

        def window(times, name):
            keep = (times >= t0) & (times < t1)
            if not keep.any():
                raise ValueError(
                    f"slice [{t0}, {t1}) contains no {name} samples ({name} spans [{times[0]}, {times[-1]}])"
                )
            return keep

        scans = window(self.scan_times, "scan")
        odom = window(self.odom_times, "odom")
        cmds = window(self.cmd_times, "cmd")
        return Demonstration(
            scan_times=self.scan_times[scans],
            ranges=self.ranges[scans],
            angle_min=self.angle_min,
            angle_increment=self.angle_increment,
            range_min=self.range_min,
            range_max=self.range_max,
            odom_times=self.odom_times[odom],
            poses=self.poses[odom],
            velocities=self.velocities[odom],
            cmd_times=self.cmd_times[cmds],
            commands=self.commands[cmds],
            goal=self.goal,
            static_map=self.static_map,
            region_labels=None if self.region_labels is None else self.region_labels[scans],
            region_names=self.region_names,
            meta=self.meta,
        )

    def save(self, path) -> None:
        """Write to ``path`` exactly (no ``.npz`` suffix is appended) as a compressed npz.

        Only plain arrays are stored (``meta`` as one JSON string), so :meth:`load` can refuse
        pickles.  The file is written next to ``path`` under a temporary name and renamed over
        it, so a failed save leaves neither a partial file nor a changed old one.
        """
        path = os.fspath(path)
        if os.path.isdir(path):
            raise ValueError(f"cannot save the demonstration to {path!r}: it is a directory")
        directory = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(directory):
            raise ValueError(
                f"cannot save the demonstration to {path!r}: directory {directory!r} does not exist"
            )
        fields = {"format_version": np.int64(FORMAT_VERSION)}
        fields.update({name: getattr(self, name) for name in ARRAYS + SCAN_GEOMETRY})
        if self.static_map is not None:
            fields["map_occupancy"] = self.static_map.occupancy
            fields["map_resolution"] = self.static_map.map_resolution
            fields["map_origin"] = self.static_map.map_origin
        if self.region_labels is not None:
            fields["region_labels"] = self.region_labels
        if self.region_names is not None:
            fields["region_names"] = np.array(self.region_names, dtype=str)
        if self.meta:
            fields["meta_json"] = np.array(json.dumps(self.meta, sort_keys=True))
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".npz", dir=directory)
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez_compressed(f, **fields)
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise

    @classmethod
    def load(cls, path) -> Demonstration:
        """Read a file written by :meth:`save`; never unpickles.

        Any unreadable, truncated or incomplete file is a ``ValueError`` that names the path
        (and the field, when one is missing), and the content is re-validated.  A ROS bag or
        a model ``.json`` given here is named as such.
        """
        _refuse_other_kinds(path)
        try:
            with np.load(path, allow_pickle=False) as npz:
                fields = {name: npz[name] for name in npz.files}
        except FileNotFoundError:
            raise ValueError(f"demonstration file {os.fspath(path)!r} does not exist") from None
        # zipfile raises NotImplementedError for an unknown extract version and RuntimeError
        # for an entry flagged as encrypted (both found by tools/fuzz/fuzz_demo_load.py).
        except (
            OSError,
            EOFError,
            ValueError,
            NotImplementedError,
            RuntimeError,
            zipfile.BadZipFile,
            zlib.error,
        ) as e:
            raise ValueError(
                f"demonstration file {os.fspath(path)!r} is not a readable "
                f"demonstration .npz (corrupt or truncated?): {e}"
            ) from e

        def take(name):
            if name not in fields:
                raise ValueError(f"demonstration file {os.fspath(path)!r} lacks field {name!r}")
            return fields.pop(name)

        version = take("format_version")
        if version.shape != () or int(version) != FORMAT_VERSION:
            raise ValueError(
                f"demonstration file {os.fspath(path)!r} has format_version "
                f"{version!r}; this code reads version {FORMAT_VERSION}"
            )
        static_map = None
        if "map_occupancy" in fields:
            static_map = StaticMap(
                occupancy=take("map_occupancy"),
                map_resolution=take("map_resolution"),
                map_origin=take("map_origin"),
            )
        names = fields.pop("region_names", None)
        meta = fields.pop("meta_json", None)
        if meta is not None:
            try:
                meta = json.loads(str(meta))
            except ValueError as e:
                raise ValueError(
                    f"demonstration file {os.fspath(path)!r} has an unreadable meta_json: {e}"
                ) from e
        kwargs = {name: take(name) for name in ARRAYS + SCAN_GEOMETRY}
        return cls(
            **kwargs,
            static_map=static_map,
            region_labels=fields.pop("region_labels", None),
            region_names=None if names is None else [str(n) for n in names],
            meta=meta,
        )

    def __repr__(self):
        n, beams = self.ranges.shape
        parts = [
            f"duration={self.duration:.2f} s",
            f"{n} scans × {beams} beams{_rate(self.scan_times)}",
            f"{len(self.odom_times)} odom{_rate(self.odom_times)}",
            f"{len(self.cmd_times)} cmds{_rate(self.cmd_times)}",
            "goal=({:.2f}, {:.2f}, {:.2f})".format(*self.goal),
        ]
        if self.static_map is not None:
            parts.append(repr(self.static_map))
        if self.region_labels is not None:
            parts.append(f"{len(np.unique(self.region_labels))} labelled regions")
        return f"Demonstration({', '.join(parts)})"


DEMONSTRATION_KINDS = "a demonstration .npz written by appld simulate or appld import-bag"


def _refuse_other_kinds(path):
    """Name the expected kind when ``path`` is evidently a bag or a model, not a demonstration."""
    p = os.fspath(path)
    if os.path.isdir(p):
        bag = os.path.exists(os.path.join(p, "metadata.yaml"))
        raise ValueError(
            f"{p!r} is a directory{' (a ROS 2 bag)' if bag else ''}, not {DEMONSTRATION_KINDS}"
            + ("; convert it with appld import-bag" if bag else "")
        )
    if not os.path.isfile(p):
        return
    with open(p, "rb") as f:
        head = f.read(13)
    if head.startswith(b"#ROSBAG"):
        raise ValueError(f"{p!r} is a ROS 1 bag, not {DEMONSTRATION_KINDS}; convert it with appld import-bag")
    if head.lstrip()[:1] == b"{":
        raise ValueError(f"{p!r} looks like JSON (a model from appld tune?), not {DEMONSTRATION_KINDS}")


def _meta(value):
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ValueError(f"meta must be a dict, got {type(value).__name__}")
    try:
        # A copy through JSON: what save writes is exactly what the object holds.
        return json.loads(json.dumps(value, allow_nan=False))
    except (TypeError, ValueError) as e:
        raise ValueError(f"meta must be JSON-serialisable (no NaN): {e}") from None


def first_non_increasing(times: np.ndarray) -> int | None:
    """The first i with times[i + 1] <= times[i], or None when the clock strictly increases."""
    steps = np.diff(times)
    bad = steps <= 0
    return int(np.argmax(bad)) if bad.any() else None


def _rate(times):
    if len(times) < 2:
        return ""
    return f" @ {(len(times) - 1) / (times[-1] - times[0]):.1f} Hz"


def _frozen(array):
    array = np.ascontiguousarray(array)
    array.flags.writeable = False
    return array


def _float_array(value, name):
    try:
        # A copy, so freezing it never touches the caller's array.
        return np.array(value, dtype=np.float64, copy=True, order="C")
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be numeric: {e}") from None


def _finite_float(value, name):
    array = _float_array(value, name)
    if array.shape != ():
        raise ValueError(f"{name} must be a scalar, got shape {array.shape}")
    if not math.isfinite(array):
        raise ValueError(f"{name} must be finite, got {float(array)}")
    return float(array)


def _require_finite(array, name):
    bad = ~np.isfinite(array)
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"{name} must be finite; {name}{list(index)} = {array[index]}")


def _time_stamps(value, name):
    times = _float_array(value, name)
    if times.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {times.shape}")
    if len(times) == 0:
        raise ValueError(f"{name} is empty; at least one sample is needed")
    _require_finite(times, name)
    i = first_non_increasing(times)
    if i is not None:
        raise ValueError(
            f"{name} must be strictly increasing; {name}[{i + 1}] = {times[i + 1]} "
            f"follows {name}[{i}] = {times[i]}"
        )
    return _frozen(times)


def _samples(value, name, count, width, times_name):
    array = _float_array(value, name)
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(f"{name} must be N × {width}, got shape {array.shape}")
    if len(array) != count:
        raise ValueError(f"{name} has {len(array)} rows but {times_name} has {count} stamps")
    _require_finite(array, name)
    return _frozen(array)


def _ranges(value, count):
    ranges = _float_array(value, "ranges")
    if ranges.ndim != 2 or ranges.shape[1] == 0:
        raise ValueError(f"ranges must be a 2-D scans × beams array, got shape {ranges.shape}")
    if len(ranges) != count:
        raise ValueError(f"ranges has {len(ranges)} scans but scan_times has {count} stamps")
    ranges[np.isnan(ranges)] = np.inf
    negative = ranges < 0
    if negative.any():
        index = tuple(int(i) for i in np.argwhere(negative)[0])
        raise ValueError(f"ranges must be non-negative; ranges{list(index)} = {ranges[index]}")
    return _frozen(ranges)


def _check_limits(demo):
    """The C library's bounds (a wrong clock would otherwise size the replay by a stamp)."""
    max_duration, max_beams, max_samples = demo_limits()
    for name in ("scan_times", "odom_times", "cmd_times"):
        if len(getattr(demo, name)) > max_samples:
            raise ValueError(
                f"{name} has {len(getattr(demo, name))} samples, more than the limit of {max_samples}"
            )
    if demo.ranges.shape[1] > max_beams:
        raise ValueError(f"scans have {demo.ranges.shape[1]} beams, more than the limit of {max_beams}")
    if demo.duration > max_duration:
        raise ValueError(
            f"the streams span {demo.duration:.1f} s, more than the limit of {max_duration:g} s "
            "(a wrong clock, or a stamp from another recording?)"
        )


def _check_scan_geometry(demo):
    if demo.angle_increment == 0:
        raise ValueError("angle_increment must be non-zero")
    beams = demo.ranges.shape[1]
    span = (beams - 1) * abs(demo.angle_increment)
    # A single scan cannot cover more than one revolution; more beams than that means the
    # increment (or the beam count) is wrong, e.g. degrees given where radians are expected.
    if span > 2 * math.pi + 1e-6:
        raise ValueError(
            f"{beams} beams at angle_increment {demo.angle_increment} span {span:.3f} rad, "
            f"more than a full revolution"
        )
    if demo.range_min < 0:
        raise ValueError(f"range_min must be non-negative, got {demo.range_min}")
    if not demo.range_max > demo.range_min:
        raise ValueError(f"range_max ({demo.range_max}) must exceed range_min ({demo.range_min})")


def _region_labels(value, count):
    if value is None:
        return None
    labels = np.asarray(value)
    if labels.ndim != 1 or len(labels) != count:
        raise ValueError(f"region_labels must hold one label per scan ({count}), got shape {labels.shape}")
    if not np.issubdtype(labels.dtype, np.integer):
        raise ValueError(f"region_labels must be integer codes, got dtype {labels.dtype}")
    if (labels < 0).any():
        raise ValueError(f"region_labels must be non-negative, found {labels.min()}")
    return _frozen(labels.astype(np.int64))


def _region_names(value, labels):
    if value is None:
        return None
    if labels is None:
        raise ValueError("region_names given without region_labels")
    names = tuple(value)
    if not all(isinstance(n, str) for n in names):
        raise ValueError("region_names must be strings")
    if labels.max() >= len(names):
        raise ValueError(
            f"region_labels uses code {labels.max()} but region_names has only {len(names)} names"
        )
    return names
