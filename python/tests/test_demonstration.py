import numpy as np
import pytest

from appld.demonstration import ARRAYS, SCAN_GEOMETRY, Demonstration, StaticMap


def make_fields(n=20, m=50, k=30, beams=8):
    rng = np.random.default_rng(0)
    grid = np.zeros((4, 5), dtype=np.uint8)
    grid[1, 2] = 100
    grid[3, 4] = 255
    return dict(
        scan_times=100.0 + 0.1 * np.arange(n),
        ranges=rng.uniform(0.2, 5.0, (n, beams)),
        angle_min=-1.0,
        angle_increment=2.0 / (beams - 1),
        range_min=0.1,
        range_max=10.0,
        odom_times=100.0 + 0.04 * np.arange(m),
        poses=rng.normal(size=(m, 3)),
        velocities=rng.normal(size=(m, 2)),
        cmd_times=100.05 + 0.066 * np.arange(k),
        commands=rng.normal(size=(k, 2)),
        goal=[3.0, 4.0, 0.5],
        static_map=StaticMap(occupancy=grid, map_resolution=0.05, map_origin=[-1.0, -2.0]),
        region_labels=np.arange(n) // 10,
        region_names=["open", "corridor"],
    )


def assert_same(a, b):
    for name in (*ARRAYS, "region_labels"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for name in (*SCAN_GEOMETRY, "region_names"):
        assert getattr(a, name) == getattr(b, name), name
    if a.static_map is None:
        assert b.static_map is None
    else:
        np.testing.assert_array_equal(a.static_map.occupancy, b.static_map.occupancy)
        assert a.static_map.map_resolution == b.static_map.map_resolution
        np.testing.assert_array_equal(a.static_map.map_origin, b.static_map.map_origin)


def test_arrays_are_contiguous_float64_and_frozen():
    demo = Demonstration(**make_fields())
    for name in ARRAYS:
        array = getattr(demo, name)
        assert array.dtype == np.float64 and array.flags.c_contiguous, name
        with pytest.raises(ValueError):
            array[0] = 1.0
    assert demo.static_map.occupancy.dtype == np.uint8


def test_constructor_does_not_alias_caller_arrays():
    fields = make_fields()
    demo = Demonstration(**fields)
    fields["poses"][0, 0] = 1e9
    assert demo.poses[0, 0] != 1e9


def test_duration_spans_all_streams():
    demo = Demonstration(**make_fields(n=20, m=50, k=30))
    assert demo.duration == pytest.approx((100.05 + 0.066 * 29) - 100.0)


def test_repr_summarises():
    text = repr(Demonstration(**make_fields()))
    assert "20 scans × 8 beams @ 10.0 Hz" in text and "50 odom @ 25.0 Hz" in text


def test_save_load_round_trip(tmp_path):
    demo = Demonstration(**make_fields())
    path = tmp_path / "demo.bin"  # no .npz suffix: saved exactly where asked
    demo.save(path)
    assert_same(demo, Demonstration.load(path))


def test_round_trip_without_optional_fields(tmp_path):
    fields = make_fields()
    for name in ("static_map", "region_labels", "region_names"):
        del fields[name]
    demo = Demonstration(**fields)
    demo.save(tmp_path / "d.npz")
    loaded = Demonstration.load(tmp_path / "d.npz")
    assert_same(demo, loaded)
    assert loaded.static_map is None and loaded.region_labels is None


def test_nan_ranges_become_inf_and_inf_is_allowed():
    fields = make_fields()
    fields["ranges"][2, 3] = np.nan
    fields["ranges"][4, 1] = np.inf
    demo = Demonstration(**fields)
    assert demo.ranges[2, 3] == np.inf and demo.ranges[4, 1] == np.inf
    assert np.isfinite(demo.ranges).sum() == demo.ranges.size - 2


def test_ros_unknown_minus_one_is_stored_as_255():
    grid = np.array([[0, -1], [100, 50]], dtype=np.int8)
    m = StaticMap(occupancy=grid, map_resolution=0.1, map_origin=(0, 0))
    np.testing.assert_array_equal(m.occupancy, [[0, 255], [100, 50]])


def test_slice_content():
    demo = Demonstration(**make_fields())
    part = demo.slice(100.5, 101.0)
    np.testing.assert_allclose(part.scan_times, 100.0 + 0.1 * np.arange(5, 10))
    np.testing.assert_array_equal(part.ranges, demo.ranges[5:10])
    np.testing.assert_array_equal(part.region_labels, demo.region_labels[5:10])
    keep = (demo.odom_times >= 100.5) & (demo.odom_times < 101.0)
    np.testing.assert_array_equal(part.poses, demo.poses[keep])
    assert part.odom_times[0] >= 100.5 and part.odom_times[-1] < 101.0
    assert part.cmd_times[0] >= 100.5 and part.cmd_times[-1] < 101.0
    np.testing.assert_array_equal(part.goal, demo.goal)
    assert part.static_map is demo.static_map


def test_empty_slice_names_stream():
    demo = Demonstration(**make_fields())
    with pytest.raises(ValueError, match="scan"):
        demo.slice(200.0, 201.0)
    # cmd starts at 100.05, scans and odom at 100.0.
    with pytest.raises(ValueError, match="cmd"):
        demo.slice(100.0, 100.03)
    with pytest.raises(ValueError, match="t0 < t1"):
        demo.slice(101.0, 100.0)


def bad(field, value):
    fields = make_fields()
    fields[field] = value
    return fields


@pytest.mark.parametrize(
    "fields, message",
    [
        (bad("scan_times", 100.0 + 0.1 * np.r_[0, 1, 1, *range(3, 20)]), "scan_times.*strictly increasing"),
        (bad("odom_times", 100.0 - 0.04 * np.arange(50)), "odom_times.*strictly increasing"),
        (bad("cmd_times", np.r_[np.nan, 100.1 + 0.066 * np.arange(29)]), "cmd_times.*finite"),
        (bad("poses", np.r_[np.zeros((49, 3)), [[0, np.nan, 0]]]), "poses.*finite"),
        (bad("velocities", np.full((50, 2), np.inf)), "velocities.*finite"),
        (bad("commands", np.zeros((29, 2))), "commands has 29 rows.*cmd_times has 30"),
        (bad("poses", np.zeros((50, 2))), "poses must be N × 3"),
        (bad("ranges", np.ones((19, 8))), "ranges has 19 scans"),
        (bad("ranges", np.ones(20)), "ranges must be a 2-D"),
        (bad("ranges", -np.ones((20, 8))), "ranges must be non-negative"),
        (bad("angle_increment", 1.0), "more than a full revolution"),
        (bad("angle_increment", 0.0), "angle_increment must be non-zero"),
        (bad("range_max", 0.05), "range_max"),
        (bad("goal", [1.0, np.nan, 0.0]), "goal must be finite"),
        (bad("goal", [1.0, 2.0]), "goal must be"),
        (bad("scan_times", []), "scan_times is empty"),
        (bad("region_labels", np.arange(19)), "region_labels"),
        (bad("region_names", ["open"]), "region_names has only 1"),
    ],
)
def test_bad_input_is_a_value_error_naming_the_field(fields, message):
    with pytest.raises(ValueError, match=message):
        Demonstration(**fields)


def test_bad_map_values():
    with pytest.raises(ValueError, match="occupancy values"):
        StaticMap(occupancy=np.array([[0, 101]]), map_resolution=0.1, map_origin=(0, 0))
    with pytest.raises(ValueError, match="map_resolution"):
        StaticMap(occupancy=np.zeros((2, 2), int), map_resolution=0.0, map_origin=(0, 0))


def test_truncated_file(tmp_path):
    path = tmp_path / "demo.npz"
    Demonstration(**make_fields()).save(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="corrupt or truncated"):
        Demonstration.load(path)


def test_garbage_and_missing_files(tmp_path):
    (tmp_path / "junk.npz").write_bytes(b"not a zip at all")
    with pytest.raises(ValueError, match=r"junk\.npz"):
        Demonstration.load(tmp_path / "junk.npz")
    with pytest.raises(ValueError, match="does not exist"):
        Demonstration.load(tmp_path / "absent.npz")


def test_missing_field(tmp_path):
    path = tmp_path / "demo.npz"
    Demonstration(**make_fields()).save(path)
    with np.load(path) as npz:
        fields = {k: npz[k] for k in npz.files if k != "commands"}
    np.savez(path, **fields)
    with pytest.raises(ValueError, match="lacks field 'commands'"):
        Demonstration.load(path)


def test_pickled_content_is_refused(tmp_path):
    path = tmp_path / "demo.npz"
    Demonstration(**make_fields()).save(path)
    with np.load(path) as npz:
        fields = {k: npz[k] for k in npz.files}
    fields["goal"] = np.array([object()], dtype=object)
    np.savez(path, **fields)
    with pytest.raises(ValueError):
        Demonstration.load(path)
