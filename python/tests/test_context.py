"""Context prediction: scan features, the classifier (trained with scikit-learn, validated
and evaluated by the C library when it is part of a model), the C library's mode filter
against the reference in reference.py, and training on a demonstration."""

import copy
import json
import math

import numpy as np
import pytest
from reference import ModeFilter, forward

import appld
from appld.demonstration import Demonstration
from appld.learn.classifier import ContextClassifier
from appld.learn.context import train_context_classifier
from appld.learn.features import FeatureSpec, scan_features
from appld.native.deploy import mode_filter
from appld.native.planning import planner_preset

# ---------------------------------------------------------------- features


def reference_features(ranges, range_min, range_max, bins, clip):
    """Independent numpy statement of scan_features.hpp."""
    beams = ranges.shape[-1]
    valid = (ranges >= range_min) & (ranges <= range_max)  # NaN / inf compare False / per max
    r = np.where(valid, ranges, clip)
    out = np.empty(ranges.shape[:-1] + (bins,))
    for b in range(bins):
        lo, hi = b * beams // bins, (b + 1) * beams // bins
        out[..., b] = np.clip(r[..., lo:hi].min(axis=-1), 0.0, clip) / clip
    return out


def test_features_of_hand_built_scan():
    #           bin 0        bin 1           bin 2              bin 3
    scan = np.array([1.0, 2.0, np.inf, np.nan, 7.0, 0.05, 3.0, 4.0])
    f = scan_features(scan, 0.1, 30.0, FeatureSpec(bins=4, clip=5.0))
    assert f.shape == (1, 4) and f.dtype == np.float64
    # min 1.0 / 5; inf and NaN are no return (1.0); 7 m clipped to 5 m, 0.05 < range_min
    # is no return (1.0); min 3.0 / 5.
    np.testing.assert_array_equal(f[0], [0.2, 1.0, 1.0, 0.6])


def test_features_range_max_and_clip():
    scan = np.array([12.0, 12.0, 2.5, 9.0])
    # 12 > range_max counts as no return; 9 is clipped to clip = 4.
    f = scan_features(scan, 0.1, 10.0, FeatureSpec(bins=2, clip=4.0))
    np.testing.assert_array_equal(f[0], [1.0, 2.5 / 4.0])


def test_features_uneven_bins_and_batch_match_reference():
    rng = np.random.default_rng(3)
    ranges = rng.uniform(0.0, 12.0, (7, 103))
    ranges[rng.random(ranges.shape) < 0.1] = np.inf
    ranges[rng.random(ranges.shape) < 0.05] = np.nan
    spec = FeatureSpec(bins=10, clip=5.0)
    batch = scan_features(ranges, 0.2, 10.0, spec)
    assert batch.shape == (7, 10)
    np.testing.assert_array_equal(batch, reference_features(ranges, 0.2, 10.0, 10, 5.0))
    for i in range(7):
        np.testing.assert_array_equal(scan_features(ranges[i], 0.2, 10.0, spec)[0], batch[i])
    # non-contiguous and non-float64 input is converted once
    np.testing.assert_array_equal(scan_features(np.asfortranarray(ranges), 0.2, 10.0, spec), batch)
    assert np.all((batch >= 0) & (batch <= 1))


def test_features_errors():
    with pytest.raises(ValueError, match="bins"):
        scan_features(np.ones(5), 0.1, 30.0, FeatureSpec(bins=6))
    with pytest.raises(ValueError):
        scan_features(np.ones((2, 3, 4)), 0.1, 30.0, FeatureSpec(bins=2))
    with pytest.raises(ValueError):
        scan_features(np.ones((2, 0)), 0.1, 30.0, FeatureSpec(bins=2))
    for bad in (
        dict(bins=0),
        dict(bins=-3),
        dict(bins=2.5),
        dict(clip=0.0),
        dict(clip=-1.0),
        dict(clip=math.inf),
        dict(clip=math.nan),
    ):
        with pytest.raises(ValueError):
            FeatureSpec(**bad)
    assert scan_features(np.ones((0, 40)), 0.1, 30.0).shape == (0, 36)


def test_feature_spec_defaults_come_from_the_library():
    assert FeatureSpec() == FeatureSpec(36, 2.0)
    assert FeatureSpec(bins=24, clip=3.5).to_dict() == {"bins": 24, "clip": 3.5}


# ---------------------------------------------------------------- classifier export


EXPORT_KEYS = (
    "format",
    "version",
    "feature_spec",
    "n_features",
    "classes",
    "activation",
    "output_activation",
    "scaler_mean",
    "scaler_scale",
    "coefs",
    "intercepts",
)
"""The exported classifier's keys (appld.learn.classifier's layout)."""


def random_problem(k, n=400, f=12, seed=0):
    rng = np.random.default_rng(seed)
    centres = rng.normal(0.0, 1.5, (k, f))
    y = rng.integers(0, k, n)
    x = centres[y] + rng.normal(0.0, 1.0, (n, f))
    x[:, 0] = 0.7  # a constant feature: zero variance must not break scaling
    return x, y * 3 + 5  # non-contiguous class values


@pytest.mark.parametrize("k", [2, 3, 4])
def test_exported_forward_equals_sklearn_predict(k):
    x, y = random_problem(k, seed=k)
    clf = ContextClassifier(hidden=(16, 8), max_iter=300, seed=1).fit(x, y)
    test = np.random.default_rng(100 + k).normal(0.0, 2.0, (500, x.shape[1]))
    for data in (x, test):
        sk = clf._mlp.predict(clf._scaler.transform(data))  # scikit-learn itself
        np.testing.assert_array_equal(forward(clf.to_dict(), data), sk)
        np.testing.assert_array_equal(clf.predict(data), sk)
    np.testing.assert_array_equal(clf.classes_, np.unique(y))
    d = clf.to_dict()
    assert d["output_activation"] == ("logistic" if k == 2 else "softmax")
    assert np.array(d["coefs"][-1]).shape == (8, 1 if k == 2 else k)


def test_classifier_of_a_model_file_exports_but_does_not_predict():
    x, y = random_problem(3)
    clf = ContextClassifier(hidden=(32, 16), max_iter=300, seed=2, spec=FeatureSpec(bins=12)).fit(x, y)
    text = json.dumps(clf.to_dict())
    loaded = ContextClassifier._from_export(json.loads(text), FeatureSpec(bins=12))
    assert json.dumps(loaded.to_dict()) == text
    np.testing.assert_array_equal(loaded.classes_, clf.classes_)
    assert loaded.hidden == (32, 16) and loaded.spec == FeatureSpec(bins=12)
    with pytest.raises(RuntimeError, match=r"Model\.predict_context"):
        loaded.predict(x)


def test_exported_layout():
    x, y = random_problem(3, f=12)
    d = ContextClassifier(hidden=(20, 10), max_iter=200, spec=FeatureSpec(bins=12)).fit(x, y).to_dict()
    assert set(d) == set(EXPORT_KEYS)
    assert d["format"] == "appld.context_classifier" and d["version"] == 1
    assert d["feature_spec"] == {"bins": 12, "clip": 2.0} and d["n_features"] == 12
    assert d["classes"] == [5, 8, 11] and d["activation"] == "relu"
    assert [np.array(w).shape for w in d["coefs"]] == [(12, 20), (20, 10), (10, 3)]
    assert [np.array(b).shape for b in d["intercepts"]] == [(20,), (10,), (3,)]
    assert len(d["scaler_mean"]) == len(d["scaler_scale"]) == 12
    assert all(type(v) is float for v in d["scaler_scale"])


def model_dict(export: dict, beams: int = 720) -> dict:
    """A whole model file around a classifier export (contexts = its classes)."""
    theta = planner_preset("dwa", "default")
    k = len(export["classes"])
    context = {"params": theta, "loss": 0.1, "default_loss": 0.2, "no_context_loss": 0.15}
    return {
        "format": "appld.model",
        "version": 1,
        "planner": "dwa",
        "param_names": list(theta),
        "default_params": theta,
        "no_context": {"params": theta, "loss": 0.15},
        "contexts": [{"name": f"context {i}", "segments": [[i, i + 1.0]], **context} for i in range(k)],
        "classifier": export,
        "feature_spec": {"bins": export["n_features"], "clip": 2.0},
        "window": 3,
        "scan": {
            "beams": beams,
            "angle_min": -2.0,
            "angle_increment": 4.0 / beams,
            "range_min": 0.1,
            "range_max": 30.0,
        },
        "report": {},
    }


@pytest.fixture(scope="module")
def exported():
    x, y = random_problem(3)
    return (
        ContextClassifier(hidden=(8, 6), max_iter=100, spec=FeatureSpec(bins=12))
        .fit(x, (y - 5) // 3)
        .to_dict()
    )


def test_the_library_predicts_like_scikit_learn(exported):
    x, y = random_problem(3)
    clf = ContextClassifier(hidden=(8, 6), max_iter=100, spec=FeatureSpec(bins=12)).fit(x, (y - 5) // 3)
    model = appld.Model.from_dict(model_dict(clf.to_dict()))
    test = np.random.default_rng(3).normal(0.0, 2.0, (400, 12))
    np.testing.assert_array_equal(model.predict_context(test), clf.predict(test))


@pytest.mark.parametrize("key", EXPORT_KEYS)
def test_missing_classifier_key_is_named(exported, key):
    d = model_dict(copy.deepcopy(exported))
    del d["classifier"][key]
    with pytest.raises(ValueError, match=key):
        appld.Model.from_dict(d)


def _tamper(d, what):
    if what == "scaler_mean":
        d["scaler_mean"] = d["scaler_mean"][:-1]
    elif what == "scaler_scale":
        d["scaler_scale"][3] = 0.0
    elif what == r"coefs\[1\]":
        d["coefs"][1] = d["coefs"][1][:-1]  # one row short
    elif what == r"coefs\[0\]":
        d["coefs"][0][2] = d["coefs"][0][2][:-1]  # ragged
    elif what == "output layer":
        d["coefs"][2] = [row[:-1] for row in d["coefs"][2]]  # 2 outputs for 3 classes
        d["intercepts"][2] = d["intercepts"][2][:-1]
    elif what == r"intercepts\[1\]":
        d["intercepts"][1] = [*d["intercepts"][1], 0.0]
    elif what == "intercepts":
        d["intercepts"] = d["intercepts"][:-1]
    elif what == "classes":
        d["classes"] = [0, 0, 2]
    elif what == "output_activation":
        d["output_activation"] = "logistic"
    elif what == "activation":
        d["activation"] = "tanh"
    elif what == r"coefs\[2\]\[0\]\[0\]":
        d["coefs"][2][0][0] = float("nan")
    elif what == "n_features":
        d["n_features"] = 11
    elif what == "version":
        d["version"] = 2
    return d


@pytest.mark.parametrize(
    "what",
    [
        "scaler_mean",
        "scaler_scale",
        r"coefs\[1\]",
        r"coefs\[0\]",
        "output layer",
        r"intercepts\[1\]",
        "intercepts",
        "classes",
        "output_activation",
        "activation",
        r"coefs\[2\]\[0\]\[0\]",
        "n_features",
        "version",
    ],
)
def test_tampered_classifier_is_rejected_by_name(exported, what):
    d = model_dict(copy.deepcopy(exported))
    d["classifier"] = _tamper(d["classifier"], what)
    with pytest.raises(ValueError, match=what):
        appld.Model.from_dict(d)
    appld.Model.from_dict(model_dict(exported))  # the original still loads


def test_fit_rejects_bad_input():
    x = np.random.default_rng(0).normal(size=(20, 4))
    with pytest.raises(ValueError, match="two contexts"):
        ContextClassifier().fit(x, np.zeros(20, dtype=int))
    with pytest.raises(ValueError, match="integers"):
        ContextClassifier().fit(x, np.linspace(0, 1, 20))
    with pytest.raises(ValueError, match="one per"):
        ContextClassifier().fit(x, np.arange(19) % 2)
    with pytest.raises(ValueError, match=r"spec\.bins"):
        ContextClassifier(spec=FeatureSpec(bins=5)).fit(x, np.arange(20) % 2)
    with pytest.raises(ValueError, match="hidden"):
        ContextClassifier(hidden=())
    with pytest.raises(RuntimeError, match="not fitted"):
        ContextClassifier().predict(x)
    with pytest.raises(RuntimeError, match="not fitted"):
        ContextClassifier().to_dict()


# ---------------------------------------------------------------- mode filter
# Hand-worked answers hold for the reference filter and for the library's; then the two
# agree on long random sequences.


def run_filter(preds, window):
    f = ModeFilter(window)
    return [f.update(p) for p in preds]


def test_single_spurious_prediction_does_not_switch():
    preds = [0] * 6 + [1] + [0] * 6
    assert run_filter(preds, 5) == [0] * 13
    np.testing.assert_array_equal(mode_filter(preds, 5), [0] * 13)


def test_consecutive_or_majority_switches():
    # window 5: the switch happens once 3 of the last 5 are the new context
    preds = [0] * 6 + [1] * 6
    out = run_filter(preds, 5)
    assert out == [0] * 8 + [1] * 4
    np.testing.assert_array_equal(mode_filter(preds, 5), out)
    # a majority that is not consecutive also switches
    preds = [0] * 5 + [1, 0, 1, 1]
    assert run_filter(preds, 5)[-1] == 1
    # p consecutive predictions always switch, even from a long-held context
    assert run_filter([2] * 50 + [3] * 4, 4)[-1] == 3


def test_tie_keeps_the_active_context():
    # window 4: [0, 0, 1, 1] is a tie; 0 is active, so it stays
    assert run_filter([0, 0, 1, 1], 4) == [0, 0, 0, 0]
    np.testing.assert_array_equal(mode_filter([0, 0, 1, 1], 4), [0, 0, 0, 0])
    # the fifth prediction 1 makes 1 the strict majority of [0, 1, 1, 1]
    assert run_filter([0, 0, 1, 1, 1], 4)[-1] == 1


def test_tie_without_active_takes_most_recent():
    # window 2: [0, 1] tie, active 0 stays; then [1, 2] tie, active 0 gone -> most recent (2)
    assert run_filter([0, 1, 2], 2) == [0, 0, 2]
    # [3, 1, 2] all tied, active (0) absent -> most recent (2)
    assert run_filter([0, 0, 0, 3, 1, 2], 3) == [0, 0, 0, 0, 0, 2]
    np.testing.assert_array_equal(mode_filter([0, 1, 2], 2), [0, 0, 2])
    np.testing.assert_array_equal(mode_filter([0, 0, 0, 3, 1, 2], 3), [0, 0, 0, 0, 0, 2])


def test_window_one_is_identity():
    preds = np.random.default_rng(0).integers(0, 4, 200)
    assert run_filter(preds.tolist(), 1) == preds.tolist()
    np.testing.assert_array_equal(mode_filter(preds, 1), preds)


@pytest.mark.parametrize("bad", [0, -1, -5, 2.5, True, "3", None])
def test_bad_window(bad):
    with pytest.raises(ValueError):
        ModeFilter(bad)
    with pytest.raises(ValueError):
        mode_filter([0, 1], bad)


def test_bad_predictions():
    with pytest.raises(ValueError, match="-1"):
        mode_filter([0, 1, -1], 3)
    with pytest.raises(ValueError, match="context indices"):
        mode_filter([0.5, 1.0], 3)


def test_reset():
    f = ModeFilter(3)
    for p in (1, 1, 1):
        f.update(p)
    assert f.active == 1
    f.reset()
    assert f.active is None
    assert f.update(2) == 2


@pytest.mark.parametrize("window", [1, 2, 3, 4, 7, 15])
def test_library_filter_equals_the_reference(window):
    rng = np.random.default_rng(window)
    # sticky random sequences with noise: long runs plus flips, many ties for even windows
    for k in (2, 3, 5):
        base = np.repeat(rng.integers(0, k, 40), rng.integers(1, 12, 40))
        noise = rng.random(base.size) < 0.25
        preds = np.where(noise, rng.integers(0, k, base.size), base)
        np.testing.assert_array_equal(mode_filter(preds, window), run_filter(preds.tolist(), window))
    assert mode_filter([], 3).size == 0
    with pytest.raises(ValueError):
        mode_filter(np.zeros((2, 2)), 3)


# ---------------------------------------------------------------- training on a demonstration

BEAMS = 720
FOV = math.radians(270.0)


def corridor_scan(rng, angles):
    """Walls left and right at half-widths of 0.5–0.9 m, open ahead, noisy, some dropouts."""
    left, right = rng.uniform(0.5, 0.9, 2)
    heading = rng.normal(0.0, 0.1)  # robot not exactly aligned with the corridor
    s = np.sin(angles + heading)
    with np.errstate(divide="ignore"):
        r = np.where(s > 0, left / s, -right / s)
    r = np.where(np.abs(s) < 1e-3, np.inf, r)
    r = r + rng.normal(0.0, 0.01, r.shape)
    r[rng.random(r.shape) < 0.03] = np.inf
    return np.where(r > 30.0, np.inf, r)


def open_scan(rng, angles):
    """Open space: a far boundary 4–8 m away plus a few posts 1.2–3 m away."""
    r = rng.uniform(4.0, 8.0) + 0.5 * np.sin(3 * angles + rng.uniform(0, 6))
    for _ in range(rng.integers(1, 4)):
        c = rng.uniform(angles[0], angles[-1])
        width = rng.uniform(0.05, 0.2)
        r = np.where(np.abs(angles - c) < width, np.minimum(r, rng.uniform(1.2, 3.0)), r)
    r = r + rng.normal(0.0, 0.01, r.shape)
    r[rng.random(r.shape) < 0.03] = np.inf
    return r


def synthetic_demo(kinds=("corridor", "open", "corridor", "open"), seconds=15.0, hz=10.0, seed=0):
    rng = np.random.default_rng(seed)
    angles = -FOV / 2 + FOV / (BEAMS - 1) * np.arange(BEAMS)
    per = int(seconds * hz)
    scans = [
        corridor_scan(rng, angles) if kind == "corridor" else open_scan(rng, angles)
        for kind in kinds
        for _ in range(per)
    ]
    n = len(scans)
    t0 = 1000.0
    times = t0 + np.arange(n) / hz
    segments = [(t0 + k * seconds, t0 + (k + 1) * seconds) for k in range(len(kinds))]
    m = 2 * n
    demo = Demonstration(
        scan_times=times,
        ranges=np.array(scans),
        angle_min=-FOV / 2,
        angle_increment=FOV / (BEAMS - 1),
        range_min=0.1,
        range_max=30.0,
        odom_times=t0 + np.arange(m) / (2 * hz),
        poses=np.zeros((m, 3)),
        velocities=np.zeros((m, 2)),
        cmd_times=t0 + np.arange(m) / (2 * hz),
        commands=np.zeros((m, 2)),
        goal=[10.0, 0.0, 0.0],
    )
    return demo, segments


@pytest.fixture(scope="module")
def demo_and_segments():
    return synthetic_demo()


def test_training_on_two_contexts(demo_and_segments):
    demo, segments = demo_and_segments
    clf, report = train_context_classifier(demo, segments, labels=[0, 1, 0, 1], seed=0)
    assert report["train_accuracy"] >= 0.95, report
    assert report["heldout_accuracy"] >= 0.9, report
    assert report["final_train_accuracy"] >= 0.95, report
    assert report["n_frames"] == 600 and report["n_unlabelled"] == 0
    assert report["n_heldout"] == 4 * 30 and report["n_train"] == 600 - 120
    assert report["classes"] == [0, 1]
    assert all(a >= 0.8 for a in report["heldout_accuracy_per_segment"])
    json.dumps(report)
    np.testing.assert_array_equal(clf.classes_, [0, 1])
    assert clf.to_dict()["feature_spec"] == FeatureSpec().to_dict()

    # deployment path: features of fresh scans, exported forward (the reference), mode filter
    fresh, _ = synthetic_demo(kinds=("open", "corridor"), seed=11)
    feats = scan_features(fresh.ranges, fresh.range_min, fresh.range_max, FeatureSpec())
    pred = forward(json.loads(json.dumps(clf.to_dict())), feats)
    truth = np.repeat([1, 0], 150)
    assert np.mean(pred == truth) >= 0.9
    filtered = mode_filter(pred, 5)
    assert np.mean(filtered == truth) >= np.mean(pred == truth) - 0.02


def test_segment_indices_as_labels_and_unlabelled_frames(demo_and_segments):
    demo, segments = demo_and_segments
    # segment index labels: 4 classes; leave out the last 5 s of scans
    segs = segments[:3] + [(segments[3][0], segments[3][1] - 5.0)]
    clf, report = train_context_classifier(demo, segs, holdout=0.0, max_iter=200)
    assert report["classes"] == [0, 1, 2, 3]
    assert report["n_unlabelled"] == 50 and report["n_heldout"] == 0
    assert report["heldout_accuracy"] is None
    assert report["train_accuracy"] == report["final_train_accuracy"]
    np.testing.assert_array_equal(clf.classes_, [0, 1, 2, 3])


def test_training_input_errors(demo_and_segments):
    demo, segments = demo_and_segments
    with pytest.raises(ValueError, match="overlap"):
        train_context_classifier(demo, [segments[1], segments[0]])
    with pytest.raises(ValueError, match="no scans"):
        train_context_classifier(demo, segments + [(5000.0, 5001.0)])
    with pytest.raises(ValueError, match="labels"):
        train_context_classifier(demo, segments, labels=[0, 1])
    with pytest.raises(ValueError, match="holdout"):
        train_context_classifier(demo, segments, holdout=1.0)
    with pytest.raises(ValueError, match="two contexts"):
        train_context_classifier(demo, segments, labels=[0, 0, 0, 0])


def test_training_is_deterministic(demo_and_segments):
    demo, segments = demo_and_segments
    kw = dict(labels=[0, 1, 0, 1], hidden=(16, 16), max_iter=150)
    a, ra = train_context_classifier(demo, segments, seed=3, **kw)
    b, rb = train_context_classifier(demo, segments, seed=3, **kw)
    assert a.to_dict() == b.to_dict() and ra == rb
    c, _ = train_context_classifier(demo, segments, seed=4, **kw)
    assert c.to_dict()["coefs"] != a.to_dict()["coefs"]
