"""Plane geometry and grid drawing for building worlds (numpy only): polylines, polygons,
discs and boxes, and a canvas that carves free space into an occupied grid."""

from __future__ import annotations

import math

import numpy as np

from appld.demonstration import OCCUPIED

RESOLUTION = 0.05
"""Grid resolution of the built-in worlds, metres per cell."""

ROUTE_STEP = 0.05
"""Spacing (m) of the resampled routes of the built-in worlds."""


def frozen(a, dtype=np.float64):
    a = np.array(a, dtype=dtype, copy=True, order="C")
    a.setflags(write=False)
    return a


def point_in_polygon(x, y, poly) -> np.ndarray:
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


def resample(poly, step):
    """Resample a polyline uniformly by arc length (endpoints kept, spacing ≤ step)."""
    poly = np.asarray(poly, dtype=float)
    d = np.hypot(*np.diff(poly, axis=0).T)
    keep = np.concatenate([[True], d > 1e-9])
    poly = poly[keep]
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(poly, axis=0).T))])
    n = max(1, int(math.ceil(s[-1] / step)))
    t = np.linspace(0.0, s[-1], n + 1)
    return np.column_stack([np.interp(t, s, poly[:, 0]), np.interp(t, s, poly[:, 1])])


def polyline_length(poly) -> float:
    return float(np.hypot(*np.diff(np.asarray(poly), axis=0).T).sum())


def heading(p, q) -> float:
    return math.atan2(q[1] - p[1], q[0] - p[0])


def arc_line_path(x, y, heading, commands, step=0.01):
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


def chaikin(poly, iterations):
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


class Canvas:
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
            t = (
                np.zeros_like(gx)
                if L2 == 0
                else np.clip(((gx - a[0]) * d[0] + (gy - a[1]) * d[1]) / L2, 0, 1)
            )
            dist = np.hypot(gx - a[0] - t * d[0], gy - a[1] - t * d[1])
            m = (dist <= ra + t * (rb - ra)) & (gx >= x0) & (gx <= x1) & (gy >= y0) & (gy <= y1)
            self.occ[sl][m] = 0

    def fill_shape(self, shape, inflate):
        """Occupy the cells whose centre lies within ``inflate`` of a post shape."""
        bound = shape_bound(shape) + inflate
        sl, gx, gy = self._window(
            shape["x"] - bound, shape["y"] - bound, shape["x"] + bound, shape["y"] + bound
        )
        m = shape_distance(shape, gx, gy) <= inflate
        self.occ[sl][m] = OCCUPIED


def shape_bound(s):
    return s["r"] if s["kind"] == "disc" else s["h"] * math.sqrt(2.0)


def shape_distance(s, x, y):
    """Distance from points to a post (0 inside): a disc (r) or a square (half size h, angle a)."""
    dx, dy = np.asarray(x) - s["x"], np.asarray(y) - s["y"]
    if s["kind"] == "disc":
        return np.maximum(np.hypot(dx, dy) - s["r"], 0.0)
    c, sn = math.cos(s["a"]), math.sin(s["a"])
    u = np.abs(c * dx + sn * dy) - s["h"]
    v = np.abs(-sn * dx + c * dy) - s["h"]
    return np.hypot(np.maximum(u, 0.0), np.maximum(v, 0.0))


def grid_clearance(canvas, pts, max_r=1.0):
    """Distance (m) from each point to the nearest occupied cell centre, capped at max_r."""
    out = np.empty(len(pts))
    for i, (x, y) in enumerate(pts):
        sl, gx, gy = canvas._window(x - max_r, y - max_r, x + max_r, y + max_r)
        occ = canvas.occ[sl] != 0
        out[i] = min(max_r, float(np.hypot(gx[occ] - x, gy[occ] - y).min())) if occ.any() else max_r
    return out
