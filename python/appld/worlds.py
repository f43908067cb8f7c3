"""Built-in simulated worlds: occupancy grids with a start, a goal, named regions and a route.

Every world is deterministic from ``(name, seed)`` and built with numpy only.  The grid is the
one the C++ simulator and ray caster consume: ``occupancy`` is uint8 H × W, row index = y,
column index = x, 0 free and :data:`OCCUPIED` (100, non-zero) occupied; ``resolution`` is
metres per cell and ``origin`` is the world (x, y) of the lower-left (outer) corner of cell
(0, 0), so cell (r, c) covers ``[ox + c·res, ox + (c+1)·res) × [oy + r·res, oy + (r+1)·res)``.

Worlds (see :data:`WORLD_NAMES`):

``jackal_maze``
    The paper's maze (§IV-A): four areas along one course, laid out as a U so the grid stays
    small (24.5 m × 16 m, 490 × 320 cells).  (1) *curve*: a pathway between sinusoidal walls,
    1.6–2.0 m wide, five bends; (2) *obstacle*: a 7 m × 8.5 m field of 10–19 seeded round and
    square posts with every passage between posts (and between a post and a wall, or the post
    is pushed into the wall) ≥ 1.0 m,
    crossed by a route planned through it; (3) *corridor*: 0.95 m wide, with a 90° bend and an
    S-jog; (4) *open*: an 11.5 m × 10.5 m empty hall with the goal at its far end.  The whole
    world is closed by walls (every cell not carved out is occupied).
``bwi_hallway``
    A straight 14 m office hallway, 2.2 m wide, with door recesses on both walls; one region;
    the BWIBot (circular, radius 0.3 m).
``barn_<i>``, i = 0..299
    A BARN benchmark world (Perille et al. 2020, MIT licence), read at run time from the
    ``barn.npz`` given by the ``barn_path`` argument or the ``APPLD_BARN`` environment
    variable (the data is not shipped with this package).

Regions are listed in traversal order and touch end to end; region k's ``start`` and ``goal``
lie on the route at its entry and exit, facing along the route.  :meth:`WorldSpec.region_at`
resolves points on a shared boundary to the *later* region, so a region's start point belongs
to that region.
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

OCCUPIED = 100
"""Value of an occupied cell (non-zero; matches :data:`appld.demonstration.OCCUPIED`)."""

RESOLUTION = 0.05
"""Grid resolution of the built-in worlds, metres per cell."""

JACKAL_HALF_EXTENTS = (0.31, 0.265)
"""Half length and half width (m) of the padded Jackal footprint (±0.21 × ±0.165 plus 0.1)."""

BWIBOT_RADIUS = 0.3
"""Radius (m) of the circular BWIBot footprint."""

WORLD_NAMES = ("jackal_maze", "bwi_hallway")
"""Names of the built-in worlds; BARN worlds are named ``barn_0`` … ``barn_299`` in addition."""

BARN_COUNT = 300


# --------------------------------------------------------------------------------------------
# Public data types
# --------------------------------------------------------------------------------------------


def _frozen(a, dtype=np.float64):
    a = np.array(a, dtype=dtype, copy=True, order="C")
    a.setflags(write=False)
    return a


def _pose(p) -> tuple:
    x, y, yaw = (float(v) for v in p)
    return (x, y, yaw)


@dataclass(frozen=True, eq=False)
class Region:
    """A named context area: an axis-aligned ``box`` (x0, y0, x1, y1) and, optionally, a
    polygon (N × 2, inside the box) that replaces the box for membership tests."""

    name: str
    box: tuple
    start: tuple
    goal: tuple
    polygon: np.ndarray | None = None

    def __post_init__(self):
        x0, y0, x1, y1 = (float(v) for v in self.box)
        if not (x1 > x0 and y1 > y0):
            raise ValueError(f"region {self.name!r}: box must have x1 > x0 and y1 > y0, got {self.box}")
        object.__setattr__(self, "box", (x0, y0, x1, y1))
        object.__setattr__(self, "start", _pose(self.start))
        object.__setattr__(self, "goal", _pose(self.goal))
        if self.polygon is not None:
            poly = _frozen(self.polygon)
            if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3:
                raise ValueError(f"region {self.name!r}: polygon must be N × 2 with N ≥ 3")
            object.__setattr__(self, "polygon", poly)

    def contains(self, x, y) -> np.ndarray:
        """Boolean array: which points (x, y) lie in the region (boundary included)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        x0, y0, x1, y1 = self.box
        inside = (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
        if self.polygon is not None:
            inside &= _point_in_polygon(x, y, self.polygon)
        return inside


@dataclass(frozen=True, eq=False)
class WorldSpec:
    """A simulated world.  Arrays are read-only; the object is immutable."""

    name: str
    occupancy: np.ndarray
    resolution: float
    origin: tuple
    start: tuple
    goal: tuple
    regions: tuple
    route: np.ndarray
    robot: str
    meta: Mapping = field(default_factory=dict)

    def __post_init__(self):
        occ = np.asarray(self.occupancy)
        if occ.ndim != 2:
            raise ValueError("occupancy must be 2-D")
        object.__setattr__(self, "occupancy", _frozen(occ, np.uint8))
        object.__setattr__(self, "resolution", float(self.resolution))
        object.__setattr__(self, "origin", (float(self.origin[0]), float(self.origin[1])))
        object.__setattr__(self, "start", _pose(self.start))
        object.__setattr__(self, "goal", _pose(self.goal))
        object.__setattr__(self, "regions", tuple(self.regions))
        route = _frozen(self.route)
        if route.ndim != 2 or route.shape[1] != 2 or len(route) < 2:
            raise ValueError("route must be N × 2 with N ≥ 2")
        object.__setattr__(self, "route", route)
        if self.robot not in ("jackal", "bwibot"):
            raise ValueError(f"robot must be 'jackal' or 'bwibot', got {self.robot!r}")

    # geometry ------------------------------------------------------------------------------

    @property
    def shape(self) -> tuple:
        """(H, W) of the grid in cells."""
        return self.occupancy.shape

    @property
    def size(self) -> tuple:
        """(width, height) of the grid in metres."""
        h, w = self.occupancy.shape
        return (w * self.resolution, h * self.resolution)

    @property
    def extent(self) -> tuple:
        """(x0, x1, y0, y1) of the grid in world metres (matplotlib ``imshow`` order)."""
        w, h = self.size
        return (self.origin[0], self.origin[0] + w, self.origin[1], self.origin[1] + h)

    def world_to_cell(self, x, y):
        """(row, col) integer arrays of the cells containing world points (may be outside)."""
        c = np.floor((np.asarray(x, float) - self.origin[0]) / self.resolution).astype(np.int64)
        r = np.floor((np.asarray(y, float) - self.origin[1]) / self.resolution).astype(np.int64)
        return r, c

    def occupied_at(self, x, y) -> np.ndarray:
        """Boolean array: is the cell under each world point occupied (outside the grid: yes)."""
        r, c = self.world_to_cell(x, y)
        h, w = self.occupancy.shape
        inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
        out = np.ones(np.shape(r), dtype=bool)
        out[inside] = self.occupancy[r[inside], c[inside]] != 0
        return out

    def footprint_free(self, x, y, yaw, half_length=None, half_width=None) -> bool:
        """True if no occupied cell lies under the robot at pose (x, y, yaw).

        The Jackal is the rectangle ±half_length × ±half_width (default: the padded footprint
        :data:`JACKAL_HALF_EXTENTS`); the BWIBot is a disc of :data:`BWIBOT_RADIUS` unless
        half extents are given.  Every cell the shape overlaps is checked (the shape is
        sampled at a quarter of the cell size, boundary included).
        """
        step = self.resolution / 4.0
        if self.robot == "bwibot" and half_length is None and half_width is None:
            r = BWIBOT_RADIUS
            n = int(math.ceil(2 * r / step)) + 1
            u = np.linspace(-r, r, n)
            gx, gy = np.meshgrid(u, u)
            keep = gx**2 + gy**2 <= r * r
            px, py = gx[keep], gy[keep]
            ang = np.linspace(0, 2 * np.pi, int(2 * np.pi * r / step), endpoint=False)
            px = np.concatenate([px, r * np.cos(ang)])
            py = np.concatenate([py, r * np.sin(ang)])
        else:
            hl = JACKAL_HALF_EXTENTS[0] if half_length is None else float(half_length)
            hw = JACKAL_HALF_EXTENTS[1] if half_width is None else float(half_width)
            u = np.linspace(-hl, hl, int(math.ceil(2 * hl / step)) + 1)
            v = np.linspace(-hw, hw, int(math.ceil(2 * hw / step)) + 1)
            gu, gv = np.meshgrid(u, v)
            cy, sy = math.cos(yaw), math.sin(yaw)
            px = cy * gu.ravel() - sy * gv.ravel()
            py = sy * gu.ravel() + cy * gv.ravel()
        return not bool(self.occupied_at(x + px, y + py).any())

    # regions and route ---------------------------------------------------------------------

    def region_at(self, x, y) -> np.ndarray:
        """Index of the region containing each point (−1 outside all regions), vectorised.

        On a boundary shared by two regions the later one (higher index) wins.
        """
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        out = np.full(np.broadcast(x, y).shape, -1, dtype=np.int64)
        for k, reg in enumerate(self.regions):
            out[reg.contains(x, y)] = k
        return out if out.ndim else int(out)

    @property
    def route_arclength(self) -> np.ndarray:
        """Cumulative arc length (m) at each route vertex, starting at 0."""
        d = np.hypot(*np.diff(self.route, axis=0).T)
        return np.concatenate([[0.0], np.cumsum(d)])

    @property
    def route_length(self) -> float:
        return float(self.route_arclength[-1])

    def region_names(self) -> list:
        return [r.name for r in self.regions]

    def static_map(self):
        """The occupancy grid as an :class:`appld.demonstration.StaticMap`."""
        from .demonstration import StaticMap

        return StaticMap(self.occupancy, self.resolution, np.array(self.origin))


# --------------------------------------------------------------------------------------------
# Entry point
# --------------------------------------------------------------------------------------------


def make_world(name: str, seed: int = 0, barn_path: str | os.PathLike | None = None) -> WorldSpec:
    """Build the world ``name`` (one of :data:`WORLD_NAMES` or ``barn_<i>``) from ``seed``.

    The same (name, seed) always gives identical arrays; the seed only changes the random
    parts (the maze's obstacle field).  Results are cached and immutable.
    """
    if not isinstance(name, str):
        raise ValueError(f"world name must be a string, got {type(name).__name__}")
    seed = int(seed)
    if name == "jackal_maze":
        return _jackal_maze_cached(seed)
    if name == "bwi_hallway":
        return _bwi_hallway_cached()
    if name.startswith("barn_") and name[5:].isdigit():
        index = int(name[5:])
        if not 0 <= index < BARN_COUNT:
            raise ValueError(f"BARN world index must be 0..{BARN_COUNT - 1}, got {index}")
        path = barn_path if barn_path is not None else os.environ.get("APPLD_BARN")
        if not path:
            raise ValueError(
                f"world {name!r} needs the BARN data: pass barn_path= or set APPLD_BARN to the barn.npz path"
            )
        return _barn_world(index, os.fspath(path))
    known = ", ".join(WORLD_NAMES) + f", barn_0 … barn_{BARN_COUNT - 1} (with APPLD_BARN)"
    raise ValueError(f"unknown world {name!r}; known worlds: {known}")


# --------------------------------------------------------------------------------------------
# Geometry helpers (numpy only)
# --------------------------------------------------------------------------------------------


def _point_in_polygon(x, y, poly) -> np.ndarray:
    """Even-odd rule, vectorised over points."""
    inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
    px, py = poly[:, 0], poly[:, 1]
    qx, qy = np.roll(px, -1), np.roll(py, -1)
    for ax, ay, bx, by in zip(px, py, qx, qy):
        crosses = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = ax + (y - ay) * (bx - ax) / (by - ay)
        inside ^= crosses & (x < xint)
    return inside


def _resample(poly, step):
    """Resample a polyline uniformly by arc length (endpoints kept, spacing ≤ step)."""
    poly = np.asarray(poly, dtype=float)
    d = np.hypot(*np.diff(poly, axis=0).T)
    keep = np.concatenate([[True], d > 1e-9])
    poly = poly[keep]
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(poly, axis=0).T))])
    n = max(1, int(math.ceil(s[-1] / step)))
    t = np.linspace(0.0, s[-1], n + 1)
    return np.column_stack([np.interp(t, s, poly[:, 0]), np.interp(t, s, poly[:, 1])])


def _polyline_length(poly) -> float:
    return float(np.hypot(*np.diff(np.asarray(poly), axis=0).T).sum())


def _heading(p, q) -> float:
    return math.atan2(q[1] - p[1], q[0] - p[0])


def _arc_line_path(x, y, heading, commands, step=0.01):
    """Dense polyline from a pose and a list of ("S", length) / ("L"|"R", degrees, radius)."""
    pts = [(x, y)]
    for cmd in commands:
        if cmd[0] == "S":
            n = max(1, int(math.ceil(cmd[1] / step)))
            for i in range(1, n + 1):
                s = cmd[1] * i / n
                pts.append((x + s * math.cos(heading), y + s * math.sin(heading)))
            x, y = pts[-1]
        else:
            sign = 1.0 if cmd[0] == "L" else -1.0
            ang, rad = math.radians(cmd[1]), cmd[2]
            cx = x - sign * rad * math.sin(heading)
            cy = y + sign * rad * math.cos(heading)
            n = max(1, int(math.ceil(ang * rad / step)))
            a0 = heading - sign * math.pi / 2
            for i in range(1, n + 1):
                a = a0 + sign * ang * i / n
                pts.append((cx + rad * math.cos(a), cy + rad * math.sin(a)))
            x, y = pts[-1]
            heading += sign * ang
    return np.array(pts), heading


def _chaikin(poly, iterations):
    """Chaikin corner cutting with fixed endpoints."""
    p = np.asarray(poly, dtype=float)
    for _ in range(iterations):
        if len(p) < 3:
            break
        q = 0.75 * p[:-1] + 0.25 * p[1:]
        r = 0.25 * p[:-1] + 0.75 * p[1:]
        mid = np.empty((2 * (len(p) - 1), 2))
        mid[0::2], mid[1::2] = q, r
        p = np.vstack([p[:1], mid[1:-1], p[-1:]])
    return p


class _Canvas:
    """An occupancy grid under construction: starts solid, free space is carved out."""

    def __init__(self, width, height, res=RESOLUTION, origin=(0.0, 0.0), fill=OCCUPIED):
        self.res = float(res)
        self.origin = (float(origin[0]), float(origin[1]))
        self.w = int(round(width / res))
        self.h = int(round(height / res))
        self.occ = np.full((self.h, self.w), fill, dtype=np.uint8)

    def _window(self, x0, y0, x1, y1):
        """Index slices and cell-centre coordinate grids of the cells whose centres may lie in
        the box."""
        ox, oy, r = self.origin[0], self.origin[1], self.res
        c0 = max(0, int(math.floor((x0 - ox) / r)))
        c1 = min(self.w, int(math.ceil((x1 - ox) / r)) + 1)
        r0 = max(0, int(math.floor((y0 - oy) / r)))
        r1 = min(self.h, int(math.ceil((y1 - oy) / r)) + 1)
        xs = ox + (np.arange(c0, c1) + 0.5) * r
        ys = oy + (np.arange(r0, r1) + 0.5) * r
        gx, gy = np.meshgrid(xs, ys)
        return (slice(r0, r1), slice(c0, c1)), gx, gy

    def set_box(self, x0, y0, x1, y1, value):
        """Set every cell whose centre lies in the closed box."""
        sl, gx, gy = self._window(x0, y0, x1, y1)
        m = (gx >= x0) & (gx <= x1) & (gy >= y0) & (gy <= y1)
        self.occ[sl][m] = value

    def carve_tube(self, poly, radii, clip=None):
        """Free the cells whose centre is within radius of the polyline (radius interpolated
        linearly along each segment), optionally only inside the clip box."""
        poly = np.asarray(poly, dtype=float)
        radii = np.broadcast_to(np.asarray(radii, dtype=float), (len(poly),))
        cx0, cy0, cx1, cy1 = clip if clip is not None else (-np.inf, -np.inf, np.inf, np.inf)
        for a, b, ra, rb in zip(poly[:-1], poly[1:], radii[:-1], radii[1:]):
            rm = max(ra, rb)
            x0, x1 = max(min(a[0], b[0]) - rm, cx0), min(max(a[0], b[0]) + rm, cx1)
            y0, y1 = max(min(a[1], b[1]) - rm, cy0), min(max(a[1], b[1]) + rm, cy1)
            if x1 < x0 or y1 < y0:
                continue
            sl, gx, gy = self._window(x0, y0, x1, y1)
            d = b - a
            L2 = float(d @ d)
            t = np.zeros_like(gx) if L2 == 0 else np.clip(((gx - a[0]) * d[0] + (gy - a[1]) * d[1]) / L2, 0, 1)
            dist = np.hypot(gx - a[0] - t * d[0], gy - a[1] - t * d[1])
            m = (dist <= ra + t * (rb - ra)) & (gx >= x0) & (gx <= x1) & (gy >= y0) & (gy <= y1)
            self.occ[sl][m] = 0

    def fill_shape(self, shape, inflate):
        """Occupy the cells whose centre lies within ``inflate`` of a post shape."""
        bound = _shape_bound(shape) + inflate
        sl, gx, gy = self._window(shape["x"] - bound, shape["y"] - bound, shape["x"] + bound, shape["y"] + bound)
        m = _shape_distance(shape, gx, gy) <= inflate
        self.occ[sl][m] = OCCUPIED


def _shape_bound(s):
    return s["r"] if s["kind"] == "disc" else s["h"] * math.sqrt(2.0)


def _shape_distance(s, x, y):
    """Distance from points to a post (0 inside): a disc (r) or a square (half size h, angle a)."""
    dx, dy = np.asarray(x) - s["x"], np.asarray(y) - s["y"]
    if s["kind"] == "disc":
        return np.maximum(np.hypot(dx, dy) - s["r"], 0.0)
    c, sn = math.cos(s["a"]), math.sin(s["a"])
    u = np.abs(c * dx + sn * dy) - s["h"]
    v = np.abs(-sn * dx + c * dy) - s["h"]
    return np.hypot(np.maximum(u, 0.0), np.maximum(v, 0.0))


def _grid_clearance(canvas, pts, max_r=1.0):
    """Distance (m) from each point to the nearest occupied cell centre, capped at max_r."""
    out = np.empty(len(pts))
    for i, (x, y) in enumerate(pts):
        sl, gx, gy = canvas._window(x - max_r, y - max_r, x + max_r, y + max_r)
        occ = canvas.occ[sl] != 0
        out[i] = min(max_r, float(np.hypot(gx[occ] - x, gy[occ] - y).min())) if occ.any() else max_r
    return out


# --------------------------------------------------------------------------------------------
# jackal_maze
# --------------------------------------------------------------------------------------------

# Layout (metres).  Grid 24.5 × 16, origin (0, 0).
_MAZE_SIZE = (24.5, 16.0)
_CURVE_BOX = (0.0, 0.0, 17.0, 4.5)        # region boxes (touching end to end along the route)
_FIELD_BOX = (17.0, 0.0, 24.5, 9.0)
_CORRIDOR_BOX = (12.0, 9.0, 24.5, 16.0)
_OPEN_BOX = (0.0, 4.5, 12.0, 16.0)
_FIELD_FREE = (17.0, 0.5, 24.0, 9.0)      # carved free area of the obstacle field
_OPEN_FREE = (0.5, 5.0, 12.0, 15.5)       # carved free area of the open space
_CURVE_MID_Y, _CURVE_AMP, _CURVE_WAVELENGTH, _CURVE_HALF_PERIODS = 2.25, 0.75, 6.0, 5
_CURVE_WAVE_X0 = 1.5
_MAZE_START_X = 1.2
_CURVE_BACK_X = 0.5                        # back wall behind the start
_CORRIDOR_X = 20.5                         # corridor mouth on the field's top wall
_CORRIDOR_WIDTH = 0.95
_OPEN_GOAL = (2.0, 12.5)
_POST_GAP = 1.0                            # minimum passage between posts / post and wall
_POST_SPACING = 1.8                        # hexagonal lattice of candidate post sites
_POST_JITTER = 0.18
_POST_DROP = 0.1
_ROUTE_STEP = 0.05
_FIELD_CLEARANCE = 0.45                    # required clearance of the route through the field


@functools.lru_cache(maxsize=32)
def _jackal_maze_cached(seed: int) -> WorldSpec:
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
    path, heading = _arc_line_path(
        _CORRIDOR_X, _FIELD_FREE[3], math.pi / 2,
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
            centres.append((fx0 + px0 + shift + j * _POST_SPACING - _POST_SPACING / 2,
                            fy0 + py0 + i * row_step - row_step / 2))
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
        s = {"kind": kind, "x": cx + jx, "y": cy + jy,
             "r": size, "h": size * 0.85, "a": angle}
        b = _shape_bound(s)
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
        if any(math.hypot(s["x"] - p["x"], s["y"] - p["y"]) - b - _shape_bound(p) < _POST_GAP for p in posts):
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
        d = np.minimum(d, _shape_distance(p, x, y))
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
    cost = 1.0 + 3.0 * np.clip(1.0 - clear, 0.0, None)   # prefer the middle of passages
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
    canvas = _Canvas(*_MAZE_SIZE)

    # (1) curve: carve the sinusoidal pathway, clipped to its region
    curve_line = _curve_centerline()
    canvas.carve_tube(curve_line, _curve_width(curve_line[:, 0]) / 2.0,
                      clip=(_CURVE_BACK_X,) + _CURVE_BOX[1:])
    curve_route = _resample(curve_line[curve_line[:, 0] >= _MAZE_START_X - 1e-9], _ROUTE_STEP)
    field_entry = tuple(curve_route[-1])                     # (17, 3) on the field's left wall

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
    for attempt in range(50):
        posts = _sample_posts(rng, inner_entry, inner_exit)
        raw = _field_route(posts, inner_entry, inner_exit)
        if raw is None:
            continue
        trial = _Canvas(*_MAZE_SIZE)
        trial.occ[:] = canvas.occ
        for p in posts:
            trial.fill_shape(p, inflate=canvas.res / 2)
        # a human-like line: the medial Dijkstra path, thinned to ~0.6 m and corner-cut
        coarse = _resample(raw, 0.6)
        skeleton = np.vstack([[field_entry, field_entry + np.array([0.5, 0.0])], coarse,
                              [field_exit - [0.0, 0.5], field_exit]])
        candidates = [_chaikin(skeleton, it) for it in (4, 3, 2)] + [np.vstack([[field_entry], raw, [field_exit]])]
        for cand in candidates:
            field_route = _resample(cand, _ROUTE_STEP)
            inside = field_route[:, 0] > _FIELD_FREE[0] + 0.3
            inside &= field_route[:, 1] < _FIELD_FREE[3] - 0.3
            if (_grid_clearance(trial, field_route[inside]) >= _FIELD_CLEARANCE - 0.03).all():
                field_canvas = trial
                break
        if field_canvas is not None:
            break
    if field_canvas is None:  # pragma: no cover - the sampling constraints make this unreachable
        raise RuntimeError(f"jackal_maze: no feasible obstacle field for seed {seed}")
    canvas = field_canvas

    corridor_route = _resample(corridor_line, _ROUTE_STEP)
    open_entry = corridor_route[-1]
    gx, gy = _OPEN_GOAL
    span = open_entry[0] - gx
    t = np.linspace(0, 1, 2001)[:, None]
    h00, h10, h01, h11 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    tangent = np.array([-span, 0.0])
    open_line = h00 * open_entry + h10 * tangent + h01 * np.array(_OPEN_GOAL) + h11 * tangent
    open_route = _resample(open_line, _ROUTE_STEP)

    # close the world: outer frame always occupied
    canvas.occ[0, :] = canvas.occ[-1, :] = OCCUPIED
    canvas.occ[:, 0] = canvas.occ[:, -1] = OCCUPIED

    pieces = [("curve", _CURVE_BOX, curve_route), ("obstacle", _FIELD_BOX, field_route),
              ("corridor", _CORRIDOR_BOX, corridor_route), ("open", _OPEN_BOX, open_route)]
    route = np.vstack([pieces[0][2]] + [p[2][1:] for p in pieces[1:]])
    # region k spans route vertices bounds[k]..bounds[k+1]; poses face along the route
    # (central difference at the shared boundary vertices, so touching regions agree exactly)
    bounds = np.cumsum([0] + [len(p[2]) - 1 for p in pieces])

    def pose_at(i):
        a, b = route[max(i - 1, 0)], route[min(i + 1, len(route) - 1)]
        return (*route[i], _heading(a, b))

    regions = [Region(name, box, pose_at(bounds[k]), pose_at(bounds[k + 1]))
               for k, (name, box, _) in enumerate(pieces)]
    meta = {
        "region_lengths": {name: _polyline_length(piece) for name, _, piece in pieces},
        "corridor_width": _CORRIDOR_WIDTH,
        "curve_width": (1.6, 2.0),
        "posts": tuple(dict(p) for p in posts),
        "post_gap": _POST_GAP,
        "seed": seed,
    }
    return WorldSpec("jackal_maze", canvas.occ, canvas.res, canvas.origin, regions[0].start,
                     regions[-1].goal, regions, route, "jackal", meta)


# --------------------------------------------------------------------------------------------
# bwi_hallway
# --------------------------------------------------------------------------------------------

_HALL_LENGTH, _HALL_WIDTH, _HALL_MARGIN = 14.0, 2.2, 0.5
_HALL_DOORS = ((2.5, 1), (5.0, -1), (7.8, 1), (10.2, -1), (12.0, 1))   # (centre x, wall side)
_HALL_DOOR_WIDTH, _HALL_DOOR_DEPTH = 1.0, 0.3


@functools.lru_cache(maxsize=1)
def _bwi_hallway_cached() -> WorldSpec:
    width = _HALL_LENGTH + 2 * _HALL_MARGIN
    height = _HALL_WIDTH + 2 * (_HALL_DOOR_DEPTH + _HALL_MARGIN)
    canvas = _Canvas(width, height)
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
    goal = (x1 - 1.0, yc, 0.0)
    route = _resample([start[:2], goal[:2]], _ROUTE_STEP)
    region = Region("hallway", (0.0, 0.0, width, height), start, goal)
    meta = {"region_lengths": {"hallway": goal[0] - start[0]}, "hallway_width": _HALL_WIDTH}
    return WorldSpec("bwi_hallway", canvas.occ, canvas.res, canvas.origin, start, goal,
                     [region], route, "bwibot", meta)


# --------------------------------------------------------------------------------------------
# BARN
# --------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=16)
def _barn_arrays(path: str):
    with np.load(path, allow_pickle=False) as d:
        return {k: np.array(d[k]) for k in d.files}


@functools.lru_cache(maxsize=32)
def _barn_world(index: int, path: str) -> WorldSpec:
    try:
        d = _barn_arrays(path)
    except (OSError, ValueError) as exc:
        raise ValueError(f"cannot read BARN data {path!r}: {exc}") from None
    o, po = d["cylinder_offsets"], d["path_offsets"]
    cyl = d["cylinder_xy"][o[index]:o[index + 1]].astype(float)
    radius = float(d["cylinder_radius"])
    start = tuple(float(v) for v in d["start_pose"])
    goal_xy = tuple(float(v) for v in d["goal_xy"])
    path_xy = d["path_xy"][po[index]:po[index + 1]].astype(float)
    # grid: the field plus room below (start) and above (goal), closed by a frame
    x0 = float(cyl[:, 0].min()) - radius - 0.5
    x1 = float(cyl[:, 0].max()) + radius + 0.5
    y0 = float(cyl[:, 1].min()) - radius - 0.5
    y1 = max(goal_xy[1] + 1.5, float(cyl[:, 1].max()) + 1.0)
    x0, y0 = math.floor(x0 / RESOLUTION) * RESOLUTION, math.floor(y0 / RESOLUTION) * RESOLUTION
    canvas = _Canvas(x1 - x0, y1 - y0, origin=(x0, y0), fill=0)
    for cx, cy in cyl:
        # occupy every cell the disc overlaps
        sl, gx, gy = canvas._window(cx - radius - RESOLUTION, cy - radius - RESOLUTION,
                                    cx + radius + RESOLUTION, cy + radius + RESOLUTION)
        half = RESOLUTION / 2
        ddx = np.maximum(np.abs(gx - cx) - half, 0.0)
        ddy = np.maximum(np.abs(gy - cy) - half, 0.0)
        canvas.occ[sl][ddx**2 + ddy**2 <= radius**2] = OCCUPIED
    canvas.occ[0, :] = canvas.occ[-1, :] = OCCUPIED
    canvas.occ[:, 0] = canvas.occ[:, -1] = OCCUPIED
    # The stored reference paths can begin with a detour away from the start; join the start
    # to the path vertex that makes the route shortest through free space (clearance ≥ 0.3 m).
    rest = np.concatenate([np.cumsum(np.hypot(*np.diff(path_xy[::-1], axis=0).T))[::-1], [0.0]])
    best, best_len = 0, np.inf
    for i in range(len(path_xy) // 2 + 1):
        length = math.hypot(*(path_xy[i] - start[:2])) + rest[i]
        if length < best_len - 1e-9:
            seg = _resample([start[:2], path_xy[i]], 0.025)
            if (_grid_clearance(canvas, seg, 0.3) >= 0.3).all():
                best, best_len = i, length
    route = _resample(np.vstack([[start[:2]], path_xy[best:], [goal_xy]]), _ROUTE_STEP)
    goal = (*goal_xy, _heading(route[-2], route[-1]))
    box = (x0, y0, x0 + canvas.w * RESOLUTION, y0 + canvas.h * RESOLUTION)
    region = Region("barn", box, start, goal)
    meta = {"barn_index": index, "cylinder_radius": radius, "cylinders": _frozen(cyl),
            "region_lengths": {"barn": _polyline_length(route)},
            # the benchmark's L (start → full stored path → goal), for T_opt = L / 2
            "benchmark_path_length": _polyline_length(np.vstack([[start[:2]], path_xy, [goal_xy]]))}
    return WorldSpec(f"barn_{index}", canvas.occ, RESOLUTION, canvas.origin, start, goal,
                     [region], route, "jackal", meta)
