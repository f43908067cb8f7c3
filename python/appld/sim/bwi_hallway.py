"""``bwi_hallway``: A straight 15 m office hallway, 2.2 m wide, with door recesses on both walls; one region;
the BWIBot (circular, radius 0.3 m).
"""

from __future__ import annotations

import functools

from appld.sim.geometry import ROUTE_STEP, Canvas, resample
from appld.sim.spec import Region, WorldSpec

_HALL_LENGTH, _HALL_WIDTH, _HALL_MARGIN = 15.0, 2.2, 0.5
_HALL_DOORS = ((2.5, 1), (5.0, -1), (7.8, 1), (10.2, -1), (12.0, 1))  # (centre x, wall side)
_HALL_DOOR_WIDTH, _HALL_DOOR_DEPTH = 1.0, 0.3


@functools.lru_cache(maxsize=1)
def bwi_hallway() -> WorldSpec:
    width = _HALL_LENGTH + 2 * _HALL_MARGIN
    height = _HALL_WIDTH + 2 * (_HALL_DOOR_DEPTH + _HALL_MARGIN)
    canvas = Canvas(width, height)
    y0 = _HALL_MARGIN + _HALL_DOOR_DEPTH
    y1 = y0 + _HALL_WIDTH
    x0, x1 = _HALL_MARGIN, _HALL_MARGIN + _HALL_LENGTH
    canvas.set_box(x0, y0, x1, y1, 0)
    for xc, side in _HALL_DOORS:
        dx0, dx1 = x0 + xc - _HALL_DOOR_WIDTH / 2, x0 + xc + _HALL_DOOR_WIDTH / 2
        if side > 0:
            canvas.set_box(dx0, y1, dx1, y1 + _HALL_DOOR_DEPTH, 0)
        else:
            canvas.set_box(dx0, y0 - _HALL_DOOR_DEPTH, dx1, y0, 0)
    yc = 0.5 * (y0 + y1)
    start = (x0 + 1.0, yc, 0.0)
    goal = (x1 - 2.0, yc, 0.0)  # the end wall stays beyond the 2 m the segmenter clips scans at
    route = resample([start[:2], goal[:2]], ROUTE_STEP)
    region = Region("hallway", (0.0, 0.0, width, height), start, goal)
    meta = {"region_lengths": {"hallway": goal[0] - start[0]}, "hallway_width": _HALL_WIDTH}
    return WorldSpec(
        "bwi_hallway", canvas.occ, canvas.res, canvas.origin, start, goal, [region], route, "bwibot", meta
    )
