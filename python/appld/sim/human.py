"""The human-like demonstrator: a teleoperator that is *not* any of the project's planners,
so that learning from it is a real imitation problem (no θ reproduces it exactly).

It follows the world's route by pure pursuit with a speed chosen the way a person with a
joystick chooses it: from how much room there is (clearance to the nearest wall or post,
along the route ahead and at the robot) and how curvy the route ahead is, braking ahead of
tight spots. It reacts late (the command at t is computed from the state ~0.2 s earlier),
its hand shakes a little (smoothed, seeded joystick noise) and it now and then hesitates (a
brief slow-down). Everything is seeded: the same (world, seed, style) gives identical
arrays. The demonstration has odometry and commands at 50 Hz, scans at 10 Hz on odometry
ticks, the world's goal and static map, and the region at every scan as evaluation-only
ground truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.ndimage import distance_transform_edt, uniform_filter1d

from appld.demonstration import Demonstration
from appld.native.simulator import Simulator
from appld.sim.demonstrator import DemonstrationFailed, labels_along

JOYSTICK_RATE = 50.0
"""Joystick and odometry rate of the human demonstrator (Hz)."""

SCAN_EVERY = 5
"""The human demonstrator records a scan every 5th odometry tick (10 Hz)."""

_MASK64 = 0xFFFFFFFFFFFFFFFF

# Salts of the demonstrator's independent random streams (ASCII tags), so that changing
# how one stream is drawn never shifts another.
_STREAM_OPERATOR = 0x4855  # "HU": reaction delay and hesitations
_STREAM_JOYSTICK = 0x4E4F  # "NO": joystick noise
_STREAM_SCAN = 0x5343  # "SC": LiDAR noise, one seed per scan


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
    # The BWIBot in an office hallway: the paper's demonstrator "seeks to move the robot in
    # smooth, straight lines at a speed appropriate for an office environment ... quick
    # traversal is not the goal", so a steady 0.40 m/s (walking pace in a hallway people
    # share), centred, no hesitation. The paper's own run took 17 s over its hallway; ours
    # is slower on purpose: it is the style, not the time, that the paper describes.
    "bwibot": HumanStyle(
        max_speed=0.40,
        speed_knots=(0.32, 0.36, 0.40, 0.40, 0.40, 0.40),
        pinch_speeds=(0.36, 0.40, 0.40),
        lateral_accel=0.5,
        brake=0.5,
        accel=0.6,
        lookahead=(0.8, 1.5),
        lookahead_gain=0.8,
        max_omega=1.0,
        noise_v=0.02,
        noise_omega=0.03,
        noise_tau=0.8,
        hesitation_rate=0.0,
        goal_decel=0.4,
        time_limit=60.0,
    ),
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
        kappa_near = np.array([kappa[max(0, i - win) : i + win + 1].max() for i in range(n)])
        v = np.minimum.reduce(
            [
                np.interp(mean_ahead, style.clearance_knots, style.speed_knots),
                np.interp(min_ahead, style.pinch_knots, style.pinch_speeds),
                np.sqrt(style.lateral_accel / np.maximum(kappa_near, 1e-6)),
                np.full(n, style.max_speed),
            ]
        )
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


def human(
    world_spec, seed: int = 0, style: HumanStyle | None = None, time_limit: float | None = None, **overrides
) -> Demonstration:
    """A human-like teleoperated demonstration of ``world_spec`` (a
    :class:`~appld.sim.WorldSpec`), driven by hand at the 50 Hz joystick rate.

    ``style`` defaults to :data:`HUMAN_STYLES` for the world's robot; keyword ``overrides``
    replace single :class:`HumanStyle` fields (e.g. ``max_speed=1.5``).  Raises
    :class:`DemonstrationFailed` if the robot collides or has not stopped at the goal within
    the time limit (``time_limit`` or the style's).
    """
    if not hasattr(world_spec, "route") or not hasattr(world_spec, "occupancy"):
        raise TypeError(f"human() needs a WorldSpec (appld.sim.make_world), got {type(world_spec).__name__}")
    style = style or HUMAN_STYLES.get(world_spec.robot, HumanStyle())
    if overrides:
        style = replace(style, **overrides)
    limit = float(style.time_limit if time_limit is None else time_limit)
    seed = int(seed)
    rng = np.random.default_rng(_mix(seed, _STREAM_OPERATOR))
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
            hesitations.append(
                (t, rng.uniform(*style.hesitation_duration), rng.uniform(*style.hesitation_depth))
            )
            t += hesitations[-1][1] + rng.exponential(1.0 / style.hesitation_rate)
    noise_rng = np.random.default_rng(_mix(seed, _STREAM_JOYSTICK))
    a = math.exp(-dt / style.noise_tau)
    b = math.sqrt(1.0 - a * a)
    noise = np.zeros(2)
    stick = np.zeros(2)
    stick_a = math.exp(-dt / style.stick_tau) if style.stick_tau > 0 else 0.0

    odom, cmds, scan_rows, scan_times = [], [], [], []
    history = []  # perceived states (pose, velocity) per tick
    index = 0  # route progress of the perceived state
    stopped_at = None
    k = 0
    while True:
        t = k * dt
        pose, vel, collided = sim.state
        if collided:
            raise DemonstrationFailed(
                f"human demonstrator collided in {world_spec.name!r} at t={t:.2f} s, "
                f"pose ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f})"
            )
        odom.append((t, *pose, *vel))
        if k % SCAN_EVERY == 0:
            scan_times.append(t)
            scan_rows.append(sim.scan(_mix(seed, _STREAM_SCAN, k)))
        history.append((pose, vel))

        # --- what the operator perceives: the state delay_ticks ago
        p, _ = history[max(0, k - delay_ticks)]
        x, y, yaw = p
        index = route.closest(x, y, index)
        d_goal = math.hypot(goal[0] - x, goal[1] - y)
        true_goal = math.hypot(goal[0] - pose[0], goal[1] - pose[1])

        if stopped_at is None and (
            d_goal < style.stop_distance or (index >= len(route.xy) - 1 and d_goal < 0.3)
        ):
            stopped_at = t
        if stopped_at is not None:
            target = np.zeros(2)
        else:
            v_ref = float(route.speed[index])
            v_ref = min(v_ref, float(np.interp(route.clearance(x, y), style.robot_knots, style.robot_speeds)))
            v_ref = min(
                v_ref, math.sqrt(2.0 * style.goal_decel * max(d_goal - 0.5 * style.stop_distance, 0.0)) + 0.05
            )
            for h0, hd, depth in hesitations:
                if h0 <= t < h0 + hd:
                    v_ref *= 1.0 - (1.0 - depth) * math.sin(math.pi * (t - h0) / hd)
                    break
            v_now = max(float(history[max(0, k - delay_ticks)][1][0]), 0.0)
            lookahead = min(
                max(style.lookahead[0] + style.lookahead_gain * v_now, style.lookahead[0]), style.lookahead[1]
            )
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
            target = np.array(
                [v_ref * (1.0 + style.noise_v * noise[0]), omega + style.noise_omega * noise[1]]
            )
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
            raise DemonstrationFailed(
                f"human demonstrator did not reach the goal of {world_spec.name!r} "
                f"within {limit:g} s (at ({pose[0]:.2f}, {pose[1]:.2f}), "
                f"{true_goal:.2f} m from the goal)"
            )
        sim.step(stick, dt)
        k += 1

    odom = np.array(odom)
    cmds = np.array(cmds)
    scan_times = np.array(scan_times)
    lidar = sim.lidar
    scan_idx = np.searchsorted(odom[:, 0], scan_times)
    labels = labels_along(world_spec, odom[scan_idx, 1], odom[scan_idx, 2])
    return Demonstration(
        scan_times=scan_times,
        ranges=np.array(scan_rows),
        angle_min=lidar.angle_min,
        angle_increment=lidar.angle_increment,
        range_min=lidar.range_min,
        range_max=lidar.range_max,
        odom_times=odom[:, 0],
        poses=odom[:, 1:4],
        velocities=odom[:, 4:6],
        cmd_times=cmds[:, 0],
        commands=cmds[:, 1:3],
        goal=goal,
        static_map=world_spec.static_map(),
        region_labels=labels,
        region_names=world_spec.region_names(),
    )
