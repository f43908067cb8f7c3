"""The planner core seen from Python: parameter specs, worlds with a simulated LiDAR, and
local planners that turn one scan into one command.

Parameter spaces are read from the C++ library, never repeated here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields

import numpy as np

from appld.native.binding import array_ptr, c_default, check, ffi, lib, robot_arg


@dataclass(frozen=True)
class ParamSpec:
    """One tunable planner parameter, with the ROS name the planner reads."""

    name: str
    default: float
    lower: float
    upper: float
    integer: bool


def planner_kinds() -> list[str]:
    """Planner names the library knows."""
    return [
        ffi.string(lib().appld_planner_kind_name(i)).decode() for i in range(lib().appld_planner_kind_count())
    ]


def planner_spec(kind: str, robot=None) -> list[ParamSpec]:
    """The parameter space of planner `kind` ("dwa", "eband"), in the planner's order, on
    `robot` (None: the kind's built-in robot; a name, a profile or its JSON): the robot's
    defaults, and search bounds that stop at its own speed limits."""
    if not isinstance(kind, str):
        raise TypeError(f"planner kind must be a string, got {type(kind).__name__}")
    n = ffi.new("int32_t *")
    r = robot_arg(robot)
    check(lib().appld_robot_spec_size(kind.encode(), r, n))
    out = []
    spec = ffi.new("appld_param_spec *")
    for i in range(n[0]):
        check(lib().appld_robot_spec_get(kind.encode(), r, i, spec))
        out.append(
            ParamSpec(
                ffi.string(spec.name).decode(), spec.default_value, spec.lower, spec.upper, bool(spec.integer)
            )
        )
    return out


def planner_preset(kind: str, preset: str, robot=None) -> dict:
    """A named parameter set of planner `kind` ("default": the robot's own values;
    "expert" for "eband") on `robot` (see `planner_spec`)."""
    spec = planner_spec(kind, robot)
    values = np.empty(len(spec))
    check(
        lib().appld_robot_preset(
            kind.encode(), robot_arg(robot), preset.encode(), array_ptr(values, "values"), values.size
        )
    )
    return {p.name: (int(v) if p.integer else float(v)) for p, v in zip(spec, values)}


def param_vector(kind: str, params, robot=None, spec=None) -> np.ndarray:
    """θ as a float64 vector in spec order from a mapping (missing names take their
    defaults on `robot`) or a full sequence; unknown names are an error."""
    spec = planner_spec(kind, robot) if spec is None else spec
    values = np.array([p.default for p in spec], dtype=np.float64)
    if params is None:
        return values
    if isinstance(params, Mapping):
        index = {p.name: i for i, p in enumerate(spec)}
        for name, value in params.items():
            if name not in index:
                raise ValueError(f"unknown {kind} parameter '{name}' (known: {', '.join(index)})")
            values[index[name]] = float(value)
        return values
    seq = np.asarray(params, dtype=np.float64)
    if seq.shape != values.shape:
        raise ValueError(
            f"{kind} takes {len(spec)} parameters ({', '.join(p.name for p in spec)}), got {seq.size}"
        )
    return np.ascontiguousarray(seq)


def _lidar_default(name):
    return c_default("appld_lidar_config", "appld_lidar_default", name)


@dataclass(frozen=True)
class LidarConfig:
    """A planar LiDAR; the defaults are the C library's (``appld_lidar_default``), the
    Jackal's: 270°, 720 beams, 0.1–30 m."""

    fov: float = _lidar_default("fov")
    beams: int = _lidar_default("beams")
    range_min: float = _lidar_default("range_min")
    range_max: float = _lidar_default("range_max")
    noise_std: float = _lidar_default("noise_std")

    @property
    def angle_min(self) -> float:
        return self._geometry()[0]

    @property
    def angle_increment(self) -> float:
        return self._geometry()[1]

    def _geometry(self) -> tuple[float, float]:
        angle_min, increment = ffi.new("double *"), ffi.new("double *")
        check(lib().appld_lidar_geometry(self._c(), angle_min, increment))
        return float(angle_min[0]), float(increment[0])

    def _c(self):
        c = ffi.new("appld_lidar_config *")
        for f in fields(self):
            setattr(c, f.name, getattr(self, f.name))
        return c


@dataclass(frozen=True, eq=False)
class LaserScan:
    """One scan with sensor_msgs/LaserScan's fields; +inf (or NaN) = no return."""

    ranges: np.ndarray
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float

    @classmethod
    def from_lidar(cls, ranges, lidar: LidarConfig | None = None) -> LaserScan:
        """Interprets bare ranges with a LiDAR's geometry (their count must match)."""
        lidar = LidarConfig() if lidar is None else lidar
        ranges = np.asarray(ranges)
        if ranges.ndim != 1 or ranges.size != lidar.beams:
            raise ValueError(
                f"ranges must be a 1-D array of {lidar.beams} beams for this LiDAR, got shape {ranges.shape}"
            )
        return cls(ranges, lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)


class World:
    """A static occupancy grid in metres with a simulated LiDAR.

    `occupancy` is H × W, row index = y, non-zero = occupied; `origin` is the world (x, y)
    of cell (0, 0)'s lower-left corner.
    """

    def __init__(self, occupancy, resolution: float = 0.05, origin=(0.0, 0.0)):
        grid = np.asarray(occupancy)
        if grid.ndim != 2 or grid.size == 0:
            raise ValueError(f"occupancy must be a non-empty 2-D array, got shape {grid.shape}")
        self.occupancy = np.ascontiguousarray(grid != 0, dtype=np.uint8)
        self.resolution = float(resolution)
        ox, oy = _vector(origin, 2, "origin")
        self.origin = (float(ox), float(oy))
        out = ffi.new("appld_world **")
        h, w = self.occupancy.shape
        check(
            lib().appld_world_create(
                array_ptr(self.occupancy, "occupancy", np.uint8),
                w,
                h,
                self.resolution,
                self.origin[0],
                self.origin[1],
                out,
            )
        )
        self._handle = ffi.gc(out[0], lib().appld_world_destroy)

    def scan(self, pose, lidar: LidarConfig | None = None, seed: int = 0) -> LaserScan:
        """The scan seen from `pose` (x, y, yaw), with seeded Gaussian range noise."""
        lidar = LidarConfig() if lidar is None else lidar
        pose = _vector(pose, 3, "pose")
        ranges = np.empty(lidar.beams, dtype=np.float64)
        check(
            lib().appld_world_scan(
                self._handle,
                array_ptr(pose, "pose"),
                lidar._c(),
                int(seed) & 0xFFFFFFFFFFFFFFFF,
                array_ptr(ranges, "ranges"),
                ranges.size,
            )
        )
        return LaserScan(ranges, lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)


class LocalPlanner:
    """A local planner of the C++ core ("dwa" or "eband") with parameters θ.

    `params` is a mapping name → value (missing names keep their defaults) or a full
    vector in spec order; values outside their bounds are a ValueError.
    """

    kind = ""

    def __init__(self, params=None, *, kind: str | None = None, robot=None):
        if kind is not None:
            self.kind = kind
        out = ffi.new("appld_planner **")
        r = robot_arg(robot)
        check(lib().appld_planner_create_for(self.kind.encode(), r, out))
        self._handle = ffi.gc(out[0], lib().appld_planner_destroy)
        # The robot's JSON, every value explicit: what replay caches are keyed by.
        n = ffi.new("int64_t *")
        check(lib().appld_robot_profile_json(r, self.kind.encode(), ffi.NULL, 0, n))
        text = ffi.new("char[]", n[0] + 1)
        check(lib().appld_robot_profile_json(r, self.kind.encode(), text, n[0] + 1, n))
        self.robot = ffi.string(text).decode()
        self.spec = planner_spec(self.kind, self.robot)
        self.last_result: dict = {}
        self.set_params(params)

    @property
    def footprint(self) -> np.ndarray:
        """The outline the planner plans with (the robot's, padded), body frame, (N, 2)."""
        n = ffi.new("int64_t *")
        check(lib().appld_planner_footprint(self._handle, ffi.NULL, 0, n))
        out = np.empty((n[0], 2))
        check(lib().appld_planner_footprint(self._handle, array_ptr(out, "footprint"), n[0], n))
        return out

    def set_params(self, params) -> None:
        values = param_vector(self.kind, params, spec=self.spec)
        check(lib().appld_planner_set_params(self._handle, array_ptr(values, "params"), values.size))
        self.params = {p.name: (int(v) if p.integer else float(v)) for p, v in zip(self.spec, values)}

    def plan(self, scan, pose, velocity, goal, path=None) -> tuple[float, float]:
        """One control cycle: (v, ω) from a scan, the robot's pose (x, y, yaw) and velocity
        (v, ω), the goal (x, y, yaw) and optionally a global path (N × 2); without a path
        the planner runs Dijkstra on the scan's costmap toward the goal. The work done and
        the planner's reason for a zero command are left in `last_result`."""
        if not isinstance(scan, LaserScan):
            scan = LaserScan.from_lidar(scan)
        if scan.ranges.ndim != 1 or scan.ranges.size == 0:
            raise ValueError(f"scan ranges must be a non-empty 1-D array, got shape {scan.ranges.shape}")
        args, _keep = cycle_arguments(
            scan.ranges,
            (scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max),
            pose,
            velocity,
            goal,
            path,
        )
        return self._call(lib().appld_planner_plan_scan, *args)

    def plan_costmap(self, lethal, resolution, origin, pose, velocity, path) -> tuple[float, float]:
        """One control cycle on a costmap the caller has (a move_base local costmap):
        `lethal` is a 2-D array (row = y, column = x) whose non-zero cells are lethal
        (costmap_2d's 254 cells), `origin` the world (x, y) of cell (0, 0)'s lower-left
        corner, `path` the plan as an (N, 2) or (N, 3) array (x, y[, yaw]) in the same
        frame, whose last point inside the grid is the local goal (the e-band's bubbles
        take the yaws; without them, 0 and the local goal's at the end). The planner inflates
        with θ's own inflation_radius and keeps its state between calls. A negative v is
        a back-up."""
        lethal = np.asarray(lethal)
        if lethal.ndim != 2 or lethal.size == 0:
            raise ValueError(f"lethal must be a non-empty 2-D grid, got shape {lethal.shape}")
        grid = np.ascontiguousarray(lethal != 0, dtype=np.uint8)
        path = np.ascontiguousarray(path, dtype=np.float64)
        if path.ndim != 2 or path.shape[1] not in (2, 3) or len(path) == 0:
            raise ValueError(f"path must be an (N, 2) or (N, 3) array of plan points, got shape {path.shape}")
        ox, oy = _vector(origin, 2, "origin")
        pose, velocity = _vector(pose, 3, "pose"), _vector(velocity, 2, "velocity")
        return self._call(
            lib().appld_planner_plan_costmap,
            array_ptr(grid, "lethal", np.uint8),
            grid.shape[1],
            grid.shape[0],
            float(resolution),
            float(ox),
            float(oy),
            array_ptr(pose, "pose"),
            array_ptr(velocity, "velocity"),
            array_ptr(path, "path"),
            path.shape[0],
            path.shape[1],
        )

    def reset(self) -> None:
        """Forgets the state kept between cycles (e-band's band): the next cycle starts as
        on a new planner."""
        check(lib().appld_planner_reset(self._handle))

    def _call(self, plan, *args) -> tuple[float, float]:
        result = ffi.new("appld_plan_result *")
        check(plan(self._handle, *args, result))
        self.last_result = plan_result_dict(result)
        return float(result.v), float(result.omega)


class DwaPlanner(LocalPlanner):
    """base_local_planner's TrajectoryPlanner (dwa: true), on the Jackal unless `robot`
    says otherwise."""

    kind = "dwa"


class EbandPlanner(LocalPlanner):
    """eband_local_planner (differential drive), on the BWIBot (a circular robot of radius
    0.3 m) unless `robot` says otherwise. The band persists between cycles until
    :meth:`reset`."""

    kind = "eband"

    def band(self) -> np.ndarray:
        """The band after the last cycle as an (N, 4) array of bubble x, y, θ (heading)
        and expansion (free radius, m), from the robot's bubble to the last; (0, 4)
        before the first cycle and after :meth:`reset`."""
        n = ffi.new("int64_t *")
        check(lib().appld_planner_band(self._handle, ffi.NULL, 0, n))
        out = np.empty((n[0], 4), dtype=np.float64)
        if n[0]:
            check(lib().appld_planner_band(self._handle, array_ptr(out, "band"), n[0], n))
        return out


def cycle_arguments(ranges, geometry, pose, velocity, goal, path):
    """The C arguments of one planning cycle (scan, pose, velocity, goal, path, path
    length), checked, and the arrays that must outlive the call."""
    c_scan = ffi.new("appld_scan *")
    c_scan.angle_min, c_scan.angle_increment, c_scan.range_min, c_scan.range_max = geometry
    c_scan.ranges = array_ptr(ranges, "scan ranges", shape=(None,))
    c_scan.n_ranges = ranges.size
    pose = _vector(pose, 3, "pose")
    velocity = _vector(velocity, 2, "velocity")
    goal = _vector(goal, 3, "goal")
    path_ptr, n_path = ffi.NULL, 0
    if path is not None:
        if not isinstance(path, np.ndarray):
            path = np.asarray(path, dtype=np.float64)
        path_ptr = array_ptr(path, "path", shape=(None, 2))
        n_path = path.shape[0]
    args = (
        c_scan,
        array_ptr(pose, "pose"),
        array_ptr(velocity, "velocity"),
        array_ptr(goal, "goal"),
        path_ptr,
        n_path,
    )
    return args, (ranges, pose, velocity, goal, path)


def plan_result_dict(result) -> dict:
    """A C appld_plan_result as a plain dict (validity, reason, work counters)."""
    return {
        "valid": bool(result.valid),
        "goal_reached": bool(result.goal_reached),
        "reason": ffi.string(result.reason).decode(),
        "work": {
            f: getattr(result.work, f)
            for f in ("rollouts", "steps", "footprint_checks", "band_iterations", "bubbles")
        },
    }


def _vector(value, n: int, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (n,):
        raise ValueError(f"{name} must have {n} elements, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array.tolist()}")
    return np.ascontiguousarray(array)


__all__ = [
    "DwaPlanner",
    "EbandPlanner",
    "LaserScan",
    "LidarConfig",
    "LocalPlanner",
    "ParamSpec",
    "World",
    "param_vector",
    "planner_kinds",
    "planner_preset",
    "planner_spec",
]
