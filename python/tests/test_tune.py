import itertools
import json

import numpy as np
import pytest
from conftest import CURVE_THETA, halves

import appld
from appld.learn.optimize import optimize
from appld.learn.validate import ValidationConfig
from appld.sim import make_world

pytestmark = pytest.mark.slow  # whole tunes and closed-loop runs


@pytest.fixture(scope="module")
def demo(curve_demo):
    return curve_demo


def test_own_parameters_give_zero_loss_and_cmaes_gets_close(demo):
    assert appld.bc_loss(demo, "dwa", CURVE_THETA) < 1e-12
    default = appld.bc_loss(demo, "dwa")
    result = optimize(demo, "dwa", seed=0, max_evals=40, workers=2)
    assert result.evaluations <= 40
    assert result.loss < default  # the search improves on the defaults
    assert all(isinstance(result.params[n], int) for n in ("vx_samples", "vtheta_samples"))
    spec = {p.name: p for p in appld.planner_spec("dwa")}
    for name, value in result.params.items():
        assert spec[name].lower <= value <= spec[name].upper


def test_a_warm_start_at_the_answer_is_kept_and_ends_the_search(demo):
    # CURVE_THETA replays its own demonstration with loss 0: given as a start, it is
    # evaluated as given, and a zero loss leaves nothing to search.
    result = optimize(demo, "dwa", seed=0, max_evals=40, workers=2, starts=[None, CURVE_THETA])
    assert result.loss == 0.0
    assert result.params == CURVE_THETA
    assert result.evaluations == 3 and result.runs == 0  # the midpoint, the defaults, CURVE_THETA


def test_the_convergence_curve_is_the_running_best(demo):
    result = optimize(demo, "dwa", seed=1, max_evals=30, workers=2, restarts=1, patience=2)
    evals = [e for e, _ in result.curve]
    losses = [v for _, v in result.curve]
    assert evals[0] == 1  # the box's midpoint, the paper's start
    assert evals == sorted(evals) and evals[-1] == result.evaluations <= 30
    assert all(a >= b for a, b in itertools.pairwise(losses))
    assert losses[-1] == result.loss
    assert result.loss == pytest.approx(appld.bc_loss(demo, "dwa", result.params), rel=1e-12)
    assert 1 <= result.runs <= 2


def test_same_seed_same_model_for_one_and_two_workers(demo):
    kwargs = dict(
        max_evals=10,
        no_context_evals=10,
        segmenter=halves,
        merge_threshold=None,
        seed=3,
        validate=ValidationConfig(trials=1, candidates=2),
    )
    one = appld.tune(demo, "dwa", workers=1, **kwargs)
    two = appld.tune(demo, "dwa", workers=2, **kwargs)
    assert [c.params for c in one.contexts] == [c.params for c in two.contexts]
    assert one.no_context == two.no_context
    assert json.dumps(one.classifier.to_dict()) == json.dumps(two.classifier.to_dict())


def test_model_round_trip_and_tampering(demo, tmp_path):
    model = appld.tune(
        demo,
        "dwa",
        max_evals=6,
        no_context_evals=6,
        segmenter=halves,
        merge_threshold=None,
        seed=1,
        validate=False,
    )
    assert len(model.contexts) == 2
    for c in model.contexts:
        # The reported losses are the BC losses of the reported parameters.
        assert c.loss == pytest.approx(appld.bc_loss(demo, "dwa", c.params, c.segments[0]), rel=1e-12)
        assert c.default_loss == pytest.approx(appld.bc_loss(demo, "dwa", None, c.segments[0]), rel=1e-12)
        assert set(c.params) == {p.name for p in appld.planner_spec("dwa")}
    path = tmp_path / "model.json"
    model.save(path)
    loaded = appld.load_model(path)
    assert [c.params for c in loaded.contexts] == [c.params for c in model.contexts]
    assert np.array_equal(loaded.predict_context(demo.ranges), model.predict_context(demo.ranges))
    assert loaded.params_for(1) == model.contexts[1].params
    text = path.read_text()
    (tmp_path / "truncated.json").write_text(text[: len(text) // 2])
    with pytest.raises(ValueError, match="not valid JSON"):
        appld.load_model(tmp_path / "truncated.json")
    d = json.loads(text)
    d["contexts"][0]["params"]["max_vel_x"] = 9.0
    (tmp_path / "bounds.json").write_text(json.dumps(d))
    with pytest.raises(ValueError, match="max_vel_x"):
        appld.load_model(tmp_path / "bounds.json")
    d = json.loads(text)
    del d["window"]
    (tmp_path / "missing.json").write_text(json.dumps(d))
    with pytest.raises(ValueError, match="window"):
        appld.load_model(tmp_path / "missing.json")
    d = json.loads(text)
    d["planner"] = "eband"
    (tmp_path / "kind.json").write_text(json.dumps(d))
    with pytest.raises(ValueError, match="param_names"):
        appld.load_model(tmp_path / "kind.json")


def test_segments_without_commands_join_a_neighbour(demo):
    from appld.tune import _check_segments

    t0, t1 = float(demo.cmd_times[0]), float(demo.cmd_times[-1])
    before, gap = t0 - 2.0, (t0 + 1.001, t0 + 1.002)
    segments = [(before, t0 - 1e-3), (t0 - 1e-3, gap[0]), gap, (gap[1], t1 + 1e-3), (t1 + 1e-3, t1 + 5.0)]
    assert demo.command_count(*gap) == 0
    with pytest.warns(UserWarning, match="3 segment"):
        joined = _check_segments(segments, demo)
    assert joined == [(before, gap[1]), (gap[1], t1 + 5.0)]


def test_bad_input(demo):
    with pytest.raises(ValueError, match="unknown planner"):
        appld.tune(demo, "teb")
    with pytest.raises(ValueError, match="max_evals"):
        appld.tune(demo, "dwa", max_evals=0)
    with pytest.raises(ValueError, match="patience"):
        optimize(demo, "dwa", patience=0)
    with pytest.raises(ValueError, match="restarts"):
        optimize(demo, "dwa", restarts=-1)
    with pytest.raises(ValueError, match="unknown dwa parameter"):
        optimize(demo, "dwa", starts=[{"max_speed": 1.0}])
    short = demo.slice(demo.scan_times[0], demo.scan_times[0] + 1.0)
    with pytest.raises(ValueError):
        appld.tune(short, "dwa", max_evals=2)
    with pytest.raises(ValueError, match="hold no demonstrated command"):
        appld.tune(demo, "dwa", max_evals=2, segmenter=lambda d: [(1000.0, 1001.0)])
    with pytest.raises(ValueError, match="segment"):
        appld.bc_loss(demo, "dwa", segment=(5.0, 2.0))
    with pytest.raises(ValueError, match="max_vel_x"):
        appld.bc_loss(demo, "dwa", {"max_vel_x": 7.0})


@pytest.fixture(scope="module")
def planted_model():
    from appld.sim import PLANTED_DWA_PARAMS, planted, region_spans

    demo = planted(make_world("jackal_maze", 0), PLANTED_DWA_PARAMS)
    model = appld.tune(demo, "dwa", max_evals=60, no_context_evals=4, seed=0, validate=False)
    return demo, region_spans(demo), model


def test_planted_demo_gives_four_contexts_at_the_region_boundaries(planted_model):
    _demo, spans, model = planted_model
    assert len(model.contexts) == 4
    found = [c.segments[0][0] for c in model.contexts[1:]]
    truth = [spans[name][0] for name in ("obstacle", "corridor", "open")]
    assert np.allclose(found, truth, atol=1.0), (found, truth)


def test_planted_contexts_tune_well_below_the_defaults(planted_model):
    # Every context's tuned θ beats both the default and the single no-context θ by 2×
    # (seed 0: 2.4× and 2.9× in the curve, the weakest; 4.7× to 72× elsewhere). With the
    # DWA's escape and MapGrid as ROS builds them the curve's margin fell from 4×: 60
    # evaluations close less of its gap (issue 14 is about the optimiser's convergence).
    _demo, _spans, model = planted_model
    for c in model.contexts:
        assert c.loss * 2 <= c.default_loss, (c.name, c.loss, c.default_loss)
        assert c.loss * 2 <= c.no_context_loss, (c.name, c.loss, c.no_context_loss)


def test_eband_uses_the_same_learning_code():
    from appld.sim import human

    hall = human(make_world("bwi_hallway"), seed=0)
    model = appld.tune(hall, "eband", max_evals=20, seed=0, validate=False)
    assert model.planner == "eband"
    assert len(model.contexts) == 1  # CHAMP sees one uniform hallway, as in the paper
    c = model.contexts[0]
    assert set(c.params) == {p.name for p in appld.planner_spec("eband")}
    assert c.loss < c.default_loss
