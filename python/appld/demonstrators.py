"""Demonstrators: where demonstrations come from when there is no robot at hand.

Two kinds, for two purposes:

:func:`human`
    A human-like teleoperator that is *not* any of the project's planners, so that learning
    from it is a real imitation problem (no θ reproduces it exactly).  It follows the world's
    route by pure pursuit with a speed chosen the way a person with a joystick chooses it:
    from how much room there is (clearance to the nearest wall or post, along the route
    ahead and at the robot) and how curvy the route ahead is, braking ahead of tight spots.
    It reacts late (the command at t is computed from the state ~0.2 s earlier), its hand
    shakes a little (smoothed, seeded joystick noise) and it now and then hesitates (a brief
    slow-down).  Everything is seeded: the same (world, seed, style) gives identical arrays.

:func:`planted`
    The project's own planner driving the closed loop with a *known* θ per ground-truth
    region.  Replaying that demonstration with its own θ reproduces its commands, so it is
    the "known answer" for testing segmentation and parameter learning.
    :data:`PLANTED_DWA_PARAMS` is a deliberately distinct θ per ``jackal_maze`` region.

Both return a :class:`~appld.demonstration.Demonstration` with odometry and commands at
50 Hz, scans at 10 Hz on odometry ticks, the world's goal and static map, and the region of
the robot at every scan as evaluation-only ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np
from scipy.ndimage import distance_transform_edt, uniform_filter1d

from appld.demonstration import Demonstration
from appld.planning import LocalPlanner, param_vector
from appld.simulator import RunConfig, Simulator

JOYSTICK_RATE = 50.0
"""Joystick and odometry rate of the human demonstrator (Hz)."""

SCAN_EVERY = 5
"""The human demonstrator records a scan every 5th odometry tick (10 Hz)."""

_MASK64 = 0xFFFFFFFFFFFFFFFF


class DemonstrationFailed(RuntimeError):
    """A demonstrator collided or did not reach the goal within its time limit."""


# --------------------------------------------------------------------------------------------
# Human-like teleoperator
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HumanStyle:
    """How the simulated teleoperator drives.

    Speed: the route's local speed limit at each point is the smallest of
    ``interp(mean clearance ahead, clearance_knots, speed_knots)`` (room to move: mean of the
    route clearance over ``preview`` metres ahead), ``interp(min clearance ahead,
    pinch_knots, pinch_speeds)`` (the tightest pinch within that window) and
    ``sqrt(lateral_accel / curvature)``, capped at ``max_speed``; it is then lowered so the
    operator brakes at ``brake`` m/s² ahead of every slower stretch.  At run time the speed
    is further capped by the robot's own clearance (``robot_knots`` → ``robot_speeds``), by
    the heading error, and by a stopping ramp at the goal.

    Steering: pure pursuit on the route with a lookahead of ``lookahead[0] + lookahead_gain·v``
    clipped to ``lookahead``.

    Human factors: reaction delay drawn from ``delay`` (s) per run; joystick noise is an
    Ornstein–Uhlenbeck process with time constant ``noise_tau`` and std ``noise_v`` (relative
    to the speed) and ``noise_omega`` (rad/s); hesitations arrive at ``hesitation_rate`` per
    second, last ``hesitation_duration`` s and scale the speed down to ``hesitation_depth``;
    the hand moves the stick with time constant ``stick_tau`` and at most ``accel`` m/s².
    """

    max_speed: float = 1.9
    clearance_knots: tuple = (0.50, 0.56, 0.70, 0.85, 1.00, 1.60)
    speed_knots: tuple = (0.40, 0.45, 1.00, 1.45, 1.55, 1.90)
    pinch_knots: tuple = (0.45, 0.60, 0.75)
    pinch_speeds: tuple = (0.75, 1.00, 2.00)
    robot_knots: tuple = (0.30, 0.42, 0.55, 0.80)
    robot_speeds: tuple = (0.20, 0.40, 0.90, 2.00)
    preview: float = 2.0
    lateral_accel: float = 1.5
    brake: float = 1.2
    accel: float = 1.5
    lookahead: tuple = (0.35, 1.5)
    lookahead_gain: float = 0.6
    max_omega: float = 2.5
    delay: tuple = (0.16, 0.24)
    noise_tau: float = 0.4
    noise_v: float = 0.04
    noise_omega: float = 0.08
    hesitation_rate: float = 1.0 / 12.0
    hesitation_duration: tuple = (0.5, 1.1)
    hesitation_depth: tuple = (0.35, 0.6)
    stick_tau: float = 0.08
    goal_decel: float = 0.8
    stop_distance: float = 0.15
    time_limit: float = 150.0


HUMAN_STYLES = {
    # The Jackal in the maze: fast in the open, careful in the corridor (the paper's 52 s).
    "jackal": HumanStyle(),
    # The BWIBot in an office hallway: a steady office pace in smooth straight lines, no
    # hurry and no hesitation (the paper's 17 s over 12 m).
    "bwibot": HumanStyle(max_speed=0.75, speed_knots=(0.40, 0.45, 0.60, 0.70, 0.75, 0.75),
                         pinch_speeds=(0.6, 0.75, 0.75), lateral_accel=0.5, brake=0.5, accel=0.6,
                         lookahead=(0.8, 1.5), lookahead_gain=0.8, max_omega=1.0,
                         noise_v=0.02, noise_omega=0.03, noise_tau=0.8, hesitation_rate=0.0,
                         goal_decel=0.4, time_limit=60.0),
}
"""Default :class:`HumanStyle` per robot."""


def _mix(*values: int) -> int:
    """A 64-bit hash of integers (splitmix64 steps), for derived seeds."""
    h = 0x9E3779B97F4A7C15
    for v in values:
        h = (h ^ (int(v) & _MASK64)) & _MASK64
        h = (h + 0x9E3779B97F4A7C15) & _MASK64
        z = h
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
        h = z ^ (z >> 31)
    return h


class _RouteModel:
    """The route with arc length, clearance, curvature and the operator's speed profile."""

    def __init__(self, spec, style: HumanStyle):
        self.spec = spec
        self.clearance_field = distance_transform_edt(spec.occupancy == 0) * spec.resolution
        route = np.asarray(spec.route, dtype=float)
        self.xy = route
        self.s = spec.route_arclength
        self.step = float(np.diff(self.s).mean())
        clear = self.clearance(route[:, 0], route[:, 1])
        n = len(route)
        ahead = max(1, int(round(style.preview / self.step)))
        mean_ahead = np.empty(n)
        min_ahead = np.empty(n)
        csum = np.concatenate([[0.0], np.cumsum(clear)])
        for i in range(n):
            j = min(n, i + ahead + 1)
            mean_ahead[i] = (csum[j] - csum[i]) / (j - i)
            min_ahead[i] = clear[i:j].min()
        heading = np.unwrap(np.arctan2(np.diff(route[:, 1]), np.diff(route[:, 0])))
        heading = uniform_filter1d(heading, size=max(1, int(round(0.3 / self.step))) | 1, mode="nearest")
        kappa = np.abs(np.gradient(heading, 0.5 * (self.s[:-1] + self.s[1:])))
        kappa = np.concatenate([kappa[:1], kappa])
        # the largest curvature within ~0.5 m either side (a person sees the bend coming)
        win = max(1, int(round(0.5 / self.step)))
        kappa_near = np.array([kappa[max(0, i - win):i + win + 1].max() for i in range(n)])
        v = np.minimum.reduce([
            np.interp(mean_ahead, style.clearance_knots, style.speed_knots),
            np.interp(min_ahead, style.pinch_knots, style.pinch_speeds),
            np.sqrt(style.lateral_accel / np.maximum(kappa_near, 1e-6)),
            np.full(n, style.max_speed),
        ])
        # brake ahead of slower stretches: v(s)² ≤ v(s')² + 2·b·(s' − s)
        for i in range(n - 2, -1, -1):
            v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2.0 * style.brake * (self.s[i + 1] - self.s[i])))
        self.speed = v
        self.curvature = kappa

    def clearance(self, x, y):
        r, c = self.spec.world_to_cell(x, y)
        h, w = self.clearance_field.shape
        r = np.clip(r, 0, h - 1)
        c = np.clip(c, 0, w - 1)
        return self.clearance_field[r, c]

    def closest(self, x, y, i0: int) -> int:
        """Index of the route vertex nearest (x, y), searched near the last one."""
        lo = max(0, i0 - 10)
        hi = min(len(self.xy), i0 + int(4.0 / self.step) + 1)
        d = np.hypot(self.xy[lo:hi, 0] - x, self.xy[lo:hi, 1] - y)
        return lo + int(np.argmin(d))

    def point_at(self, s: float):
        s = min(max(s, 0.0), float(self.s[-1]))
        return np.interp(s, self.s, self.xy[:, 0]), np.interp(s, self.s, self.xy[:, 1])


def human(world_spec, seed: int = 0, style: HumanStyle | None = None, time_limit: float | None = None,
          **overrides) -> Demonstration:
    """A human-like teleoperated demonstration of ``world_spec`` (a
    :class:`~appld.worlds.WorldSpec`), driven by hand at the 50 Hz joystick rate.

    ``style`` defaults to :data:`HUMAN_STYLES` for the world's robot; keyword ``overrides``
    replace single :class:`HumanStyle` fields (e.g. ``max_speed=1.5``).  Raises
    :class:`DemonstrationFailed` if the robot collides or has not stopped at the goal within
    the time limit (``time_limit`` or the style's).
    """
    if not hasattr(world_spec, "route") or not hasattr(world_spec, "occupancy"):
        raise TypeError(f"human() needs a WorldSpec (appld.worlds.make_world), got {type(world_spec).__name__}")
    style = style or HUMAN_STYLES.get(world_spec.robot, HumanStyle())
    if overrides:
        style = replace(style, **overrides)
    limit = float(style.time_limit if time_limit is None else time_limit)
    seed = int(seed)
    rng = np.random.default_rng(_mix(seed, 0x4855))
    route = _RouteModel(world_spec, style)
    sim = Simulator(world_spec)
    dt = 1.0 / JOYSTICK_RATE
    goal = np.asarray(world_spec.goal, dtype=float)
    sim.reset(world_spec.start)

    delay_ticks = int(round(rng.uniform(*style.delay) / dt))
    # hesitation schedule: (start, duration, depth)
    hesitations = []
    if style.hesitation_rate > 0:
        t = rng.exponential(1.0 / style.hesitation_rate)
        while t < limit:
            hesitations.append((t, rng.uniform(*style.hesitation_duration), rng.uniform(*style.hesitation_depth)))
            t += hesitations[-1][1] + rng.exponential(1.0 / style.hesitation_rate)
    noise_rng = np.random.default_rng(_mix(seed, 0x4E4F))
    a = math.exp(-dt / style.noise_tau)
    b = math.sqrt(1.0 - a * a)
    noise = np.zeros(2)
    stick = np.zeros(2)
    stick_a = math.exp(-dt / style.stick_tau) if style.stick_tau > 0 else 0.0

    odom, cmds, scan_rows, scan_times = [], [], [], []
    history = []          # perceived states (pose, velocity) per tick
    index = 0             # route progress of the perceived state
    stopped_at = None
    k = 0
    while True:
        t = k * dt
        pose, vel, collided = sim.state
        if collided:
            raise DemonstrationFailed(f"human demonstrator collided in {world_spec.name!r} at t={t:.2f} s, "
                                      f"pose ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f})")
        odom.append((t, *pose, *vel))
        if k % SCAN_EVERY == 0:
            scan_times.append(t)
            scan_rows.append(sim.scan(_mix(seed, 0x5343, k)))
        history.append((pose, vel))

        # --- what the operator perceives: the state delay_ticks ago
        p, _ = history[max(0, k - delay_ticks)]
        x, y, yaw = p
        index = route.closest(x, y, index)
        d_goal = math.hypot(goal[0] - x, goal[1] - y)
        true_goal = math.hypot(goal[0] - pose[0], goal[1] - pose[1])

        if stopped_at is None and (d_goal < style.stop_distance or
                                   (index >= len(route.xy) - 1 and d_goal < 0.3)):
            stopped_at = t
        if stopped_at is not None:
            target = np.zeros(2)
        else:
            v_ref = float(route.speed[index])
            v_ref = min(v_ref, float(np.interp(route.clearance(x, y), style.robot_knots, style.robot_speeds)))
            v_ref = min(v_ref, math.sqrt(2.0 * style.goal_decel * max(d_goal - 0.5 * style.stop_distance, 0.0)) + 0.05)
            for h0, hd, depth in hesitations:
                if h0 <= t < h0 + hd:
                    v_ref *= 1.0 - (1.0 - depth) * math.sin(math.pi * (t - h0) / hd)
                    break
            v_now = max(float(history[max(0, k - delay_ticks)][1][0]), 0.0)
            lookahead = min(max(style.lookahead[0] + style.lookahead_gain * v_now, style.lookahead[0]),
                            style.lookahead[1])
            if d_goal < lookahead:
                tx, ty = goal[0], goal[1]
            else:
                tx, ty = route.point_at(route.s[index] + lookahead)
            alpha = math.atan2(ty - y, tx - x) - yaw
            alpha = math.atan2(math.sin(alpha), math.cos(alpha))
            dist = max(math.hypot(tx - x, ty - y), 1e-3)
            # slow down for a large heading error (turn first, then go)
            v_ref *= max(0.0, math.cos(min(abs(alpha), math.pi / 2))) ** 2
            v_ref = max(v_ref, 0.05 if d_goal > style.stop_distance else 0.0)
            curv = 2.0 * math.sin(alpha) / dist
            omega = max(-style.max_omega, min(style.max_omega, max(v_ref, 0.25) * curv))
            noise = a * noise + b * noise_rng.standard_normal(2)
            target = np.array([v_ref * (1.0 + style.noise_v * noise[0]), omega + style.noise_omega * noise[1]])
        # the hand on the stick: first-order lag and limited acceleration
        new = stick_a * stick + (1.0 - stick_a) * target
        dv = max(-3.0 * style.accel * dt, min(style.accel * dt, new[0] - stick[0]))
        stick = np.array([max(0.0, stick[0] + dv), new[1]])
        if stopped_at is not None and stick[0] < 0.02:
            stick = np.zeros(2)
        cmds.append((t, *stick))

        if stopped_at is not None and abs(vel[0]) < 0.01 and abs(vel[1]) < 0.01 and t - stopped_at > 0.3:
            if true_goal > 0.35:
                raise DemonstrationFailed(f"human demonstrator stopped {true_goal:.2f} m from the goal")
            break
        if t >= limit:
            raise DemonstrationFailed(f"human demonstrator did not reach the goal of {world_spec.name!r} "
                                      f"within {limit:g} s (at ({pose[0]:.2f}, {pose[1]:.2f}), "
                                      f"{true_goal:.2f} m from the goal)")
        sim.step(stick, dt)
        k += 1

    odom = np.array(odom)
    cmds = np.array(cmds)
    scan_times = np.array(scan_times)
    lidar = sim.lidar
    scan_idx = np.searchsorted(odom[:, 0], scan_times)
    labels = _labels(world_spec, odom[scan_idx, 1], odom[scan_idx, 2])
    return Demonstration(
        scan_times=scan_times, ranges=np.array(scan_rows), angle_min=lidar.angle_min,
        angle_increment=lidar.angle_increment, range_min=lidar.range_min, range_max=lidar.range_max,
        odom_times=odom[:, 0], poses=odom[:, 1:4], velocities=odom[:, 4:6],
        cmd_times=cmds[:, 0], commands=cmds[:, 1:3], goal=goal,
        static_map=world_spec.static_map(), region_labels=labels, region_names=world_spec.region_names())


def _labels(spec, x, y) -> np.ndarray:
    """Region of each point; points outside every region take the previous (or next) label."""
    labels = np.asarray(spec.region_at(np.asarray(x), np.asarray(y)), dtype=np.int64).copy()
    valid = labels >= 0
    if not valid.any():
        raise ValueError(f"the robot never was inside a region of {spec.name!r}")
    idx = np.where(valid, np.arange(len(labels)), -1)
    idx = np.maximum.accumulate(idx)
    first = int(np.argmax(valid))
    idx[idx < 0] = first
    return labels[idx]


# --------------------------------------------------------------------------------------------
# Planted demonstrator
# --------------------------------------------------------------------------------------------


PLANTED_DWA_PARAMS = {
    # Curve: fast and glued to the global path (high pdist, lower gdist), little obstacle
    # weight, so the robot does not weave between the sinusoidal walls.
    "curve": {"max_vel_x": 1.2, "max_vel_theta": 1.57, "vx_samples": 6, "vtheta_samples": 20,
              "occdist_scale": 0.05, "pdist_scale": 1.0, "gdist_scale": 0.8, "inflation_radius": 0.3},
    # Obstacle field: dense sampling (10 × 32 = 320 rollouts against the default 120), more
    # obstacle weight than the default, a thin inflation so the gaps between posts stay open,
    # moderate speed.  (13 × 41 also completes the maze, but its cycles overrun the 50 ms
    # period under the compute model, which shifts the controller's phase for the rest of
    # the run, and a replay of a later segment, which starts on the unshifted grid, then no
    # longer reproduces it exactly.)
    "obstacle": {"max_vel_x": 0.86, "max_vel_theta": 1.96, "vx_samples": 10, "vtheta_samples": 32,
                 "occdist_scale": 0.15, "pdist_scale": 0.84, "gdist_scale": 0.35,
                 "inflation_radius": 0.13},
    # Corridor: slow (0.3 m/s) with many angular samples (46) to find the narrow way through.
    "corridor": {"max_vel_x": 0.3, "max_vel_theta": 0.81, "vx_samples": 4, "vtheta_samples": 46,
                 "occdist_scale": 0.54, "pdist_scale": 0.36, "gdist_scale": 0.41,
                 "inflation_radius": 0.29},
    # Open: fast (1.5 m/s), defaults otherwise.
    "open": {"max_vel_x": 1.5, "max_vel_theta": 1.57, "vx_samples": 6, "vtheta_samples": 20,
             "occdist_scale": 0.1, "pdist_scale": 0.5, "gdist_scale": 1.0, "inflation_radius": 0.3},
}
"""A known, deliberately distinct DWA θ per ``jackal_maze`` region (every parameter given,
so the table is the whole answer).  With these the planted run completes the maze (seed-0
world, about 76 s) and every cycle fits in the controller period, so replaying a region's
span with its own θ reproduces the run's commands.  (The DWA defaults get stuck in the
obstacle field of that world.)"""


def planted(world_spec, params_by_region=None, planner="dwa", seed: int = 0,
            config: RunConfig | None = None) -> Demonstration:
    """The project's planner driving ``world_spec`` with a known θ per region.

    ``params_by_region`` is a mapping region name → θ (a mapping of parameter names, or a
    full vector), or a sequence indexed like ``world_spec.regions``; ``None`` uses the
    planner's defaults everywhere (pass :data:`PLANTED_DWA_PARAMS` explicitly for the
    maze's planted answer).  Regions missing from a mapping use the defaults.  ``planner`` is ``"dwa"``, ``"eband"`` or a
    :class:`~appld.planning.LocalPlanner`.  ``config`` is the closed loop's
    :class:`~appld.simulator.RunConfig` (default: 50 Hz odometry, 10 Hz scans, 20 Hz
    controller, a time limit of 180 s, ``seed``).  Raises :class:`DemonstrationFailed` if
    the run does not succeed.
    """
    if not hasattr(world_spec, "regions"):
        raise TypeError(f"planted() needs a WorldSpec (appld.worlds.make_world), got {type(world_spec).__name__}")
    if isinstance(planner, str):
        planner = LocalPlanner(kind=planner)
    elif not isinstance(planner, LocalPlanner):
        raise TypeError(f"planner must be 'dwa', 'eband' or a LocalPlanner, got {type(planner).__name__}")
    names = world_spec.region_names()
    if params_by_region is None:
        region_params = [None] * len(names)
    elif isinstance(params_by_region, Mapping):
        unknown = set(params_by_region) - set(names)
        if unknown:
            raise ValueError(f"params_by_region names unknown regions {sorted(unknown)} "
                             f"(regions of {world_spec.name!r}: {', '.join(names)})")
        region_params = [params_by_region.get(n) for n in names]
    elif isinstance(params_by_region, Sequence):
        region_params = list(params_by_region)
        if len(region_params) != len(names):
            raise ValueError(f"params_by_region has {len(region_params)} sets for {len(names)} regions")
    else:
        raise TypeError("params_by_region must be a mapping region name → θ, a sequence, or None")
    region_params = [param_vector(planner.kind, p) for p in region_params]
    if config is None:
        config = RunConfig(time_limit=180.0, seed=int(seed))
    sim = Simulator(world_spec)
    result = sim.run(planner, world_spec.start, world_spec.goal, config, region_params=region_params)
    if not result.success:
        x, y = result.odom[-1, 1:3]
        raise DemonstrationFailed(f"planted {planner.kind} run in {world_spec.name!r} ended with "
                                  f"'{result.outcome}' at t={result.time:.2f} s, ({x:.2f}, {y:.2f})")
    scan_idx = np.clip(np.searchsorted(result.odom[:, 0], result.scan_times - 1e-9), 0, len(result.odom) - 1)
    labels = _labels(world_spec, result.odom[scan_idx, 1], result.odom[scan_idx, 2])
    return result.to_demonstration(region_labels=labels, region_names=names)


def region_spans(demo: Demonstration) -> dict:
    """(t0, t1) per region name of a demonstration with ground-truth labels: from the
    region's first scan to the next region's first scan (the last one to the end)."""
    if demo.region_labels is None:
        raise ValueError("the demonstration has no region labels")
    labels = demo.region_labels
    names = demo.region_names or [str(c) for c in range(int(labels.max()) + 1)]
    end = float(max(demo.scan_times[-1], demo.cmd_times[-1], demo.odom_times[-1])) + 1e-6
    spans = {}
    change = np.flatnonzero(np.diff(labels)) + 1
    starts = np.concatenate([[0], change])
    for i, s in enumerate(starts):
        t0 = float(demo.scan_times[s])
        t1 = float(demo.scan_times[starts[i + 1]]) if i + 1 < len(starts) else end
        name = names[labels[s]]
        if name in spans:       # a region entered twice: keep the whole extent
            t0 = spans[name][0]
        spans[name] = (t0, t1)
    return spans


__all__ = ["HumanStyle", "HUMAN_STYLES", "PLANTED_DWA_PARAMS", "DemonstrationFailed", "human", "planted",
           "region_spans"]
