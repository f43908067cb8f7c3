"""Tests for appld.sim: built-in simulated worlds."""

import math
import os

import numpy as np
import pytest
from scipy.ndimage import distance_transform_edt

from appld.sim import JACKAL_HALF_EXTENTS, WORLD_NAMES, Region, WorldSpec, make_world
from appld.sim.jackal_maze import jackal_maze

BARN_PATH = "/work/shared/data/barn/barn.npz"


def clearance_map(w):
    """Distance (m) from every cell centre to the nearest occupied cell centre."""
    return distance_transform_edt(w.occupancy == 0) * w.resolution


def clearance_at(w, pts):
    d = clearance_map(w)
    r, c = w.world_to_cell(pts[:, 0], pts[:, 1])
    return d[r, c]


def footprint_cells_free(w, x, y, yaw, hl=JACKAL_HALF_EXTENTS[0], hw=JACKAL_HALF_EXTENTS[1]):
    """Independent check: every cell overlapped by the rotated rectangle is free.

    A cell overlaps the rectangle iff the (convex) cell square and the rectangle intersect;
    test it with the separating-axis theorem on all cells of the bounding window."""
    res = w.resolution
    corners = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]])
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    corners = corners @ R.T + [x, y]
    r0, c0 = w.world_to_cell(corners[:, 0].min(), corners[:, 1].min())
    r1, c1 = w.world_to_cell(corners[:, 0].max(), corners[:, 1].max())
    rows, cols = np.meshgrid(np.arange(r0, r1 + 1), np.arange(c0, c1 + 1), indexing="ij")
    cx = w.origin[0] + (cols + 0.5) * res
    cy = w.origin[1] + (rows + 0.5) * res
    overlap = np.ones(rows.shape, dtype=bool)
    # axes of the cells (world x, y) and of the rectangle (u, v)
    for ax in (np.array([1.0, 0.0]), np.array([0.0, 1.0]), R[:, 0], R[:, 1]):
        proj = corners @ ax
        cell_c = cx * ax[0] + cy * ax[1]
        cell_h = 0.5 * res * (abs(ax[0]) + abs(ax[1]))
        overlap &= (cell_c + cell_h > proj.min() + 1e-12) & (cell_c - cell_h < proj.max() - 1e-12)
    h, wd = w.occupancy.shape
    rr, cc = rows[overlap], cols[overlap]
    if ((rr < 0) | (rr >= h) | (cc < 0) | (cc >= wd)).any():
        return False
    return not w.occupancy[rr, cc].any()


@pytest.fixture(scope="module")
def maze():
    return make_world("jackal_maze", seed=0)


@pytest.fixture(scope="module")
def hallway():
    return make_world("bwi_hallway")


def test_world_names_and_types(maze, hallway):
    assert set(WORLD_NAMES) == {"jackal_maze", "bwi_hallway"}
    for w, robot in ((maze, "jackal"), (hallway, "bwibot")):
        assert isinstance(w, WorldSpec)
        assert w.robot == robot
        assert w.occupancy.dtype == np.uint8 and w.occupancy.ndim == 2
        assert w.resolution == pytest.approx(0.05)
        assert not w.occupancy.flags.writeable and not w.route.flags.writeable
        assert all(isinstance(r, Region) for r in w.regions)
        assert w.start == w.regions[0].start and w.goal == w.regions[-1].goal
    with pytest.raises(AttributeError):
        maze.name = "other"


def test_unknown_world_is_value_error():
    with pytest.raises(ValueError, match=r"jackal_maze.*bwi_hallway"):
        make_world("no_such_world")
    with pytest.raises(ValueError):
        make_world("barn_300", barn_path=BARN_PATH)


def test_determinism():
    a = jackal_maze.__wrapped__(3)  # bypass the cache: built twice from scratch
    b = jackal_maze.__wrapped__(3)
    assert np.array_equal(a.occupancy, b.occupancy)
    assert np.array_equal(a.route, b.route)
    assert a.regions[1].start == b.regions[1].start and a.regions[1].goal == b.regions[1].goal
    c = jackal_maze.__wrapped__(4)
    assert not np.array_equal(a.occupancy, c.occupancy)
    # only the obstacle field differs
    diff_r, diff_c = np.nonzero(a.occupancy != c.occupancy)
    x = c.origin[0] + (diff_c + 0.5) * c.resolution
    y = c.origin[1] + (diff_r + 0.5) * c.resolution
    assert (c.region_at(x, y) == 1).all()
    assert make_world("jackal_maze", 3) is make_world("jackal_maze", 3)


def test_maze_layout_and_size(maze):
    assert [r.name for r in maze.regions] == ["curve", "obstacle", "corridor", "open"]
    h, w = maze.shape
    assert h <= 1500 and w <= 1500
    assert 40.0 <= maze.route_length <= 55.0
    # closed by outer walls
    occ = maze.occupancy
    assert occ[0].all() and occ[-1].all() and occ[:, 0].all() and occ[:, -1].all()
    # a human-like demo (open/curve ~1.6 m/s, obstacles ~0.8, corridor ~0.4) takes about a minute
    speeds = {"curve": 1.6, "obstacle": 0.8, "corridor": 0.4, "open": 1.8}
    t = sum(maze.meta["region_lengths"][k] / v for k, v in speeds.items())
    assert 40.0 <= t <= 75.0


@pytest.mark.parametrize("seed", [0, 1, 2, 7, 11])
def test_region_starts_and_goals_are_free(seed):
    w = make_world("jackal_maze", seed)
    for reg in w.regions:
        for pose in (reg.start, reg.goal):
            assert footprint_cells_free(w, *pose), (seed, reg.name, pose)
            assert w.footprint_free(*pose)


@pytest.mark.parametrize("seed", [0, 1, 2, 7, 11])
def test_route_clearance(seed):
    w = make_world("jackal_maze", seed)
    d = clearance_at(w, w.route)
    labels = w.region_at(w.route[:, 0], w.route[:, 1])
    corridor = labels == 2
    assert d.min() >= 0.30
    assert d[~corridor].min() >= 0.40
    # the route is densely sampled and continuous
    assert np.hypot(*np.diff(w.route, axis=0).T).max() <= 0.051


@pytest.mark.parametrize("seed", [0, 1, 2, 7, 11])
def test_padded_footprint_fits_along_route(seed):
    w = make_world("jackal_maze", seed)
    route = w.route
    heading = np.arctan2(*np.gradient(route, axis=0)[:, ::-1].T)
    for i in range(0, len(route), 4):
        assert footprint_cells_free(w, route[i, 0], route[i, 1], heading[i]), (seed, route[i])


def test_obstacle_field_passages(maze):
    posts = maze.meta["posts"]
    assert len(posts) >= 8
    bound = [p["r"] if p["kind"] == "disc" else p["h"] * math.sqrt(2) for p in posts]
    for i in range(len(posts)):
        for j in range(i):
            gap = (
                math.hypot(posts[i]["x"] - posts[j]["x"], posts[i]["y"] - posts[j]["y"]) - bound[i] - bound[j]
            )
            assert gap >= 1.0 - 1e-9
    # the field really is cluttered: the route passes close to posts somewhere
    d = clearance_at(maze, maze.route)
    labels = maze.region_at(maze.route[:, 0], maze.route[:, 1])
    field = labels == 1
    assert d[field].min() < 0.8


def test_corridor_is_narrow_and_open_space_is_open(maze):
    d = clearance_at(maze, maze.route)
    labels = maze.region_at(maze.route[:, 0], maze.route[:, 1])
    corridor = d[labels == 2]
    # free width ≈ 2 × clearance at the centre line (minus nothing: the walls are cell centres)
    assert 2 * np.median(corridor) < 1.1
    assert 2 * corridor.max() < 1.15  # nowhere wide, even at the mouths
    assert np.mean(2 * corridor < 1.1) > 0.95
    open_ = d[labels == 3]
    assert np.mean(open_ > 1.5) > 0.6
    curve = d[labels == 0]
    assert curve.min() >= 0.75 and curve.max() <= 1.05  # 1.6–2.0 m wide pathway


def test_regions_in_traversal_order(maze):
    labels = maze.region_at(maze.route[:, 0], maze.route[:, 1])
    assert labels.min() >= 0
    assert (np.diff(labels) >= 0).all()
    assert list(np.unique(labels)) == [0, 1, 2, 3]
    s = maze.route_arclength
    for k, reg in enumerate(maze.regions):
        assert maze.region_at(*reg.start[:2]) == k
        # start and goal lie on the route, facing along it
        for pose in (reg.start, reg.goal):
            i = int(np.argmin(np.hypot(*(maze.route - pose[:2]).T)))
            assert np.hypot(*(maze.route[i] - pose[:2])) < 1e-6
            j = min(i + 1, len(maze.route) - 1)
            i0 = j - 1
            tangent = math.atan2(*(maze.route[j] - maze.route[i0])[::-1])
            assert abs(math.remainder(pose[2] - tangent, 2 * math.pi)) < 0.2
        if k + 1 < len(maze.regions):
            assert reg.goal == maze.regions[k + 1].start  # regions touch end to end
    starts = [float(s[np.argmin(np.hypot(*(maze.route - r.start[:2]).T))]) for r in maze.regions]
    assert starts == sorted(starts) and starts[0] == 0.0
    assert np.hypot(*(maze.route[-1] - np.array(maze.goal[:2]))) < 1e-9


def test_region_at_vectorised(maze):
    x = np.array([[1.0, 20.0], [18.0, 5.0]])
    y = np.array([[2.0, 5.0], [11.0, 10.0]])
    assert maze.region_at(x, y).tolist() == [[0, 1], [2, 3]]
    assert maze.region_at(-5.0, -5.0) == -1


def test_region_polygon_membership():
    tri = Region("tri", (0, 0, 2, 2), (0.5, 0.2, 0), (1, 1, 0), polygon=[[0, 0], [2, 0], [0, 2]])
    assert tri.contains([0.5, 1.5], [0.5, 1.5]).tolist() == [True, False]


def test_hallway(hallway):
    assert len(hallway.regions) == 1
    route = hallway.route
    # straight: every point on the line through start and goal
    assert np.ptp(route[:, 1]) < 1e-9
    assert 12.0 <= hallway.size[0] <= 16.0
    assert 11.0 <= hallway.route_length <= 15.0
    d = clearance_at(hallway, route)
    assert 2.0 <= 2 * d.min() <= 2.6  # 2.0–2.5 m wide
    assert (d >= 0.3 + 0.5).all()
    assert hallway.footprint_free(*hallway.start) and hallway.footprint_free(*hallway.goal)
    assert hallway.region_at(route[:, 0], route[:, 1]).tolist() == [0] * len(route)
    # door recesses: the wall is not flat
    wall_rows = np.nonzero(hallway.occupancy.any(axis=1) & ~hallway.occupancy.all(axis=1))[0]
    assert len(np.unique(hallway.occupancy[wall_rows].sum(axis=1))) > 2


@pytest.mark.skipif(not os.path.exists(BARN_PATH), reason="BARN data not available")
def test_barn_world(monkeypatch):
    with pytest.raises(ValueError, match="APPLD_BARN"):
        monkeypatch.delenv("APPLD_BARN", raising=False)
        make_world("barn_5")
    monkeypatch.setenv("APPLD_BARN", BARN_PATH)
    w = make_world("barn_5")
    assert w.robot == "jackal" and len(w.regions) == 1
    assert w.start == pytest.approx((-2.25, 3.0, 1.57))
    assert w.goal[:2] == pytest.approx((-2.25, 13.0))
    assert w.footprint_free(*w.start)
    # every cylinder centre is occupied
    cyl = w.meta["cylinders"]
    assert w.occupied_at(cyl[:, 0], cyl[:, 1]).all()
    assert clearance_at(w, w.route).min() > 0.1


def test_disc_covers_the_cells_whose_centres_are_inside_it():
    from appld.sim.geometry import Canvas

    canvas = Canvas(1.0, 1.0, fill=0)
    # centred on a cell centre: the 3 x 3 block (the diagonal centres lie 0.0707 m away)
    canvas.fill_shape({"kind": "disc", "x": 0.525, "y": 0.525, "r": 0.075}, inflate=0.0)
    rows, cols = np.nonzero(canvas.occ)
    assert sorted(zip(rows.tolist(), cols.tolist())) == [(r, c) for r in (9, 10, 11) for c in (9, 10, 11)]
    # off the lattice: exactly the cells with a centre within 0.075 m, worked by hand
    canvas = Canvas(1.0, 1.0, fill=0)
    canvas.fill_shape({"kind": "disc", "x": 0.5, "y": 0.5, "r": 0.075}, inflate=0.0)
    rows, cols = np.nonzero(canvas.occ)
    assert sorted(zip(rows.tolist(), cols.tolist())) == [(9, 9), (9, 10), (10, 9), (10, 10)]


@pytest.mark.skipif(not os.path.exists(BARN_PATH), reason="BARN data not available")
def test_barn_cylinders_rasterised_by_true_geometry():
    w = make_world("barn_0", barn_path=BARN_PATH)
    cyl, r = w.meta["cylinders"], w.meta["cylinder_radius"]
    h, wd = w.occupancy.shape
    xs = w.origin[0] + (np.arange(wd) + 0.5) * w.resolution
    ys = w.origin[1] + (np.arange(h) + 0.5) * w.resolution
    expected = np.zeros((h, wd), dtype=bool)
    for cx, cy in cyl:
        expected |= np.hypot(xs[None, :] - cx, ys[:, None] - cy) <= r
    inner = (slice(1, -1), slice(1, -1))  # the closing frame aside
    assert ((w.occupancy != 0)[inner] == expected[inner]).all()
    # BARN's cylinders sit on cell centres of a 0.15 m lattice: each covers its own 3 x 3
    # block (the touching rule gave each a 5 x 5 block less its corners, overlapping)
    assert (w.occupancy != 0)[inner].sum() == 9 * len(cyl)
