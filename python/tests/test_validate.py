"""Closed-loop validation of tuned θs (appld.learn.validate) and its place in tune."""

import json

import numpy as np
import pytest
from conftest import CURVE_THETA, halves, with_fields

import appld
from appld.learn.optimize import OptimizeResult
from appld.learn.validate import (
    ValidationConfig,
    Validator,
    distinct_candidates,
    pose_at,
    validate_contexts,
    validation_world,
)

SLOW_THETA = {**CURVE_THETA, "max_vel_x": 0.1, "max_vel_theta": 0.314}
"""A θ that crawls: 0.1 m/s cannot cover the curvy pathway within the leg's time limit."""


def test_config_parses_the_command_line_form():
    c = ValidationConfig.parse("trials=2, candidates=5,course=off,time_factor=1.5")
    assert (c.trials, c.candidates, c.course, c.time_factor) == (2, 5, False, 1.5)
    assert ValidationConfig.parse("") == ValidationConfig()


@pytest.mark.parametrize(
    "text, match",
    [
        ("trails=3", "key one of trials"),
        ("trials", "key=value"),
        ("trials=three", "trials='three' is not a valid value"),
        ("trials=0", "trials must be a positive integer"),
        ("candidates=-1", "candidates must be a positive integer"),
        ("jitter=nan", "jitter must be a finite number"),
        ("time_factor=0", "time_factor must be > 0"),
        ("course=maybe", "course='maybe' is not a valid value"),
    ],
)
def test_config_rejects_bad_values(text, match):
    with pytest.raises(ValueError, match=match):
        ValidationConfig.parse(text)


def test_distinct_candidates_skip_near_duplicates():
    # In the unit box max_vel_x spans 1.9 m/s: 0.019 m/s apart is 0.01, within 0.05;
    # 0.19 m/s apart is 0.1, outside it.
    a = dict(CURVE_THETA)
    near = {**a, "max_vel_x": a["max_vel_x"] + 0.019}
    far = {**a, "max_vel_x": a["max_vel_x"] + 0.19}
    archive = [(0.1, a), (0.2, near), (0.3, far), (0.4, SLOW_THETA)]
    got = distinct_candidates(archive, "dwa", 8, 0.05)
    assert [loss for loss, _ in got] == [0.1, 0.3, 0.4]
    assert distinct_candidates(archive, "dwa", 2, 0.05) == [(0.1, a), (0.3, far)]
    assert len(distinct_candidates(archive, "dwa", 8, 0.0)) == 4


def test_the_best_of_each_sample_count_combination_comes_before_the_runners_up():
    # A converged search: its three best θs share 20 × 3 samples (and would all fail alike
    # in closed loop); the best of 20 × 60 and of 3 × 60 are tried before the runners-up,
    # combinations in the order of their best loss, the rest by loss.
    def theta(vx, vth, v):
        return {**CURVE_THETA, "vx_samples": vx, "vtheta_samples": vth, "max_vel_x": v}

    a1, a2, a3 = theta(20, 3, 0.4), theta(20, 3, 0.7), theta(20, 3, 1.0)
    b1, b2 = theta(20, 60, 0.4), theta(20, 60, 1.3)
    c1 = theta(3, 60, 0.4)
    archive = [(0.0089, a1), (0.0090, a2), (0.0091, a3), (0.0095, b1), (0.0100, b2), (0.0295, c1)]
    got = distinct_candidates(archive, "dwa", 8, 0.05)
    assert got == [(0.0089, a1), (0.0095, b1), (0.0295, c1), (0.0090, a2), (0.0091, a3), (0.0100, b2)]
    assert distinct_candidates(archive, "dwa", 3, 0.05) == [(0.0089, a1), (0.0095, b1), (0.0295, c1)]
    # One combination only: lowest loss first, as before.
    assert distinct_candidates(archive[:3], "dwa", 8, 0.05) == archive[:3]
    # Near duplicates are skipped: `near` is 0.01 from a1 in the unit box.
    near = {**a1, "max_vel_x": a1["max_vel_x"] + 0.019}
    got = distinct_candidates([(0.0089, a1), (0.00895, near), (0.0095, b1)], "dwa", 8, 0.05)
    assert got == [(0.0089, a1), (0.0095, b1)]


def test_the_searchs_best_stays_the_first_candidate():
    # validate_contexts puts the search's θ in front of its archive: a θ of the same loss
    # the archive lists first (another combination) comes after it.
    best = {**CURVE_THETA, "vx_samples": 20, "vtheta_samples": 3}
    other = {**CURVE_THETA, "vx_samples": 3, "vtheta_samples": 60}
    archive = [(0.01, other), (0.01, best)]
    got = distinct_candidates([(0.01, best)] + archive, "dwa", 8, 0.05)
    assert got == [(0.01, best), (0.01, other)]


def test_pose_at_takes_the_newest_odometry_at_or_before(curve_demo):
    t = curve_demo.odom_times
    np.testing.assert_array_equal(pose_at(curve_demo, t[10]), curve_demo.poses[10])
    np.testing.assert_array_equal(pose_at(curve_demo, 0.5 * (t[10] + t[11])), curve_demo.poses[10])
    np.testing.assert_array_equal(pose_at(curve_demo, t[0] - 5.0), curve_demo.poses[0])


def test_the_world_is_the_static_map_with_its_walls(curve_demo, maze):
    world, source = validation_world(curve_demo)
    assert source == "static map"
    np.testing.assert_array_equal(world.occupancy, (maze.occupancy != 0).astype(np.uint8))


def _search(archive):
    loss, params = archive[0]
    return OptimizeResult(params, loss, len(archive), 0, archive=archive)


@pytest.mark.slow
def test_the_lowest_loss_theta_that_drives_is_kept(curve_demo):
    # The crawling θ is given the lower loss: validation must pass over it for the θ that
    # drove the demonstration.
    config = ValidationConfig(trials=2, candidates=3, time_factor=1.5, course=False)
    segment = (float(curve_demo.scan_times[0]), float(curve_demo.cmd_times[-1]))
    search = _search([(0.01, SLOW_THETA), (0.02, CURVE_THETA)])
    chosen, report, _ = validate_contexts(curve_demo, "dwa", [search], [[(0, segment)]], config, workers=2)
    ctx = report["contexts"][0]
    assert chosen == [CURVE_THETA]
    assert ctx["validated"] and ctx["chosen"] == 1 and ctx["chosen_loss"] == 0.02
    assert ctx["tried"][0]["successes"] == 0 and ctx["tried"][0]["outcomes"] == ["timeout", "timeout"]
    assert ctx["tried"][1]["outcomes"] == ["success", "success"]
    assert ctx["candidates_tried"] == 2  # the search stops at the first θ that succeeds
    assert report["world"] == "static map" and report["robot"] == "jackal"
    json.dumps(report)  # the report goes into the model file


@pytest.mark.slow
def test_when_nothing_drives_the_report_says_so(curve_demo):
    config = ValidationConfig(trials=1, candidates=2, time_factor=1.0, time_margin=0.0, course=False)
    segment = (float(curve_demo.scan_times[0]), float(curve_demo.cmd_times[-1]))
    slower = {**SLOW_THETA, "max_vel_x": 0.3}
    search = _search([(0.01, SLOW_THETA), (0.02, slower)])
    chosen, report, _ = validate_contexts(curve_demo, "dwa", [search], [[(0, segment)]], config, workers=2)
    ctx = report["contexts"][0]
    assert not ctx["validated"] and ctx["best_success_rate"] == 0.0 and ctx["candidates_tried"] == 2
    assert chosen == [SLOW_THETA]  # equally unsuccessful: the lower loss


@pytest.mark.slow
def test_tune_validates_by_default_and_reports_it(curve_demo):
    config = ValidationConfig(trials=1, candidates=2)
    model = appld.tune(
        curve_demo,
        "dwa",
        max_evals=6,
        no_context_evals=6,
        segmenter=halves,
        merge_threshold=None,
        seed=1,
        validate=config,
    )
    v = model.report["validation"]
    assert len(v["contexts"]) == 2 and v["course"]["trials"] == 1
    for c, ctx in zip(model.contexts, v["contexts"]):
        assert c.loss == ctx["chosen_loss"]
        assert c.loss == pytest.approx(appld.bc_loss(curve_demo, "dwa", c.params, c.segments[0]), rel=1e-12)
    assert model.report["search_loss"] == [
        ctx["best_loss"] for ctx in v["contexts"]
    ]  # the search's best is always candidate 1
    plain = appld.tune(
        curve_demo,
        "dwa",
        max_evals=6,
        no_context_evals=6,
        segmenter=halves,
        merge_threshold=None,
        seed=1,
        validate=False,
    )
    assert plain.report["validation"] is None
    assert [c.loss for c in plain.contexts] == model.report["search_loss"]


def test_tune_rejects_a_bad_validate_argument(curve_demo):
    with pytest.raises(ValueError, match="validate must be"):
        appld.tune(curve_demo, "dwa", max_evals=2, validate="yes")


def test_a_leg_runs_from_the_segments_first_pose_to_its_last(curve_demo):
    v = Validator(curve_demo, "dwa", ValidationConfig(time_factor=2.0, time_margin=5.0))
    t0, t1 = float(curve_demo.odom_times[20]), float(curve_demo.odom_times[200])
    leg = v.leg((t0, t1))
    np.testing.assert_array_equal(leg["start"], curve_demo.poses[20])
    np.testing.assert_array_equal(leg["goal"], curve_demo.poses[200])
    assert leg["time_limit"] == pytest.approx(2.0 * (t1 - t0) + 5.0)


@pytest.mark.slow
def test_without_a_static_map_the_check_drives_on_the_map_of_the_scans(curve_demo):
    demo = with_fields(curve_demo)
    world, source = validation_world(demo)
    assert source == "scans"
    # Every pose the demonstrator drove through is free on the map of its own scans.
    res, (ox, oy) = world.resolution, world.origin
    cols = np.floor((demo.poses[:, 0] - ox) / res).astype(int)
    rows = np.floor((demo.poses[:, 1] - oy) / res).astype(int)
    assert not world.occupancy[rows, cols].any()
    config = ValidationConfig(trials=1, candidates=1, course=False)
    segment = (float(demo.scan_times[0]), float(demo.cmd_times[-1]))
    _, report, _ = validate_contexts(demo, "dwa", [_search([(0.0, CURVE_THETA)])], [[(0, segment)]], config)
    assert report["world"] == "scans" and report["contexts"][0]["tried"][0]["outcomes"] == ["success"]
