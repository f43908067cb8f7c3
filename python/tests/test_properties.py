"""Properties that hold for any input hypothesis draws: the BC loss of a valid
demonstration is a finite number >= 0, a slice saved and loaded is the same slice, a
mutated model file is either a model or the project's ValueError, and arrays of any
shape and value into the C ABI's entry points come back as a result or a ValueError.

Derandomised (the same examples on every run) and bounded to well under a minute."""

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import appld
from appld import Demonstration
from appld.learn.classifier import ContextClassifier
from appld.learn.features import FeatureSpec
from appld.model import Context, Model, load_model
from appld.native.planning import LaserScan, LidarConfig, LocalPlanner, World, planner_spec

SETTINGS = settings(
    max_examples=100,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
# Every float, special values included: what outside data can hold.
anything = st.floats(allow_nan=True, allow_infinity=True)


def _stamps(draw, n, start):
    steps = draw(hnp.arrays(np.float64, n, elements=st.floats(0.01, 0.3)))
    return start + np.cumsum(steps)


@st.composite
def demonstrations(draw, clockwise=True):
    """A valid demonstration of up to ~3 s: any beam count and geometry within one
    revolution (counter-clockwise, or either way when `clockwise`), ranges anywhere in
    [0, 40] m or no return, poses and commands anywhere."""
    start = draw(st.floats(-1e3, 1e3))
    n_scans, n_odom, n_cmds = (draw(st.integers(1, 10)) for _ in range(3))
    beams = draw(st.integers(1, 60))
    increment = draw(st.floats(1e-3, 2 * math.pi / max(beams - 1, 1))) * (
        draw(st.sampled_from([1, -1])) if clockwise else 1
    )
    ranges = draw(
        hnp.arrays(np.float64, (n_scans, beams), elements=st.one_of(st.floats(0.0, 40.0), st.just(np.inf)))
    )
    range_min = draw(st.floats(0.0, 1.0))
    return Demonstration(
        scan_times=_stamps(draw, n_scans, start),
        ranges=ranges,
        angle_min=draw(st.floats(-math.pi, math.pi)),
        angle_increment=increment,
        range_min=range_min,
        range_max=range_min + draw(st.floats(0.5, 40.0)),
        odom_times=_stamps(draw, n_odom, start),
        poses=draw(hnp.arrays(np.float64, (n_odom, 3), elements=st.floats(-20, 20))),
        velocities=draw(hnp.arrays(np.float64, (n_odom, 2), elements=st.floats(-2, 2))),
        cmd_times=_stamps(draw, n_cmds, start),
        commands=draw(hnp.arrays(np.float64, (n_cmds, 2), elements=st.floats(-2, 2))),
        goal=draw(hnp.arrays(np.float64, 3, elements=st.floats(-30, 30))),
        meta={"drawn": True},
    )


def _params(draw, kind):
    """A θ within the planner's bounds."""
    out = {}
    for p in planner_spec(kind):
        if p.integer:
            out[p.name] = draw(st.integers(int(p.lower), int(p.upper)))
        else:
            out[p.name] = draw(st.floats(p.lower, p.upper))
    return out


# Clockwise scans (a negative increment) are valid demonstrations the replay refuses by
# name (test_a_clockwise_scan_is_refused_by_the_replay_by_name); the property covers the rest.
@SETTINGS
@given(demo=demonstrations(clockwise=False), kind=st.sampled_from(["dwa", "eband"]), data=st.data())
def test_bc_loss_of_a_valid_demonstration_is_finite_and_not_negative(demo, kind, data):
    try:
        loss = appld.bc_loss(demo, kind, _params(data.draw, kind))
    except ValueError as e:
        # The one refusal a valid demonstration may meet: a goal the recorded scans wall off
        # from every pose (the global planner's "no path"), named as such.
        assert "path" in str(e) or "goal" in str(e), e
        event("no path to the goal")
        return
    assert math.isfinite(loss) and loss >= 0.0


def test_a_clockwise_scan_is_refused_by_the_replay_by_name(curve_demo):
    flipped = curve_demo.slice(curve_demo.scan_times[0], curve_demo.scan_times[0] + 1.0)
    flipped = Demonstration(
        **{name: getattr(flipped, name) for name in ("scan_times", "range_min", "range_max", "odom_times")},
        ranges=flipped.ranges[:, ::-1],
        angle_min=flipped.angle_min + flipped.angle_increment * (flipped.ranges.shape[1] - 1),
        angle_increment=-flipped.angle_increment,
        **{name: getattr(flipped, name) for name in ("poses", "velocities", "cmd_times", "commands", "goal")},
    )
    with pytest.raises(ValueError, match="angle_increment must be positive"):
        appld.bc_loss(flipped, "dwa")


def _same(a, b):
    for name in (
        "scan_times",
        "ranges",
        "odom_times",
        "poses",
        "velocities",
        "cmd_times",
        "commands",
        "goal",
    ):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for name in ("angle_min", "angle_increment", "range_min", "range_max"):
        assert getattr(a, name) == getattr(b, name), name
    assert a.meta == b.meta


@SETTINGS
@given(demo=demonstrations(), cut=st.tuples(st.floats(0, 1), st.floats(0, 1)))
def test_a_slice_saved_and_loaded_is_the_same_slice(demo, cut, tmp_path):
    t_first = min(demo.scan_times[0], demo.odom_times[0], demo.cmd_times[0])
    span = demo.duration + 0.01
    t0, t1 = sorted(t_first + span * c for c in cut)
    try:
        part = demo.slice(t0, t1)
    except ValueError as e:
        assert "contains no" in str(e) or "t0 < t1" in str(e), e
        return
    for name in ("scan_times", "odom_times", "cmd_times"):
        times = getattr(part, name)
        assert times[0] >= t0 and times[-1] < t1
    path = tmp_path / "part.npz"
    part.save(path)
    _same(Demonstration.load(path), part)


def _tiny_model() -> Model:
    """A two-context DWA model built without tuning: θs at the bounds' midpoints and a
    4-unit classifier fitted on 20 random feature rows (fast; the file has every section)."""
    spec = planner_spec("dwa")
    defaults = {p.name: p.default for p in spec}
    middle = {p.name: (round if p.integer else float)((p.lower + p.upper) / 2) for p in spec}
    features = FeatureSpec()
    rng = np.random.default_rng(0)
    classifier = ContextClassifier((4,), max_iter=20, spec=features).fit(
        rng.random((20, features.bins)), np.arange(20) % 2
    )
    contexts = [
        Context(f"context {k}", params, [(2.0 * k, 2.0 * k + 2.0)], 0.1, 0.2, 0.3)
        for k, params in enumerate([defaults, middle])
    ]
    return Model(
        "dwa",
        [p.name for p in spec],
        defaults,
        {"params": defaults, "loss": 0.3},
        contexts,
        classifier,
        features,
        3,
        {"beams": 72, "angle_min": -2.35, "angle_increment": 0.066, "range_min": 0.1, "range_max": 30.0},
    )


@pytest.fixture(scope="module")
def model_dict():
    return _tiny_model().to_dict()


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**70), 2**70) | anything | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=8,
)


def _paths(value, prefix=()):
    """Every key / index path into a JSON value."""
    yield prefix
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _paths(v, (*prefix, i))


@SETTINGS
@given(data=st.data())
def test_a_mutated_model_file_is_a_model_or_a_value_error(model_dict, data, tmp_path):
    d = json.loads(json.dumps(model_dict))
    paths = [p for p in _paths(d) if p]
    for _ in range(data.draw(st.integers(1, 3))):
        where = data.draw(st.sampled_from(paths))
        parent = d
        try:
            for key in where[:-1]:
                parent = parent[key]
            if data.draw(st.booleans()) and isinstance(parent, dict):
                parent.pop(where[-1], None)
            elif isinstance(parent[where[-1]], (int, float)) and data.draw(st.booleans()):
                parent[where[-1]] = data.draw(anything | st.integers(-3, 100))  # a plausible slot
            else:
                parent[where[-1]] = data.draw(json_values)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed or replaced this path's parent
    path = tmp_path / "model.json"
    path.write_text(json.dumps(d, allow_nan=True))
    try:
        model = load_model(path)
    except ValueError:
        event("rejected")
        return
    event("accepted")
    # Accepted: it is a usable model.
    assert model.planner in ("dwa", "eband")
    for k in range(len(model.contexts)):
        model.planner_for(k)


def test_the_unmutated_tiny_model_loads(model_dict, tmp_path):
    # Without this the mutation test would pass on a model no mutation could make loadable.
    path = tmp_path / "model.json"
    path.write_text(json.dumps(model_dict))
    assert len(load_model(path).contexts) == 2


shapes = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=8)
arrays = hnp.arrays(np.float64, shapes, elements=anything)


def vectors(n):
    """Mostly the n values an argument needs, finite or not (past the shape checks into
    the C library), sometimes any shape."""
    return st.one_of(
        hnp.arrays(np.float64, n, elements=finite),
        hnp.arrays(np.float64, n, elements=anything),
        arrays,
    )


def grids(max_side=12):
    return hnp.arrays(np.uint8, hnp.array_shapes(min_dims=0, max_dims=3, max_side=max_side)) | hnp.arrays(
        np.uint8, hnp.array_shapes(min_dims=2, max_dims=2, max_side=max_side)
    )


paths = (
    hnp.arrays(np.float64, st.tuples(st.integers(1, 6), st.sampled_from([2, 3])), elements=finite) | arrays
)
resolutions = st.floats(1e-4, 1.0) | anything


@SETTINGS
@given(
    kind=st.sampled_from(["dwa", "eband"]),
    grid=grids(),
    resolution=resolutions,
    origin=vectors(2),
    pose=vectors(3),
    velocity=vectors(2),
    path=paths,
)
def test_plan_costmap_with_any_arrays_plans_or_raises_value_error(
    kind, grid, resolution, origin, pose, velocity, path
):
    try:
        v, omega = LocalPlanner(kind=kind).plan_costmap(grid, resolution, origin, pose, velocity, path)
    except ValueError:
        event("rejected")
        return
    event("planned")
    assert math.isfinite(v) and math.isfinite(omega)


@SETTINGS
@given(
    kind=st.sampled_from(["dwa", "eband"]),
    ranges=hnp.arrays(np.float64, st.integers(1, 64), elements=st.floats(0, 40) | anything) | arrays,
    geometry=st.tuples(st.floats(-3, 0), st.floats(0.01, 0.1), st.floats(0, 0.5), st.floats(1, 40))
    | st.tuples(anything, anything, anything, anything),
    pose=vectors(3),
    velocity=vectors(2),
    goal=vectors(3),
)
def test_plan_with_any_arrays_plans_or_raises_value_error(kind, ranges, geometry, pose, velocity, goal):
    try:
        scan = LaserScan(ranges, *geometry)
        v, omega = LocalPlanner(kind=kind).plan(scan, pose, velocity, goal)
    except ValueError:
        event("rejected")
        return
    event("planned")
    assert math.isfinite(v) and math.isfinite(omega)


@SETTINGS
@given(
    grid=grids(),
    resolution=resolutions,
    origin=vectors(2),
    pose=vectors(3),
    lidar=st.tuples(
        st.floats(0.1, 6.3), st.integers(1, 100), st.floats(0, 0.5), st.floats(1, 40), st.floats(0, 0.1)
    )
    | st.tuples(anything, st.integers(-2, 100), anything, anything, anything),
)
def test_world_scan_with_any_arrays_scans_or_raises_value_error(grid, resolution, origin, pose, lidar):
    fov, beams, range_min, range_max, noise = lidar
    try:
        scan = World(grid, resolution, origin).scan(
            pose, LidarConfig(fov, beams, range_min, range_max, noise)
        )
    except ValueError:
        event("rejected")
        return
    event("scanned")
    assert scan.ranges.shape == (beams,)
    assert not np.isnan(scan.ranges).any()
