"""What the operator commanded, moment by moment: held teleop commands and idle time.

The BC loss scores the planner at every demonstrated command, so a command stream has to say
what the base was executing at every moment of the drive.  A joystick driver publishes at a
fixed rate and does; a keyboard teleop (teleop_twist_keyboard, key_teleop) publishes only
when a key changes, 0.5-5 Hz, and the base keeps executing the last command until its
cmd_vel timeout or the next message.  :func:`hold_commands` restores the missing moments.

The hold rule (``hold=None``):

- A stream is *regular* when no two consecutive commands are more than ``REGULAR_GAP``
  (0.25 s) apart, i.e. a fixed-rate stream of at least 4 Hz with jitter, such as any
  joystick at 10 Hz or more.  It is kept exactly as recorded.
- Otherwise each command holds until the next one, while the odometry shows the robot moving
  as commanded.  "As commanded" is the weakest reading odometry supports for any base: a
  command that asks for motion (|v| > ``ZERO_V`` or |ω| > ``ZERO_W``) is being executed as
  long as the robot is not at rest (|v| ≤ ``REST_V`` and |ω| ≤ ``REST_W``) for ``REST_TIME``
  (0.5 s) on end.  Such a rest means the base dropped the command (its cmd_vel timeout),
  so the hold ends where the rest began and zero is scored from there.  Speed is not
  compared with the command, because a base accelerates towards it over a second and more,
  and a sparse stream's value is only the last key state anyway.  A zero command holds as
  zero.
- The held commands are resampled at the odometry's time stamps (the moments the robot's
  motion is known, 50 Hz on a Jackal), together with the recorded messages themselves, so
  every recorded command is kept at its own time.

``hold`` seconds (``--cmd-hold``) instead holds each command for at most that long (the
base's cmd_vel timeout), always resampled; ``hold=0`` keeps the recorded messages as they are.
"""

from __future__ import annotations

import numpy as np

REGULAR_GAP = 0.25
ZERO_V, ZERO_W = 1e-3, 1e-3
REST_V, REST_W = 0.02, 0.05
REST_TIME = 0.5

IDLE_MIN = 1.0
"""Seconds of idle time at either end that are trimmed (shorter idle ends are kept)."""

IDLE_PAD = 0.5
"""Seconds kept before the first and after the last activity, so the first scored moment has
scans before it and the stop is scored."""

SCORE_WINDOW = 0.25
"""A moment counts as scored when a command lies at most this long before it (the BC loss's
default matching window ε)."""


def is_regular(cmd_times) -> bool:
    return len(cmd_times) > 1 and float(np.max(np.diff(cmd_times))) <= REGULAR_GAP


def _asks_for_motion(commands):
    return (np.abs(commands[:, 0]) > ZERO_V) | (np.abs(commands[:, 1]) > ZERO_W)


def _at_rest(velocities):
    return (np.abs(velocities[:, 0]) <= REST_V) & (np.abs(velocities[:, 1]) <= REST_W)


def _rest_runs(odom_times, velocities):
    """(start, end) times of the robot's rests; a rest lasts until the next moving sample."""
    rest = _at_rest(velocities)
    edges = np.flatnonzero(np.diff(np.r_[0, rest.astype(np.int8), 0]))
    ends_at = np.r_[odom_times[1:], np.inf]
    return [(odom_times[a], ends_at[b - 1]) for a, b in zip(edges[::2], edges[1::2])]


def hold_commands(cmd_times, commands, odom_times, velocities, hold=None):
    """(times, commands, info): the command stream with every moment of the drive covered.

    See the module docstring for the rule; ``info`` says which rule applied and how much of
    the drive (:func:`scored_fraction`) is scored before and after.
    """
    cmd_times, commands = np.asarray(cmd_times, float), np.asarray(commands, float)
    odom_times, velocities = np.asarray(odom_times, float), np.asarray(velocities, float)
    if hold is not None and not (np.isfinite(hold) and hold >= 0):
        raise ValueError(f"cmd_hold must be a non-negative number of seconds, got {hold}")
    info = dict(messages=len(cmd_times), scored_before=scored_fraction(cmd_times, odom_times, velocities))
    if hold == 0 or (hold is None and is_regular(cmd_times)):
        info.update(rule="as recorded" if hold == 0 else "regular stream, as recorded")
        info["scored_after"] = info["scored_before"]
        return cmd_times, commands, info

    following = np.r_[cmd_times[1:], np.inf]
    if hold is None:
        ends = following.copy()
        runs = _rest_runs(odom_times, velocities)
        for i in np.flatnonzero(_asks_for_motion(commands)):
            for start, end in runs:
                begin = max(start, cmd_times[i])
                if begin >= following[i]:
                    break
                if end - begin >= REST_TIME:
                    ends[i] = begin
                    break
        info["rule"] = f"held until the next command or a {REST_TIME:g} s rest of the robot"
    else:
        ends = np.minimum(following, cmd_times + hold)
        info["rule"] = f"held until the next command, at most {hold:g} s"

    extra = odom_times[odom_times > cmd_times[0]]
    nearest = np.searchsorted(cmd_times, extra)
    close = np.minimum(
        np.abs(extra - cmd_times[np.clip(nearest - 1, 0, None)]),
        np.abs(extra - cmd_times[np.clip(nearest, None, len(cmd_times) - 1)]),
    )
    times = np.union1d(cmd_times, extra[close > 1e-6])
    source = np.searchsorted(cmd_times, times, side="right") - 1
    held = np.where((times < ends[source])[:, None], commands[source], 0.0)
    info["scored_after"] = scored_fraction(times, odom_times, velocities)
    return times, held, info


def scored_fraction(cmd_times, odom_times, velocities) -> float:
    """Fraction of the drive's moments (odometry samples from the first command on in which
    the robot is not at rest) with a command at most ``SCORE_WINDOW`` before them."""
    moments = odom_times[(odom_times >= cmd_times[0]) & ~_at_rest(velocities)]
    if len(moments) == 0:
        return 0.0
    last = cmd_times[np.searchsorted(cmd_times, moments, side="right") - 1]
    return float(np.mean(moments - last <= SCORE_WINDOW))


def active_span(cmd_times, commands, odom_times, velocities):
    """(first, last) time the operator asked for motion or the robot moved, or None."""
    times = np.r_[cmd_times[_asks_for_motion(commands)], odom_times[~_at_rest(velocities)]]
    if len(times) == 0:
        return None
    return float(times.min()), float(times.max())
