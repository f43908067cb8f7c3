"""Where the laser sits on the robot: tf transforms and moving scans into the base frame.

A :class:`~appld.demonstration.Demonstration` stores each beam as a range along a bearing
from the robot's pose (the odometry's ``child_frame_id``, the *base frame*), so a scan from a
laser mounted elsewhere has to be re-expressed around the base origin before replay.

How (:func:`scans_in_base_frame`):

- A mount that only rotates the scan about the vertical is exact: the beams keep their
  ranges and the grid's ``angle_min`` is turned by the mount's yaw.  An upside-down laser
  (rotated 180° about its x axis, z pointing down) sweeps the other way round, so the beam
  order is reversed and ``angle_min`` becomes ``yaw - angle_max``.
- A mount that also translates the laser cannot be expressed by the angles alone, because
  each bearing from the base origin sees a different point than the same bearing from the
  laser.  Each return's end point is then re-projected into the base frame and the scan is
  re-binned onto the rotated grid above (same beam count and increment) around the base
  origin.  Consecutive returns whose end points lie close together (``JOIN_SLACK`` plus
  ``JOIN_BEAMS`` beam spacings) are taken to lie on one straight surface, and every base
  bearing between them gets the exact range to that segment, and a return on no such
  segment lands in its nearest bin; a bearing that several points or segments reach keeps
  the nearest (the obstacle in front hides the rest).  A bearing
  that no return reaches is no return (``+inf``): that keeps the laser's no-return beams
  as ``+inf``, and is the approximation: in the parallax shadow behind a depth edge the
  base origin could see something the laser did not, and it is reported as free.  Ranges
  change by at most the mount's offset, so ``range_min`` / ``range_max`` widen by it.
- The scan plane must be level (tilted by at most ``MAX_TILT``); height and small tilts are
  dropped by projecting end points onto the base's ground plane.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

MAX_TILT = math.radians(5.0)
"""Largest angle between the laser's z axis and the base's vertical (either way up)."""

JOIN_SLACK = 0.05
"""Metres: end points closer than this (plus ``JOIN_BEAMS`` beam spacings) form a surface."""

JOIN_BEAMS = 5.0
"""Beam spacings (range · angle_increment) two neighbouring end points may be apart on one
surface; covers walls seen at a grazing angle."""


def transform_matrix(translation, rotation) -> np.ndarray:
    """4 × 4 homogeneous transform from a (x, y, z) translation and an (x, y, z, w) quaternion."""
    x, y, z, w = rotation
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not norm > 0 or not math.isfinite(norm):
        raise ValueError(f"rotation quaternion {tuple(rotation)} has no direction")
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = translation
    return m


def planar_pose(x, y, yaw) -> np.ndarray:
    """The 4 × 4 transform of a level, upright mount at (x, y) turned by ``yaw``."""
    return transform_matrix((x, y, 0.0), (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)))


def chain(edges, base, target):
    """The transform of frame ``target`` in frame ``base`` composed along ``edges``.

    ``edges`` maps (parent, child) to the child's 4 × 4 pose in the parent; links are
    followed either way (a child → parent step uses the inverse).  Returns (matrix, path),
    or (None, None) when no chain of links connects the two frames.
    """
    neighbours = {}
    for parent, child in edges:
        neighbours.setdefault(parent, []).append((child, edges[parent, child]))
        neighbours.setdefault(child, []).append((parent, np.linalg.inv(edges[parent, child])))
    seen = {base: (np.eye(4), [base])}
    queue = deque([base])
    while queue:
        frame = queue.popleft()
        if frame == target:
            return seen[frame]
        pose, path = seen[frame]
        for other, step in neighbours.get(frame, []):
            if other not in seen:
                seen[other] = (pose @ step, path + [other])
                queue.append(other)
    return None, None


def mount_summary(matrix) -> dict:
    """(x, y, yaw, upside_down) of a mount, for reports; yaw as the scan's grid turns."""
    rotation = matrix[:3, :3]
    upside_down = rotation[2, 2] < 0
    return dict(
        x=float(matrix[0, 3]),
        y=float(matrix[1, 3]),
        yaw=float(math.atan2(rotation[1, 0], rotation[0, 0])),
        upside_down=bool(upside_down),
    )


def scans_in_base_frame(ranges, angle_min, angle_increment, range_min, range_max, matrix):
    """The scans re-expressed around the base origin; see the module docstring for how.

    ``matrix`` is the laser's 4 × 4 pose in the base frame.  Returns a dict with
    ``ranges``, ``angle_min``, ``angle_increment``, ``range_min``, ``range_max``.
    """
    rotation = matrix[:3, :3]
    tilt = math.acos(min(1.0, abs(float(rotation[2, 2]))))
    if tilt > MAX_TILT:
        raise ValueError(
            f"the laser's scan plane is tilted {math.degrees(tilt):.1f}° from the base's ground plane "
            f"(at most {math.degrees(MAX_TILT):.0f}° can be flattened into a planar scan)"
        )
    ranges = np.asarray(ranges, dtype=np.float64)
    beams = ranges.shape[1]
    angle_max = angle_min + angle_increment * (beams - 1)
    yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    upside_down = rotation[2, 2] < 0
    # Turned grid: beam j of the result looks where beam j (or n-1-j, upside down) of the laser did.
    grid_min = _wrap(yaw - angle_max if upside_down else yaw + angle_min)
    if upside_down:
        ranges = ranges[:, ::-1]
    offset = float(np.hypot(matrix[0, 3], matrix[1, 3]))
    geometry = dict(angle_min=grid_min, angle_increment=angle_increment)
    if offset < 1e-9:
        return dict(ranges=np.ascontiguousarray(ranges), range_min=range_min, range_max=range_max, **geometry)

    # Bearing of each (reordered) beam in the base frame, from the full 3-D rotation.
    laser_angles = angle_min + angle_increment * np.arange(beams)
    if upside_down:
        laser_angles = laser_angles[::-1]
    directions = rotation[:2, :2] @ np.vstack([np.cos(laser_angles), np.sin(laser_angles)])
    finite = np.isfinite(ranges)
    r = np.where(finite, ranges, 0.0)
    px = matrix[0, 3] + r * directions[0]
    py = matrix[1, 3] + r * directions[1]

    step = abs(angle_increment)
    full_turn = beams * step >= 2 * math.pi - 1e-9
    out = np.full(ranges.shape, np.inf)
    flat = out.reshape(-1)
    scan_index = np.broadcast_to(np.arange(ranges.shape[0])[:, None], ranges.shape)

    def grid_position(x, y):
        # Fractional beam index of the bearing of (x, y) on the turned grid.
        delta = (np.arctan2(y, x) - grid_min) * math.copysign(1.0, angle_increment)
        return np.mod(delta + step / 2, 2 * math.pi) / step - 0.5

    def deposit(scan, bin_, rho):
        if full_turn:
            bin_ = np.mod(bin_, beams)
        keep = (bin_ >= 0) & (bin_ < beams) & np.isfinite(rho) & (rho > 0)
        np.minimum.at(flat, scan[keep] * beams + bin_[keep], rho[keep])

    # Segments between neighbouring returns fill the bins between their end points.
    j = grid_position(px, py)
    ax, ay, bx, by = px[:, :-1], py[:, :-1], px[:, 1:], py[:, 1:]
    ex, ey = bx - ax, by - ay
    near = np.maximum(r[:, :-1], r[:, 1:]) * step * JOIN_BEAMS + JOIN_SLACK
    joined = finite[:, :-1] & finite[:, 1:] & (np.hypot(ex, ey) <= near)

    # A return on no surface segment lands in its nearest bin.
    alone = finite.copy()
    alone[:, :-1] &= ~joined
    alone[:, 1:] &= ~joined
    deposit(scan_index[alone], np.rint(j[alone]).astype(np.int64), np.hypot(px, py)[alone])
    ja = j[:, :-1][joined]
    period = 2 * math.pi / step  # bins per revolution; a segment spans the short way round
    span = np.mod(j[:, 1:][joined] - ja + period / 2, period) - period / 2
    lo = np.ceil(np.minimum(ja, ja + span)).astype(np.int64)
    hi = np.floor(np.maximum(ja, ja + span)).astype(np.int64)
    count = np.clip(hi - lo + 1, 0, None)
    if count.sum():
        pick = np.repeat(np.arange(len(lo)), count)
        bin_ = lo[pick] + (np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count))
        psi = grid_min + angle_increment * bin_
        ux, uy = np.cos(psi), np.sin(psi)
        sx, sy, dx, dy = ax[joined][pick], ay[joined][pick], ex[joined][pick], ey[joined][pick]
        with np.errstate(divide="ignore", invalid="ignore"):
            # The ray ρ·u meets the segment s + t·d where ρ = (s × d) / (u × d).
            rho = (sx * dy - sy * dx) / (ux * dy - uy * dx)
        deposit(scan_index[:, :-1][joined][pick], bin_, rho)

    return dict(
        ranges=out,
        range_min=max(0.0, range_min - offset),
        range_max=range_max + offset,
        **geometry,
    )


def _wrap(angle):
    return float((angle + math.pi) % (2 * math.pi) - math.pi)
