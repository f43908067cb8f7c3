import math
from pathlib import Path

import numpy as np
import pytest
from scipy.ndimage import binary_dilation

from appld.demonstration import ARRAYS, SCAN_GEOMETRY, Demonstration, StaticMap
from appld.io.map_server import load_map_server, save_map_server
from appld.native.occupancy import OccupancyOptions, occupancy_grid, occupancy_map
from appld.paper import plots


def _world_at(grid, world_map):
    """The world map's occupancy (True = occupied) at every grid cell's centre."""
    h, w = grid.occupancy.shape
    rows, cols = np.mgrid[0:h, 0:w]
    x = grid.origin[0] + (cols + 0.5) * grid.resolution
    y = grid.origin[1] + (rows + 0.5) * grid.resolution
    c = np.floor((x - world_map.map_origin[0]) / world_map.map_resolution).astype(int)
    r = np.floor((y - world_map.map_origin[1]) / world_map.map_resolution).astype(int)
    inside = (c >= 0) & (r >= 0) & (c < world_map.occupancy.shape[1]) & (r < world_map.occupancy.shape[0])
    occupied = np.zeros((h, w), bool)
    occupied[inside] = world_map.occupancy[r[inside], c[inside]] >= 65
    return occupied


@pytest.fixture(scope="module")
def scans_only(curve_demo):
    """The curve demonstration without its static map, and the world map it came from."""
    fields = {name: getattr(curve_demo, name) for name in ARRAYS + SCAN_GEOMETRY}
    return Demonstration(**fields), curve_demo.static_map


def test_defaults_are_the_standard_ones():
    o = OccupancyOptions()
    assert o.resolution == 0.05 and o.margin == 6.0
    assert o.l_occ == pytest.approx(math.log(0.7 / 0.3), abs=1e-15)
    assert o.l_free == pytest.approx(math.log(0.4 / 0.6), abs=1e-15)
    assert (o.l_min, o.l_max, o.occupied_thresh, o.free_thresh) == (-2.0, 3.5, 0.65, 0.196)


def test_grid_of_a_simulated_demonstration_agrees_with_the_world(scans_only):
    demo, world = scans_only
    grid = occupancy_grid(demo)
    # The grid covers every pose and the goal plus the 6 m margin.
    lo = np.minimum(demo.poses[:, :2].min(axis=0), demo.goal[:2]) - 6.0
    hi = np.maximum(demo.poses[:, :2].max(axis=0), demo.goal[:2]) + 6.0
    np.testing.assert_allclose(grid.origin, lo)
    assert grid.occupancy.shape == tuple(np.ceil((hi - lo)[::-1] / 0.05).astype(int))
    assert grid.log_odds.dtype == np.float32 and grid.occupancy.dtype == np.uint8
    assert set(np.unique(grid.occupancy)) <= {0, 100, 255}
    assert grid.log_odds.min() >= -2.0 and grid.log_odds.max() <= 3.5
    np.testing.assert_array_equal(grid.occupancy == 100, grid.log_odds > math.log(0.65 / 0.35))

    truth = _world_at(grid, world)
    occupied, free = grid.occupancy == 100, grid.occupancy == 0
    exact = (occupied & truth).sum() / occupied.sum()
    near = (occupied & binary_dilation(truth, np.ones((3, 3), bool))).sum() / occupied.sum()
    free_ok = (free & ~truth).sum() / free.sum()
    print(
        f"occupied {occupied.sum()} cells: {exact:.1%} on a world obstacle, {near:.1%} within one cell; "
        f"free {free.sum()} cells: {free_ok:.3%} free in the world"
    )
    # A wall's surface is a cell boundary, and the LiDAR's 1 cm noise puts about half the
    # hits in the free cell just in front of it: occupied cells are the wall's or its
    # neighbours'.
    assert near >= 0.95 and exact >= 0.4
    assert free_ok >= 0.95
    assert occupied.sum() > 1000 and free.sum() > 5 * occupied.sum()
    # Every pose the robot drove through is observed free.
    cells = np.floor((demo.poses[:, :2] - grid.origin) / grid.resolution).astype(int)
    assert (grid.occupancy[cells[:, 1], cells[:, 0]] == 0).mean() > 0.95


def test_map_ignores_the_static_map(curve_demo, scans_only):
    a = occupancy_map(curve_demo)
    b = occupancy_map(scans_only[0])
    np.testing.assert_array_equal(a.occupancy, b.occupancy)
    np.testing.assert_array_equal(a.map_origin, b.map_origin)


def test_options_change_the_grid(scans_only):
    demo = scans_only[0]
    coarse = occupancy_grid(demo, resolution=0.1)
    fine = occupancy_grid(demo)
    assert coarse.resolution == 0.1
    assert abs(coarse.occupancy.shape[0] * 2 - fine.occupancy.shape[0]) <= 1
    # A stricter occupied threshold (two hits needed) can only drop occupied cells.
    strict = occupancy_grid(demo, occupied_thresh=0.8)
    assert (strict.occupancy == 100).sum() < (fine.occupancy == 100).sum()
    assert not ((strict.occupancy == 100) & (fine.occupancy != 100)).any()


def test_bad_options_name_the_setting(scans_only):
    demo = scans_only[0]
    with pytest.raises(ValueError, match="resolution"):
        occupancy_map(demo, resolution=0.0)
    with pytest.raises(ValueError, match="resolution"):
        occupancy_map(demo, resolution=-0.05)
    with pytest.raises(ValueError, match="margin"):
        occupancy_map(demo, margin=0.0)
    with pytest.raises(ValueError, match="free_thresh"):
        occupancy_map(demo, free_thresh=0.9)
    with pytest.raises(ValueError, match="too large"):
        occupancy_map(demo, resolution=1e-4)
    with pytest.raises(TypeError):
        occupancy_map(demo, resolutoin=0.1)


def test_map_server_round_trip(scans_only, tmp_path):
    m = occupancy_map(scans_only[0])
    pgm, yaml_path = save_map_server(m, tmp_path / "maps" / "curve")
    assert pgm.endswith("curve.pgm") and yaml_path.endswith("curve.yaml")
    back = load_map_server(yaml_path)
    np.testing.assert_array_equal(back.occupancy, m.occupancy)
    assert back.map_resolution == m.map_resolution
    np.testing.assert_array_equal(back.map_origin, m.map_origin)


def test_map_server_files_by_hand(tmp_path):
    # Rows are y: row 0 is the bottom of the map, and the image's last row.
    grid = np.array([[0, 100, 255], [255, 0, 100]], np.uint8)
    m = StaticMap(occupancy=grid, map_resolution=0.5, map_origin=(-1.0, 2.25))
    pgm, yaml_path = save_map_server(m, tmp_path / "m")
    data = Path(pgm).read_bytes()
    assert data.startswith(b"P5\n") and b"\n3 2\n255\n" in data
    assert data[-6:] == bytes([205, 254, 0, 254, 0, 205])
    text = Path(yaml_path).read_text()
    for line in (
        "image: m.pgm",
        "resolution: 0.5",
        "negate: 0",
        "occupied_thresh: 0.65",
        "free_thresh: 0.196",
    ):
        assert line in text
    assert "- -1.0\n- 2.25\n- 0.0" in text
    # map_saver's thresholds: 25 % and below free, 65 % and above occupied.
    graded = StaticMap(
        occupancy=np.array([[25, 26, 64, 65]], np.uint8), map_resolution=0.5, map_origin=(0, 0)
    )
    back = load_map_server(save_map_server(graded, tmp_path / "g")[1])
    np.testing.assert_array_equal(back.occupancy, [[0, 255, 255, 100]])


def test_map_server_reader_rejects_what_it_cannot_read(tmp_path):
    m = StaticMap(occupancy=np.zeros((2, 2), np.uint8), map_resolution=0.5, map_origin=(0, 0))
    _, yaml_path = save_map_server(m, tmp_path / "m")
    text = Path(yaml_path).read_text()
    (tmp_path / "rot.yaml").write_text(text.replace("- 0.0", "- 0.5"))
    with pytest.raises(ValueError, match="rotated"):
        load_map_server(tmp_path / "rot.yaml")
    (tmp_path / "raw.yaml").write_text(text + "mode: raw\n")
    with pytest.raises(ValueError, match="trinary"):
        load_map_server(tmp_path / "raw.yaml")
    (tmp_path / "m.pgm").write_bytes(b"P2\n2 2\n255\n0 0 0 0\n")
    with pytest.raises(ValueError, match="P5"):
        load_map_server(yaml_path)


def test_plot_occupancy(scans_only, tmp_path):
    demo = scans_only[0]
    grid = occupancy_grid(demo)
    out = plots.plot_occupancy(grid, tmp_path / "fig" / "map.png", poses=demo.poses, title="curve")
    data = Path(out).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10 * 1024
    assert plots.plot_occupancy(grid.to_static_map(), tmp_path / "plain.png").endswith("plain.png")
    with pytest.raises(ValueError, match="poses"):
        plots.plot_occupancy(grid, tmp_path / "bad.png", poses=np.zeros(3))
