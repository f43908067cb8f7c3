"""``jackal_maze``, the paper's maze (§IV-A): four areas along one course, laid out as a U
so the grid stays small (24.5 m × 16 m, 490 × 320 cells). (1) *curve*: a pathway between
sinusoidal walls, 1.6–2.0 m wide, five bends; (2) *obstacle*: a 7 m × 8.5 m field of 10–19
seeded round and square posts with every passage between posts (and between a post and a
wall, or the post is pushed into the wall) ≥ 1.0 m, crossed by a route planned through it;
(3) *corridor*: 0.95 m wide, with a 90° bend and an S-jog; (4) *open*: an 11.5 m × 10.5 m
empty hall with the goal at its far end. The whole world is closed by walls (every cell
not carved out is occupied).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from appld.demonstration import OCCUPIED
from appld.sim.geometry import (
    ROUTE_STEP,
    Canvas,
    arc_line_path,
    chaikin,
    grid_clearance,
    heading,
    polyline_length,
    resample,
    shape_bound,
    shape_distance,
)
from appld.sim.spec import Region, WorldSpec

# Layout (metres).  Grid 24.5 × 16, origin (0, 0).
_MAZE_SIZE = (24.5, 16.0)
_CURVE_BOX = (0.0, 0.0, 17.0, 4.5)  # region boxes (touching end to end along the route)
_FIELD_BOX = (17.0, 0.0, 24.5, 9.0)
_CORRIDOR_BOX = (12.0, 9.0, 24.5, 16.0)
_OPEN_BOX = (0.0, 4.5, 12.0, 16.0)
_FIELD_FREE = (17.0, 0.5, 24.0, 9.0)  # carved free area of the obstacle field
_OPEN_FREE = (0.5, 5.0, 12.0, 15.5)  # carved free area of the open space
_CURVE_MID_Y, _CURVE_AMP, _CURVE_WAVELENGTH, _CURVE_HALF_PERIODS = 2.25, 0.75, 6.0, 5
_CURVE_WAVE_X0 = 1.5
_MAZE_START_X = 1.2
_CURVE_BACK_X = 0.5  # back wall behind the start
_CORRIDOR_X = 20.5  # corridor mouth on the field's top wall
_CORRIDOR_WIDTH = 0.95
_OPEN_GOAL = (2.0, 12.5)
_POST_GAP = 1.0  # minimum passage between posts / post and wall
_POST_SPACING = 1.8  # hexagonal lattice of candidate post sites
_POST_JITTER = 0.18
_POST_DROP = 0.1
_FIELD_CLEARANCE = 0.45  # required clearance of the route through the field


@functools.lru_cache(maxsize=32)
def jackal_maze(seed: int) -> WorldSpec:
    return _jackal_maze(seed)


def _curve_centerline():
    """Centre line of the curvy pathway (dense), from behind the start to the field wall."""
    x = np.linspace(0.4, _CURVE_BOX[2], int(round((_CURVE_BOX[2] - 0.4) / 0.01)) + 1)
    u = np.clip((x - _CURVE_WAVE_X0) / _CURVE_WAVELENGTH, 0.0, _CURVE_HALF_PERIODS / 2.0)
    y = _CURVE_MID_Y - _CURVE_AMP * np.cos(2 * np.pi * u)
    return np.column_stack([x, y])


def _curve_width(x):
    """Free width of the curvy pathway at x: 1.6–2.0 m."""
    return 1.8 + 0.2 * np.sin(2 * np.pi * (np.asarray(x) - 0.4) / 7.3)


def _corridor_centerline():
    path, _heading = arc_line_path(
        _CORRIDOR_X,
        _FIELD_FREE[3],
        math.pi / 2,
        [("S", 1.5), ("L", 90, 1.0), ("S", 2.0), ("L", 30, 1.5), ("S", 1.0), ("R", 30, 1.5)],
    )
    x_end, y_end = path[-1]
    tail = np.column_stack([np.linspace(x_end, _CORRIDOR_BOX[0], 200), np.full(200, y_end)])
    return np.vstack([path, tail[1:]])


def _sample_posts(rng, entry, exit_):
    """Seeded round and square posts on a jittered hexagonal lattice over the field (random
    phase, random drop-outs), keeping every passage between two posts or a post and a wall
    ≥ _POST_GAP (measured between bounding circles, so real passages are wider)."""
    fx0, fy0, fx1, fy1 = _FIELD_FREE
    row_step = _POST_SPACING * math.sqrt(3.0) / 2.0
    px0, py0 = rng.uniform(0, _POST_SPACING), rng.uniform(0, row_step)
    centres = []
    for i in range(int((fy1 - fy0) / row_step) + 2):
        shift = 0.5 * _POST_SPACING * (i % 2)
        for j in range(int((fx1 - fx0) / _POST_SPACING) + 2):
            centres.append(
                (
                    fx0 + px0 + shift + j * _POST_SPACING - _POST_SPACING / 2,
                    fy0 + py0 + i * row_step - row_step / 2,
                )
            )
    posts = []
    for cx, cy in centres:
        # draw every random number for every lattice site so the stream does not depend on
        # which sites are rejected
        jx, jy = rng.uniform(-_POST_JITTER, _POST_JITTER, 2)
        keep = rng.random() >= _POST_DROP
        kind = "disc" if rng.random() < 0.5 else "square"
        size = rng.uniform(0.18, 0.32)
        angle = rng.uniform(0, math.pi / 2)
        if not keep:
            continue
        s = {"kind": kind, "x": cx + jx, "y": cy + jy, "r": size, "h": size * 0.85, "a": angle}
        b = shape_bound(s)
        if not (fx0 <= s["x"] <= fx1 and fy0 <= s["y"] <= fy1):
            continue
        # a post too close to a wall to leave a passage is pushed into it (a bump on the wall)
        for axis, lo, hi in (("x", fx0, fx1), ("y", fy0, fy1)):
            if 0.0 < s[axis] - lo - b < _POST_GAP:
                s[axis] = lo + 0.3 * b
            elif 0.0 < hi - s[axis] - b < _POST_GAP:
                s[axis] = hi - 0.3 * b
        # keep the mouths and their straight approaches clear
        if _segment_distance(s["x"], s["y"], (fx0, entry[1]), entry) < 1.1 + b:
            continue
        if _segment_distance(s["x"], s["y"], exit_, (exit_[0], fy1)) < 1.1 + b:
            continue
        if any(math.hypot(s["x"] - p["x"], s["y"] - p["y"]) - b - shape_bound(p) < _POST_GAP for p in posts):
            continue
        posts.append(s)
    return posts


def _segment_distance(x, y, a, b):
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    t = min(1.0, max(0.0, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(x - ax - t * dx, y - ay - t * dy)


def _field_clearance(posts, x, y):
    """Analytic clearance in the field treated as a closed box (conservative near mouths)."""
    fx0, fy0, fx1, fy1 = _FIELD_FREE
    d = np.minimum.reduce([x - fx0, fx1 - x, y - fy0, fy1 - y])
    for p in posts:
        d = np.minimum(d, shape_distance(p, x, y))
    return d


def _dijkstra_grid(free, cost, start, goal):
    """8-connected Dijkstra on a boolean grid; returns the list of (row, col) or None."""
    import heapq

    h, w = free.shape
    dist = np.full(free.shape, np.inf)
    prev = np.full(free.shape + (2,), -1, dtype=np.int64)
    dist[start] = 0.0
    heap = [(0.0, start)]
    steps = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        if (r, c) == goal:
            break
        for dr, dc in steps:
            rr, cc = r + dr, c + dc
            if 0 <= rr < h and 0 <= cc < w and free[rr, cc]:
                nd = d + math.hypot(dr, dc) * 0.5 * (cost[r, c] + cost[rr, cc])
                if nd < dist[rr, cc]:
                    dist[rr, cc] = nd
                    prev[rr, cc] = (r, c)
                    heapq.heappush(heap, (nd, (rr, cc)))
    if not np.isfinite(dist[goal]):
        return None
    path = [goal]
    while path[-1] != start:
        path.append(tuple(prev[path[-1]]))
    return path[::-1]


def _field_route(posts, entry, exit_):
    """Plan a smooth route through the obstacle field from entry to exit (clearance ≥
    _FIELD_CLEARANCE), or None when the posts leave no such passage."""
    step = 0.1
    fx0, fy0, fx1, fy1 = _FIELD_FREE
    xs = np.arange(fx0 + step / 2, fx1, step)
    ys = np.arange(fy0 + step / 2, fy1, step)
    gx, gy = np.meshgrid(xs, ys)
    clear = _field_clearance(posts, gx, gy)
    free = clear >= _FIELD_CLEARANCE
    cost = 1.0 + 3.0 * np.clip(1.0 - clear, 0.0, None)  # prefer the middle of passages
    a = (int(round((entry[1] - ys[0]) / step)), int(round((entry[0] - xs[0]) / step)))
    b = (int(round((exit_[1] - ys[0]) / step)), int(round((exit_[0] - xs[0]) / step)))
    if not (free[a] and free[b]):
        return None
    cells = _dijkstra_grid(free, cost, a, b)
    if cells is None:
        return None
    pts = np.array([(xs[c], ys[r]) for r, c in cells])
    pts[0], pts[-1] = entry, exit_
    return pts


def _jackal_maze(seed: int) -> WorldSpec:
    rng = np.random.default_rng(seed)
    canvas = Canvas(*_MAZE_SIZE)

    # (1) curve: carve the sinusoidal pathway, clipped to its region
    curve_line = _curve_centerline()
    canvas.carve_tube(
        curve_line, _curve_width(curve_line[:, 0]) / 2.0, clip=(_CURVE_BACK_X,) + _CURVE_BOX[1:]
    )
    curve_route = resample(curve_line[curve_line[:, 0] >= _MAZE_START_X - 1e-9], ROUTE_STEP)
    field_entry = tuple(curve_route[-1])  # (17, 3) on the field's left wall

    # (3) corridor and (4) open space
    corridor_line = _corridor_centerline()
    canvas.carve_tube(corridor_line, _CORRIDOR_WIDTH / 2.0, clip=_CORRIDOR_BOX)
    canvas.set_box(*_OPEN_FREE, 0)

    # (2) obstacle field: carve, place posts, plan a route through them
    canvas.set_box(*_FIELD_FREE, 0)
    inner_entry = np.array([field_entry[0] + 1.0, field_entry[1]])
    field_exit = np.array([_CORRIDOR_X, _FIELD_FREE[3]])
    inner_exit = field_exit - [0.0, 1.0]
    field_canvas = None
    for _attempt in range(50):
        posts = _sample_posts(rng, inner_entry, inner_exit)
        raw = _field_route(posts, inner_entry, inner_exit)
        if raw is None:
            continue
        trial = Canvas(*_MAZE_SIZE)
        trial.occ[:] = canvas.occ
        for p in posts:
            trial.fill_shape(p, inflate=0.0)
        # a human-like line: the medial Dijkstra path, thinned to ~0.6 m and corner-cut
        coarse = resample(raw, 0.6)
        skeleton = np.vstack(
            [[field_entry, field_entry + np.array([0.5, 0.0])], coarse, [field_exit - [0.0, 0.5], field_exit]]
        )
        candidates = [chaikin(skeleton, it) for it in (4, 3, 2)] + [
            np.vstack([[field_entry], raw, [field_exit]])
        ]
        for cand in candidates:
            field_route = resample(cand, ROUTE_STEP)
            inside = field_route[:, 0] > _FIELD_FREE[0] + 0.3
            inside &= field_route[:, 1] < _FIELD_FREE[3] - 0.3
            if (grid_clearance(trial, field_route[inside]) >= _FIELD_CLEARANCE - 0.03).all():
                field_canvas = trial
                break
        if field_canvas is not None:
            break
    if field_canvas is None:  # pragma: no cover - the sampling constraints make this unreachable
        raise RuntimeError(f"jackal_maze: no feasible obstacle field for seed {seed}")
    canvas = field_canvas

    corridor_route = resample(corridor_line, ROUTE_STEP)
    open_entry = corridor_route[-1]
    gx, _gy = _OPEN_GOAL
    span = open_entry[0] - gx
    t = np.linspace(0, 1, 2001)[:, None]
    h00, h10, h01, h11 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    tangent = np.array([-span, 0.0])
    open_line = h00 * open_entry + h10 * tangent + h01 * np.array(_OPEN_GOAL) + h11 * tangent
    open_route = resample(open_line, ROUTE_STEP)

    # close the world: outer frame always occupied
    canvas.occ[0, :] = canvas.occ[-1, :] = OCCUPIED
    canvas.occ[:, 0] = canvas.occ[:, -1] = OCCUPIED

    pieces = [
        ("curve", _CURVE_BOX, curve_route),
        ("obstacle", _FIELD_BOX, field_route),
        ("corridor", _CORRIDOR_BOX, corridor_route),
        ("open", _OPEN_BOX, open_route),
    ]
    route = np.vstack([pieces[0][2]] + [p[2][1:] for p in pieces[1:]])
    # region k spans route vertices bounds[k]..bounds[k+1]; poses face along the route
    # (central difference at the shared boundary vertices, so touching regions agree exactly)
    bounds = np.cumsum([0] + [len(p[2]) - 1 for p in pieces])

    def pose_at(i):
        a, b = route[max(i - 1, 0)], route[min(i + 1, len(route) - 1)]
        return (*route[i], heading(a, b))

    regions = [
        Region(name, box, pose_at(bounds[k]), pose_at(bounds[k + 1]))
        for k, (name, box, _) in enumerate(pieces)
    ]
    meta = {
        "region_lengths": {name: polyline_length(piece) for name, _, piece in pieces},
        "corridor_width": _CORRIDOR_WIDTH,
        "curve_width": (1.6, 2.0),
        "posts": tuple(dict(p) for p in posts),
        "post_gap": _POST_GAP,
        "seed": seed,
    }
    return WorldSpec(
        "jackal_maze",
        canvas.occ,
        canvas.res,
        canvas.origin,
        regions[0].start,
        regions[-1].goal,
        regions,
        route,
        "jackal",
        meta,
    )
