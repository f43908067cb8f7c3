"""The simulator seen from Python: a world with a robot that can be stepped by hand (the
human-like demonstrator does) or driven by a planner in the C++ closed loop.

A closed-loop run returns everything it recorded; `RunResult.to_demonstration()` makes
a `Demonstration` of it (the planted demonstrator uses that).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

from appld.demonstration import Demonstration, StaticMap
from appld.native.binding import (
    NativeError,
    array_ptr,
    c_default,
    check,
    ffi,
    lib,
    robot_arg,
    struct_defaults,
)
from appld.native.planning import LidarConfig, LocalPlanner, World, _vector, param_vector


def outcome_name(outcome: int) -> str:
    """The name of a closed-loop outcome code ("success", "collision", "stuck", "timeout",
    "aborted")."""
    name = lib().appld_outcome_name(int(outcome))
    if name == ffi.NULL:
        raise NativeError(f"unknown run outcome {outcome}")
    return ffi.string(name).decode()


def _run_default(name, convert=None):
    if convert is None:
        return c_default("appld_run_config", "appld_run_config_default", name)
    return field(
        default_factory=lambda: convert(struct_defaults("appld_run_config", "appld_run_config_default")[name])
    )


def _global_map_name(code: int) -> str:
    name = lib().appld_global_map_name(int(code))
    if name == ffi.NULL:
        raise NativeError(f"unknown global map code {code}")
    return ffi.string(name).decode()


@dataclass(frozen=True)
class RunConfig:
    """Closed-loop settings; `jitter` is the compute model's relative noise. The defaults
    are the C library's (``appld_run_config_default``): 50 Hz odometry, 10 Hz scans, a
    20 Hz controller, move_base replanning at 20 Hz, ε 0.25 s, a 60 s limit, and move_base's
    controller_patience 15 s, planner_patience 5 s, no oscillation timeout, recoveries on;
    `global_map` "known" (the world map) or "sensed" (built from the scans)."""

    odom_rate: float = _run_default("odom_rate")
    scan_rate: float = _run_default("scan_rate")
    controller_frequency: float = _run_default("controller_frequency")
    planner_frequency: float = _run_default("planner_frequency")
    epsilon: float = _run_default("epsilon")
    time_limit: float = _run_default("time_limit")
    goal_tolerance: float = _run_default("goal_tolerance")
    stuck_window: float = _run_default("stuck_window")
    stuck_distance: float = _run_default("stuck_distance")
    jitter: float = _run_default("jitter")
    seed: int = _run_default("seed")
    replan_every_scan: bool = _run_default("replan_every_scan", bool)
    controller_patience: float = _run_default("controller_patience")
    planner_patience: float = _run_default("planner_patience")
    oscillation_timeout: float = _run_default("oscillation_timeout")
    oscillation_distance: float = _run_default("oscillation_distance")
    recovery_behavior_enabled: bool = _run_default("recovery_behavior_enabled", bool)
    global_map: str = _run_default("global_map", _global_map_name)

    def _c(self):
        c = ffi.new("appld_run_config *")
        for f in fields(self):
            if f.name not in _INTEGER_FIELDS:
                setattr(c, f.name, float(getattr(self, f.name)))
        c.seed = int(self.seed) & 0xFFFFFFFFFFFFFFFF
        for name in _INTEGER_FIELDS[1:-1]:
            setattr(c, name, int(bool(getattr(self, name))))
        c.global_map = _global_map_code(self.global_map)
        return c


_INTEGER_FIELDS = ("seed", "replan_every_scan", "recovery_behavior_enabled", "global_map")


def _global_map_code(name: str) -> int:
    """The C code of a global map name ("known" or "sensed")."""
    code = 0
    while (known := lib().appld_global_map_name(code)) != ffi.NULL:
        if ffi.string(known).decode() == name:
            return code
        code += 1
    raise ValueError(f"unknown global_map {name!r} (known: known, sensed)")


@dataclass(frozen=True, eq=False)
class RunResult:
    """A closed-loop run: outcome ("success", "collision", "stuck", "timeout", "aborted"),
    end time, why it ended (`reason`), and the recorded streams (odometry rows t, x, y,
    yaw, v, ω; wheel commands per tick t, v, ω; scans; planner cycles start, publish, v,
    ω, context, reason index). `cycle_reasons` names each cycle's planner reason ("" for
    a plain command); `recoveries` lists move_base's recovery behaviours as (start time,
    behaviour, trigger)."""

    outcome: str
    time: float
    odom: np.ndarray
    commands: np.ndarray
    scan_times: np.ndarray
    ranges: np.ndarray
    cycles: np.ndarray
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    goal: tuple
    static_map: StaticMap | None = None
    reason: str = ""
    reasons: tuple = ()
    recoveries: tuple = ()

    @property
    def cycle_reasons(self) -> list:
        return [self.reasons[int(k)] for k in self.cycles[:, 5]]

    @property
    def success(self) -> bool:
        return self.outcome == "success"

    def to_demonstration(self, region_labels=None, region_names=None) -> Demonstration:
        return Demonstration(
            scan_times=self.scan_times,
            ranges=self.ranges,
            angle_min=self.angle_min,
            angle_increment=self.angle_increment,
            range_min=self.range_min,
            range_max=self.range_max,
            odom_times=self.odom[:, 0],
            poses=self.odom[:, 1:4],
            velocities=self.odom[:, 4:6],
            cmd_times=self.commands[:, 0],
            commands=self.commands[:, 1:3],
            goal=self.goal,
            static_map=self.static_map,
            region_labels=region_labels,
            region_names=region_names,
        )


class Simulator:
    """A robot in a world (an `appld.World` or a `appld.sim.WorldSpec`): a built-in's name
    ("jackal", "bwibot"), a robot profile (`appld.robot.RobotProfile`) or its JSON; by
    default the world spec's robot, else the Jackal. The robot's body collides, its base
    limits bound the motion, its LiDAR scans."""

    def __init__(self, world, robot=None):
        self.spec = None
        if not isinstance(world, World):
            self.spec = world
            robot = robot or world.robot
            world = World(world.occupancy, world.resolution, world.origin)
        self.world = world
        self.robot = robot or "jackal"
        out = ffi.new("appld_sim **")
        check(lib().appld_sim_create(world._handle, robot_arg(self.robot), out))
        self._handle = ffi.gc(out[0], lib().appld_sim_destroy)
        c = ffi.new("appld_lidar_config *")
        check(lib().appld_sim_lidar(self._handle, c))
        self.lidar = LidarConfig(c.fov, c.beams, c.range_min, c.range_max, c.noise_std)

    @property
    def body_radius(self) -> float:
        """The circumscribed radius of the robot's body (what collides), in metres."""
        out = ffi.new("double *")
        check(lib().appld_sim_body_radius(self._handle, out))
        return float(out[0])

    def reset(self, pose) -> None:
        pose = _vector(pose, 3, "pose")
        check(lib().appld_sim_reset(self._handle, array_ptr(pose, "pose")))

    def step(self, command, dt: float) -> None:
        command = _vector(command, 2, "command")
        check(lib().appld_sim_step(self._handle, array_ptr(command, "command"), float(dt)))

    @property
    def state(self):
        """(pose (3,), velocity (2,), collided)."""
        pose, vel = np.empty(3), np.empty(2)
        collided = ffi.new("int32_t *")
        check(
            lib().appld_sim_state(self._handle, array_ptr(pose, "pose"), array_ptr(vel, "velocity"), collided)
        )
        return pose, vel, bool(collided[0])

    def collides(self, pose) -> bool:
        pose = _vector(pose, 3, "pose")
        out = ffi.new("int32_t *")
        check(lib().appld_sim_collides(self._handle, array_ptr(pose, "pose"), out))
        return bool(out[0])

    def scan(self, seed: int = 0) -> np.ndarray:
        ranges = np.empty(self.lidar.beams)
        check(
            lib().appld_sim_scan(
                self._handle, int(seed) & 0xFFFFFFFFFFFFFFFF, array_ptr(ranges, "ranges"), ranges.size
            )
        )
        return ranges

    def run(
        self, planner: LocalPlanner, start, goal, config: RunConfig | None = None, region_params=None
    ) -> RunResult:
        """Drives from `start` to `goal` with `planner`. `region_params`, a list of
        parameter sets (mappings or vectors) indexed like the world spec's regions, makes
        every cycle use the set of the region under the robot."""
        config = RunConfig() if config is None else config
        start, goal = _vector(start, 3, "start"), _vector(goal, 3, "goal")
        region_map = ffi.NULL
        params_ptr, n_regions = ffi.NULL, 0
        keep = []
        if region_params is not None:
            if self.spec is None:
                raise ValueError("region_params needs a world spec with regions")
            if len(region_params) != len(self.spec.regions):
                raise ValueError(
                    f"region_params has {len(region_params)} sets for {len(self.spec.regions)} regions"
                )
            grid = _region_grid(self.spec)
            matrix = np.ascontiguousarray(np.stack([param_vector(planner.kind, p) for p in region_params]))
            keep += [grid, matrix]
            region_map = array_ptr(grid, "region map", np.int32)
            params_ptr, n_regions = array_ptr(matrix, "region params"), matrix.shape[0]
        out = ffi.new("appld_run **")
        check(
            lib().appld_sim_run(
                self._handle,
                planner._handle,
                array_ptr(start, "start"),
                array_ptr(goal, "goal"),
                config._c(),
                region_map,
                params_ptr,
                n_regions,
                out,
            )
        )
        return self._result(out[0], goal)

    def _result(self, handle, goal) -> RunResult:
        """A RunResult from a C run handle (which it takes ownership of)."""
        run = ffi.gc(handle, lib().appld_run_destroy)
        outcome, end = ffi.new("int32_t *"), ffi.new("double *")
        check(lib().appld_run_outcome(run, outcome, end))
        geometry = [ffi.new("double *") for _ in range(4)]
        check(lib().appld_run_scan_geometry(run, *geometry))
        c = lib()
        odom, commands, scan_times, ranges, cycles, recoveries = (
            _table(run, t)
            for t in (
                c.APPLD_RUN_ODOM,
                c.APPLD_RUN_COMMANDS,
                c.APPLD_RUN_SCAN_TIMES,
                c.APPLD_RUN_RANGES,
                c.APPLD_RUN_CYCLES,
                c.APPLD_RUN_RECOVERIES,
            )
        )
        text = ffi.new("const char **")
        check(c.appld_run_reason(run, text))
        reason = ffi.string(text[0]).decode()
        count = ffi.new("int32_t *")
        check(c.appld_run_reason_count(run, count))
        reasons = []
        for k in range(count[0]):
            check(c.appld_run_cycle_reason(run, k, text))
            reasons.append(ffi.string(text[0]).decode())
        events = tuple(
            (
                float(t),
                ffi.string(c.appld_recovery_name(int(b))).decode(),
                ffi.string(c.appld_trigger_name(int(g))).decode(),
            )
            for t, b, g in recoveries
        )
        static_map = self.spec.static_map() if self.spec is not None else None
        return RunResult(
            outcome_name(outcome[0]),
            float(end[0]),
            odom,
            commands,
            scan_times[:, 0],
            ranges,
            cycles,
            *(float(g[0]) for g in geometry),
            goal=tuple(goal.tolist()),
            static_map=static_map,
            reason=reason,
            reasons=tuple(reasons),
            recoveries=events,
        )


def _table(run, which: int) -> np.ndarray:
    rows, cols = ffi.new("int64_t *"), ffi.new("int64_t *")
    check(lib().appld_run_table_shape(run, which, rows, cols))
    out = np.empty((rows[0], cols[0]))
    check(lib().appld_run_table_copy(run, which, array_ptr(out, "table"), out.size))
    return out


def _region_grid(spec) -> np.ndarray:
    """Region index of every world cell's centre (-1 outside all regions)."""
    h, w = spec.occupancy.shape
    xs = spec.origin[0] + (np.arange(w) + 0.5) * spec.resolution
    ys = spec.origin[1] + (np.arange(h) + 0.5) * spec.resolution
    gx, gy = np.meshgrid(xs, ys)
    return np.ascontiguousarray(spec.region_at(gx, gy), dtype=np.int32)
