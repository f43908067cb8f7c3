"""Deployment: the C++ adaptive planner (classifier forward pass, mode filter, θ switching)
agrees frame by frame with the Python training side, and rejects bad input clearly."""

import json

import numpy as np
import pytest
from conftest import halves
from reference import forward, mode_filter

import appld
from appld.native.deploy import AdaptivePlanner, DeployedModel, run_model
from appld.native.planning import LaserScan, LocalPlanner
from appld.native.simulator import RunConfig, Simulator


@pytest.fixture(scope="module")
def world(maze):
    return maze


@pytest.fixture(scope="module")
def demo(curve_demo):
    return curve_demo


@pytest.fixture(scope="module")
def model(demo):
    m = appld.tune(
        demo,
        "dwa",
        max_evals=4,
        no_context_evals=2,
        segmenter=halves,
        merge_threshold=None,
        seed=0,
        validate=False,
    )
    assert len(m.contexts) == 2 and m.classifier is not None
    return m


@pytest.fixture(scope="module")
def model_path(model, tmp_path_factory):
    path = tmp_path_factory.mktemp("deploy") / "model.json"
    model.save(path)
    return path


def _scan(demo, i):
    return LaserScan(
        np.ascontiguousarray(demo.ranges[i]),
        demo.angle_min,
        demo.angle_increment,
        demo.range_min,
        demo.range_max,
    )


def _odom_at(demo, t):
    """The newest odometry at or before t."""
    k = max(int(np.searchsorted(demo.odom_times, t + 1e-9, side="right")) - 1, 0)
    return demo.poses[k], demo.velocities[k]


def test_model_file_read_by_cpp_matches_python(model, model_path):
    deployed = DeployedModel(model_path)
    assert deployed.kind == "dwa"
    assert deployed.n_contexts == len(model.contexts)
    assert deployed.window == model.window
    assert deployed.beams == model.scan["beams"]
    for k, c in enumerate(model.contexts):
        assert deployed.context_params(k) == c.params  # every float exactly, through JSON


def test_classifier_and_filter_equal_python_on_every_frame(demo, model, model_path):
    features = model.features(demo.ranges)
    expected_raw = model.classifier.predict(features)  # scikit-learn's predict
    assert np.array_equal(expected_raw, forward(model.classifier.to_dict(), features))
    expected_filtered = mode_filter(expected_raw, model.window)  # the reference filter
    assert np.array_equal(expected_raw, model.predict_context(demo.ranges))  # the library's
    assert np.array_equal(expected_raw, model.predict_context(features))
    assert np.array_equal(expected_filtered, model.filtered_contexts(demo.ranges))
    for source in (model_path, model):  # the file, and in memory
        planner = AdaptivePlanner(source)
        got = np.array([planner.classify(r) for r in demo.ranges])
        assert np.array_equal(got[:, 0], expected_raw)
        assert np.array_equal(got[:, 1], expected_filtered)
    # the test means something: both contexts are predicted, and the filter acts
    assert set(expected_raw.tolist()) == {0, 1}
    assert planner.switches == int(np.count_nonzero(np.diff(expected_filtered)))
    print(
        f"\n{len(expected_raw)} frames; raw switches {np.count_nonzero(np.diff(expected_raw))}, "
        f"filtered switches {planner.switches}, window {model.window}"
    )


def test_three_contexts_shuffled_frames_and_ties_equal_python(demo, tmp_path):
    """A softmax classifier (three contexts) on the demonstration's frames in shuffled
    order, so predictions flicker, and an even window (4), so the filter meets ties: the
    C++ side still equals scikit-learn's predict and Python's mode filter."""

    def thirds(d):
        t0, t1 = d.scan_times[0], d.cmd_times[-1] + 0.01
        a, b = t0 + (t1 - t0) / 3, t0 + 2 * (t1 - t0) / 3
        return [(t0, a), (a, b), (b, t1)]

    m = appld.tune(
        demo,
        "dwa",
        max_evals=3,
        no_context_evals=2,
        segmenter=thirds,
        merge_threshold=None,
        seed=0,
        validate=False,
    )
    assert len(m.contexts) == 3 and m.classifier.to_dict()["output_activation"] == "softmax"
    m.window = 4
    path = tmp_path / "three.json"
    m.save(path)
    order = np.random.default_rng(5).permutation(len(demo.scan_times))
    ranges = demo.ranges[order]
    raw = m.classifier.predict(m.features(ranges))  # scikit-learn
    assert np.array_equal(raw, appld.load_model(path).predict_context(ranges))  # the library
    filtered = mode_filter(raw, 4)  # the reference filter
    planner = AdaptivePlanner(path)
    got = np.array([planner.classify(r) for r in ranges])
    assert np.array_equal(got[:, 0], raw)
    assert np.array_equal(got[:, 1], filtered)
    counts = np.stack([np.convolve(raw == k, np.ones(4), "full")[: len(raw)] for k in range(3)], axis=1)
    ties = int(np.sum((counts == counts.max(axis=1, keepdims=True)).sum(axis=1) > 1))
    assert len(set(raw.tolist())) == 3 and np.count_nonzero(np.diff(raw)) > 30 and ties > 10
    print(
        f"\nshuffled: raw switches {np.count_nonzero(np.diff(raw))}, filtered switches "
        f"{np.count_nonzero(np.diff(filtered))}, frames with a tie {ties}"
    )


def test_adaptive_command_equals_python_path_on_every_frame(demo, model, model_path):
    filtered = model.filtered_contexts(demo.ranges)
    adaptive = AdaptivePlanner(model_path)
    plain = [LocalPlanner(model.params_for(k), kind=model.planner) for k in range(len(model.contexts))]
    goal = np.asarray(demo.goal, dtype=np.float64)
    nonzero = 0
    for i, t in enumerate(demo.scan_times):
        scan = _scan(demo, i)
        pose, vel = _odom_at(demo, t)
        cmd = adaptive.plan(scan, pose, vel, goal)
        assert adaptive.context == filtered[i]
        want = plain[filtered[i]].plan(scan, pose, vel, goal)
        assert cmd == want, f"frame {i}: adaptive {cmd} vs Python {want} (context {filtered[i]})"
        nonzero += cmd != (0.0, 0.0)
    assert nonzero > len(demo.scan_times) // 2
    # bare ranges take the model's scan geometry: the same command
    again = AdaptivePlanner(model_path)
    pose, vel = _odom_at(demo, demo.scan_times[0])
    assert again.plan(demo.ranges[0], pose, vel, goal) == AdaptivePlanner(model_path).plan(
        _scan(demo, 0), pose, vel, goal
    )


@pytest.mark.slow
def test_run_model_records_the_filtered_context_of_the_newest_scan(world, model, model_path):
    curve = world.regions[0]
    run = run_model(Simulator(world), model_path, curve.start, curve.goal, RunConfig(time_limit=8.0))
    assert run.outcome in ("success", "timeout")
    assert run.cycles.shape[1] == 6 and len(run.cycles) > 50
    filtered = model.filtered_contexts(run.ranges)  # one prediction per scan frame
    newest = np.searchsorted(run.scan_times, run.cycles[:, 0] + 1e-9, side="right") - 1
    assert np.all(newest >= 0)
    assert np.array_equal(run.cycles[:, 4].astype(np.int64), filtered[newest])
    assert np.any(run.cycles[:, 2] > 0)  # it drives


def test_single_context_model(model, tmp_path):
    d = model.to_dict()
    d["contexts"] = d["contexts"][:1]
    d["classifier"] = None
    path = tmp_path / "single.json"
    path.write_text(json.dumps(d))
    assert len(appld.load_model(path).contexts) == 1
    planner = AdaptivePlanner(path)
    assert planner.classify(np.full(model.scan["beams"], np.inf)) == (0, 0)
    assert planner.switches == 0


def test_bad_input(model, model_path, tmp_path, world):
    planner = AdaptivePlanner(model_path)
    with pytest.raises(ValueError, match=r"100 beams.*720-beam"):
        planner.classify(np.full(100, np.inf))
    with pytest.raises(ValueError, match="720-beam"):
        planner.plan(LaserScan(np.full(100, np.inf), -1.0, 0.02, 0.1, 30.0), (0, 0, 0), (0, 0), (1, 0, 0))
    text = model_path.read_text()
    cases = {
        "missing": (lambda d: d.pop("window"), "missing field 'window'"),
        "missing_nested": (lambda d: d["scan"].pop("beams"), "scan.beams"),
        "missing_weights": (lambda d: d["classifier"].pop("coefs"), "classifier.coefs"),
        "kind": (lambda d: d.__setitem__("planner", "eband"), "param_names do not match the eband"),
        "bounds": (
            lambda d: d["contexts"][1]["params"].__setitem__("max_vel_x", 9.0),
            r"contexts\[1\].params.*max_vel_x",
        ),
    }
    for name, (tamper, message) in cases.items():
        d = json.loads(text)
        tamper(d)
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(d))
        with pytest.raises(ValueError, match=message):
            AdaptivePlanner(path)
        with pytest.raises(ValueError):  # Python's loader rejects the same files
            appld.load_model(path)
    (tmp_path / "truncated.json").write_text(text[: len(text) // 2])
    with pytest.raises(ValueError, match="not valid JSON"):
        AdaptivePlanner(tmp_path / "truncated.json")
    with pytest.raises(ValueError, match="cannot be opened"):
        AdaptivePlanner(tmp_path / "absent.json")
    # the BWIBot's LiDAR has 682 beams: a Jackal model cannot drive it
    with pytest.raises(ValueError, match="682 beams"):
        run_model(Simulator(world, robot="bwibot"), model_path, world.regions[0].start, world.regions[0].goal)


def test_a_failed_save_leaves_nothing_behind(model, tmp_path):
    target = tmp_path / "m.json"
    model.save(target)
    before = target.read_bytes()
    (tmp_path / "m.json.tmp").mkdir()  # the temporary cannot be written
    with pytest.raises(OSError):
        model.save(target)
    assert target.read_bytes() == before  # the old file is untouched
    (tmp_path / "m.json.tmp").rmdir()
    bad = tmp_path / "bad.json"
    model.report["unserialisable"] = object()
    try:
        with pytest.raises(TypeError):
            model.save(bad)
    finally:
        del model.report["unserialisable"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.json"]
