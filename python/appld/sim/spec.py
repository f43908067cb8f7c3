"""What a simulated world is: an occupancy grid with a start, a goal, named regions and a
route (:class:`WorldSpec`, :class:`Region`), and the footprints of the built-in robots.

Every world is deterministic from ``(name, seed)`` and built with numpy only.  The grid is the
one the C++ simulator and ray caster consume: ``occupancy`` is uint8 H × W, row index = y,
column index = x, 0 free and :data:`OCCUPIED` (100, non-zero) occupied; ``resolution`` is
metres per cell and ``origin`` is the world (x, y) of the lower-left (outer) corner of cell
(0, 0), so cell (r, c) covers ``[ox + c·res, ox + (c+1)·res) × [oy + r·res, oy + (r+1)·res)``.

Regions are listed in traversal order and touch end to end; region k's ``start`` and ``goal``
lie on the route at its entry and exit, facing along the route.  :meth:`WorldSpec.region_at`
resolves points on a shared boundary to the *later* region, so a region's start point belongs
to that region.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from appld.demonstration import OCCUPIED
from appld.sim.geometry import RESOLUTION, frozen, point_in_polygon

__all__ = ["BWIBOT_RADIUS", "JACKAL_HALF_EXTENTS", "OCCUPIED", "RESOLUTION", "Region", "WorldSpec"]

JACKAL_HALF_EXTENTS = (0.31, 0.265)
"""Half length and half width (m) of the padded Jackal footprint (±0.21 × ±0.165 plus 0.1)."""

BWIBOT_RADIUS = 0.3
"""Radius (m) of the circular BWIBot footprint."""


def _turned(pose) -> tuple:
    x, y, yaw = pose
    return (x, y, math.atan2(-math.sin(yaw), -math.cos(yaw)))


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
            poly = frozen(self.polygon)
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
            inside &= point_in_polygon(x, y, self.polygon)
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
        object.__setattr__(self, "occupancy", frozen(occ, np.uint8))
        object.__setattr__(self, "resolution", float(self.resolution))
        object.__setattr__(self, "origin", (float(self.origin[0]), float(self.origin[1])))
        object.__setattr__(self, "start", _pose(self.start))
        object.__setattr__(self, "goal", _pose(self.goal))
        object.__setattr__(self, "regions", tuple(self.regions))
        route = frozen(self.route)
        if route.ndim != 2 or route.shape[1] != 2 or len(route) < 2:
            raise ValueError("route must be N × 2 with N ≥ 2")
        object.__setattr__(self, "route", route)
        if self.robot not in ("jackal", "bwibot"):
            raise ValueError(f"robot must be 'jackal' or 'bwibot', got {self.robot!r}")

    def reversed(self) -> WorldSpec:
        """The same world driven the other way: the route, the regions' order and every
        start and goal swapped, each heading turned by π (a second demonstration that
        meets the same contexts in the opposite order)."""
        from dataclasses import replace

        regions = tuple(
            replace(r, start=_turned(r.goal), goal=_turned(r.start)) for r in reversed(self.regions)
        )
        return replace(
            self,
            name=f"{self.name}_reversed",
            start=_turned(self.goal),
            goal=_turned(self.start),
            regions=regions,
            route=np.asarray(self.route)[::-1].copy(),
        )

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
        from appld.demonstration import StaticMap

        return StaticMap(self.occupancy, self.resolution, np.array(self.origin))
