"""``barn_<i>``: A BARN benchmark world (Perille et al. 2020, MIT licence), read at run time from the
``barn.npz`` given by the ``barn_path`` argument or the ``APPLD_BARN`` environment
variable (the data is not shipped with this package).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from appld.demonstration import OCCUPIED
from appld.sim.geometry import (
    RESOLUTION,
    ROUTE_STEP,
    Canvas,
    frozen,
    grid_clearance,
    heading,
    polyline_length,
    resample,
)
from appld.sim.spec import Region, WorldSpec

BARN_COUNT = 300
"""Number of BARN worlds (barn_0 … barn_299)."""


@functools.lru_cache(maxsize=16)
def _barn_arrays(path: str):
    with np.load(path, allow_pickle=False) as d:
        return {k: np.array(d[k]) for k in d.files}


@functools.lru_cache(maxsize=32)
def barn_world(index: int, path: str) -> WorldSpec:
    try:
        d = _barn_arrays(path)
    except (OSError, ValueError) as exc:
        raise ValueError(f"cannot read BARN data {path!r}: {exc}") from None
    o, po = d["cylinder_offsets"], d["path_offsets"]
    cyl = d["cylinder_xy"][o[index] : o[index + 1]].astype(float)
    radius = float(d["cylinder_radius"])
    start = tuple(float(v) for v in d["start_pose"])
    goal_xy = tuple(float(v) for v in d["goal_xy"])
    path_xy = d["path_xy"][po[index] : po[index + 1]].astype(float)
    # grid: the field plus room below (start) and above (goal), closed by a frame
    x0 = float(cyl[:, 0].min()) - radius - 0.5
    x1 = float(cyl[:, 0].max()) + radius + 0.5
    y0 = float(cyl[:, 1].min()) - radius - 0.5
    y1 = max(goal_xy[1] + 1.5, float(cyl[:, 1].max()) + 1.0)
    x0, y0 = math.floor(x0 / RESOLUTION) * RESOLUTION, math.floor(y0 / RESOLUTION) * RESOLUTION
    canvas = Canvas(x1 - x0, y1 - y0, origin=(x0, y0), fill=0)
    for cx, cy in cyl:
        # true geometry: a cell is occupied when its centre lies inside the cylinder
        canvas.fill_shape({"kind": "disc", "x": cx, "y": cy, "r": radius}, inflate=0.0)
    canvas.occ[0, :] = canvas.occ[-1, :] = OCCUPIED
    canvas.occ[:, 0] = canvas.occ[:, -1] = OCCUPIED
    # The stored reference paths can begin with a detour away from the start; join the start
    # to the path vertex that makes the route shortest through free space (clearance ≥ 0.3 m).
    rest = np.concatenate([np.cumsum(np.hypot(*np.diff(path_xy[::-1], axis=0).T))[::-1], [0.0]])
    best, best_len = 0, np.inf
    for i in range(len(path_xy) // 2 + 1):
        length = math.hypot(*(path_xy[i] - start[:2])) + rest[i]
        if length < best_len - 1e-9:
            seg = resample([start[:2], path_xy[i]], 0.025)
            if (grid_clearance(canvas, seg, 0.3) >= 0.3).all():
                best, best_len = i, length
    route = resample(np.vstack([[start[:2]], path_xy[best:], [goal_xy]]), ROUTE_STEP)
    goal = (*goal_xy, heading(route[-2], route[-1]))
    box = (x0, y0, x0 + canvas.w * RESOLUTION, y0 + canvas.h * RESOLUTION)
    region = Region("barn", box, start, goal)
    meta = {
        "barn_index": index,
        "cylinder_radius": radius,
        "cylinders": frozen(cyl),
        "region_lengths": {"barn": polyline_length(route)},
        # the benchmark's L (start → full stored path → goal), for T_opt = L / 2
        "benchmark_path_length": polyline_length(np.vstack([[start[:2]], path_xy, [goal_xy]])),
    }
    return WorldSpec(
        f"barn_{index}", canvas.occ, RESOLUTION, canvas.origin, start, goal, [region], route, "jackal", meta
    )
