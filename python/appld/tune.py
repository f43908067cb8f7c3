"""`appld.tune`: the whole training half of Algorithm 1 — segment the demonstration
(CHAMP), group segments that recur into contexts, learn θ*_k per context with CMA-ES on
the BC loss, learn one θ for the whole demonstration (the paper's "APPLD (no context)"
baseline), train the context classifier on the scans labelled by context, and check the
result in closed loop. Several demonstrations tune into one model.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from appld.learn.cluster import MERGE_THRESHOLD, cluster_segments
from appld.learn.context import train_context_classifier
from appld.learn.features import FeatureSpec
from appld.learn.optimize import After, default_workers, optimize_all
from appld.learn.replay import bc_loss, matching
from appld.learn.segment import segment as champ_segment
from appld.learn.validate import ValidationConfig, validate_contexts, validate_course
from appld.model import Context, Model
from appld.native.planning import planner_preset, planner_spec
from appld.robot import robot_profile

_NO_CONTEXT_SEED_OFFSET = 1000
"""The no-context search runs under seed + 1000, away from the contexts' seed + k."""


def _check_segments(segments, demo):
    if not isinstance(segments, (list, tuple)) or not segments:
        raise ValueError("the segmenter returned no segments")
    out = []
    for k, s in enumerate(segments):
        try:
            a, b = float(s[0]), float(s[1])
        except (TypeError, ValueError, IndexError):
            raise ValueError(f"segment {k} is not a (t0, t1) pair: {s!r}") from None
        if not (math.isfinite(a) and math.isfinite(b)) or b <= a:
            raise ValueError(f"segment {k} = ({a}, {b}) is empty or not finite")
        if out and a < out[-1][1] - 1e-9:
            raise ValueError(f"segment {k} starts before segment {k - 1} ends")
        out.append((a, b))
    return _join_empty(out, demo)


def _join_empty(segments, demo):
    """Segments without a demonstrated command (the robot parked, a gap in the commands)
    join the segment before them, or the one after when they come first: there is nothing
    to imitate in them, but their time stays inside the context that surrounds it."""
    if not any(demo.command_count(a, b) for a, b in segments):
        spans = ", ".join(f"({a:.2f}, {b:.2f})" for a, b in segments)
        raise ValueError(f"the segments {spans} hold no demonstrated command")
    out, pending = [], None
    for a, b in segments:
        if not demo.command_count(a, b):
            if out:
                out[-1] = (out[-1][0], b)
            else:
                pending = a if pending is None else pending
            continue
        out.append((a if pending is None else pending, b))
        pending = None
    if len(out) < len(segments):
        warnings.warn(
            f"{len(segments) - len(out)} segment(s) without a demonstrated command joined a neighbour",
            stacklevel=3,
        )
    return out


def _pieces_loss(demos, planner, pieces, epsilon, weights, robot=None) -> float:
    """BC loss over stretches of several demonstrations, each with its own θ: `pieces`
    lists (θ, demonstration index, (t0, t1)); the mean over all their demonstrated
    commands (stretches without commands count for nothing)."""
    losses, counts = [], []
    for params, i, seg in pieces:
        n = demos[i].command_count(*seg)
        if n:
            losses.append(bc_loss(demos[i], planner, params, seg, epsilon, weights, robot=robot))
            counts.append(n)
    if not counts:
        raise ValueError("the segments hold no demonstrated command")
    return float(np.dot(losses, counts) / sum(counts))


_SPEED_LIMITS = ("max_vel_x", "max_vel_lin")
"""The planners' linear speed limits (DWA's, e-band's)."""


def _top_speed(demo, t0, t1) -> float:
    """The largest |v| demonstrated in [t0, t1) (0 without a command there)."""
    i0, i1 = np.searchsorted(demo.cmd_times, [t0, t1], side="left")
    v = np.abs(np.asarray(demo.commands)[i0:i1, 0])
    return float(v.max()) if len(v) else 0.0


def _with_top_speed(params, spec, top) -> dict:
    """`params` with its speed limit at `top` (inside the limit's bounds)."""
    out = dict(params)
    for p in spec:
        if p.name in _SPEED_LIMITS and top > 0:
            out[p.name] = float(np.clip(top, p.lower, p.upper))
    return out


def _check_scans(demos) -> dict:
    """The scan geometry every demonstration shares (the classifier reads one kind of scan)."""
    scans = [
        {
            "beams": int(d.ranges.shape[1]),
            "angle_min": float(d.angle_min),
            "angle_increment": float(d.angle_increment),
            "range_min": float(d.range_min),
            "range_max": float(d.range_max),
        }
        for d in demos
    ]
    for i, other in enumerate(scans[1:], 1):
        for key, value in scans[0].items():
            if not np.isclose(other[key], value, rtol=1e-9, atol=1e-12):
                raise ValueError(
                    f"demonstration {i} has {key} {other[key]} but demonstration 0 has {value}: "
                    "one model needs one kind of scan"
                )
    return scans[0]


def tune(
    demo,
    planner: str = "dwa",
    *,
    seed: int = 0,
    workers: int | None = None,
    max_evals: int = 120,
    no_context_evals: int | None = None,
    segmenter=None,
    merge_threshold: float | None = MERGE_THRESHOLD,
    feature_spec: FeatureSpec | None = None,
    window: int = 5,
    epsilon: float | None = None,
    weights=None,
    restarts: int | None = None,
    sigma0: float = 0.3,
    validate: ValidationConfig | bool = True,
    progress: bool | None = None,
    robot=None,
) -> Model:
    """Tunes `planner` ("dwa", "eband") to the demonstration `demo`, or to a list of
    demonstrations of the same robot.

    `segmenter(demo)` returns the segments of one demonstration as (t0, t1) slices
    (default: CHAMP through `appld.learn.segment.segment`). Segments that look alike, in
    one demonstration or across several, are one context (`appld.learn.cluster`:
    `merge_threshold` is the largest standardised distance inside a context; None or 0
    makes every segment its own context, the paper's Algorithm 1). `max_evals` is the
    CMA-ES budget per context (and for the no-context baseline unless `no_context_evals`
    is given); a context's loss is taken over all its segments. `window` is the mode
    filter's p, in scan frames. The no-context θ (all demonstrations, whole) is searched
    from the defaults and from the defaults at the demonstrator's top speed; each
    context's search starts from the best of the defaults, that θ and the defaults at
    the context's top speed (`restarts` caps its restarts; see
    `appld.learn.optimize.optimize`). All the searches share the `workers`: a context's
    search evaluates its other starts while the no-context one runs. The report's
    "convergence" holds each search's best loss against its evaluations.

    `validate` (a `appld.learn.validate.ValidationConfig`, True for its defaults, False
    to skip) checks distinct θs of each context's search in closed loop on the
    demonstration's map (its static map, else the occupancy map of its scans), from the
    first segment's first pose to its last: the best θ of each combination of sample
    counts the search evaluated, by loss, then the runners-up by loss
    (`appld.learn.validate.distinct_candidates`). It keeps the first that succeeds in
    every trial (when none does, the most successful); then the adaptive model drives
    every demonstrated route. The report's "validation" holds every trial. The same
    inputs and seed give the same model for any number of `workers`.

    `robot` is the robot the demonstration was driven with (`appld.robot.robot_profile`:
    a built-in's name, a profile file, a mapping or a RobotProfile; None: the planner's
    built-in robot, the Jackal for "dwa" and the BWIBot for "eband"). Its footprint plans,
    its fixed planner values hold, its speed limits bound the search, its body drives the
    closed-loop check, and it goes into the model.
    """
    robot = robot_profile(robot, planner)
    spec = planner_spec(planner, robot)
    several = isinstance(demo, (list, tuple))
    demos = list(demo) if several else [demo]
    if not demos:
        raise ValueError("no demonstration given")
    if not isinstance(max_evals, (int, np.integer)) or max_evals < 1:
        raise ValueError(f"max_evals must be a positive integer, got {max_evals!r}")
    if no_context_evals is None:
        no_context_evals = max_evals
    if not isinstance(window, (int, np.integer)) or window < 1:
        raise ValueError(f"window must be a positive integer, got {window!r}")
    feature_spec = FeatureSpec() if feature_spec is None else feature_spec
    if validate is True:
        validate = ValidationConfig(seed=seed)
    elif validate is not False and not isinstance(validate, ValidationConfig):
        raise ValueError(f"validate must be True, False or a ValidationConfig, got {validate!r}")
    scan = _check_scans(demos)
    started = time.perf_counter()
    pieces = []  # (demonstration index, t0, t1), demonstration by demonstration
    for i, d in enumerate(demos):
        try:
            pieces += [(i, a, b) for a, b in _check_segments((segmenter or champ_segment)(d), d)]
        except ValueError as e:
            raise ValueError(f"demonstration {i}: {e}" if several else str(e)) from None
    labels = cluster_segments(demos, pieces, merge_threshold)
    k_total = max(labels) + 1
    members = [[p for p, label in zip(pieces, labels) if label == k] for k in range(k_total)]

    defaults = planner_preset(planner, "default", robot)
    common = dict(
        demo=demos if several else demo,
        planner=planner,
        robot=robot,
        restarts=restarts,
        sigma0=sigma0,
        epsilon=epsilon,
        weights=weights,
        progress=progress,
    )

    def where(k):
        """Context k's segments as `optimize` takes them."""
        return [p if several else p[1:] for p in members[k]]

    def at_speed(stretches):
        """The defaults with the speed limit at the demonstrator's top speed on
        `stretches` ((demonstration index, t0, t1)): a planner slower than the
        demonstrator cannot imitate it, and the top speed is in the commands."""
        top = max((_top_speed(demos[i], a, b) for i, a, b in stretches), default=0.0)
        return _with_top_speed(defaults, spec, top)

    if k_total == 1:
        # One context is the no-context problem: the paper reports them as one.
        starts = [defaults, at_speed(members[0])]
        job = dict(common, segments=where(0), seed=seed, max_evals=max_evals, starts=starts)
        (only,) = optimize_all([dict(job, label="context 1/1")], workers=workers)
        results = [only]
        whole = only
    else:
        # The whole demonstration's θ (search 0) and the contexts' on one pool: each
        # context's search evaluates the box's midpoint and the defaults while the first
        # runs, then starts from the best of them and its answer.
        jobs = [
            dict(
                common,
                segments=None,
                seed=seed + _NO_CONTEXT_SEED_OFFSET,
                max_evals=no_context_evals,
                starts=[defaults, at_speed([(i, -math.inf, math.inf) for i in range(len(demos))])],
                label="no context",
            )
        ]
        jobs += [
            dict(
                common,
                segments=where(k),
                seed=seed + k,
                max_evals=max_evals,
                starts=[defaults, After(0), at_speed(members[k])],
                label=f"context {k + 1}/{k_total}",
            )
            for k in range(k_total)
        ]
        whole, *results = optimize_all(jobs, workers=workers)
    searches = results + ([whole] if k_total > 1 else [])
    flat = all(r.evaluations > 1 and r.worst_loss == r.loss for r in searches)
    if flat:
        warnings.warn(
            "the BC loss did not change with the planner's parameters in any search "
            f"(every evaluation scored {whole.loss:.6g}): the planner's commands do not depend on θ "
            "on this demonstration (e.g. it never moves: scans mirrored or the robot inside "
            "obstacles?), so the tuned parameters mean nothing",
            stacklevel=2,
        )
    chosen = [(r.params, r.loss) for r in results]
    validation = None
    if validate:
        params, validation, validators = validate_contexts(
            demos,
            planner,
            results,
            [[(i, (a, b)) for i, a, b in members[k]] for k in range(k_total)],
            validate,
            workers=workers,
            progress=progress,
            robot=robot,
        )
        chosen = [(p, c["chosen_loss"]) for p, c in zip(params, validation["contexts"])]
        if k_total == 1:
            whole = dataclasses.replace(whole, params=chosen[0][0], loss=chosen[0][1])

    def loss_of(params, k):
        return _pieces_loss(
            demos, planner, [(params, i, (a, b)) for i, a, b in members[k]], epsilon, weights, robot
        )

    # The report's losses on the workers (the replay runs without the GIL), while this
    # thread trains the classifier.
    pool = ThreadPoolExecutor(max_workers=workers or default_workers())
    default_losses = [pool.submit(loss_of, defaults, k) for k in range(k_total)]
    whole_losses = [pool.submit(loss_of, whole.params, k) for k in range(k_total)]
    whole_default = pool.submit(
        _pieces_loss, demos, planner, [(defaults, i, (a, b)) for i, a, b in pieces], epsilon, weights, robot
    )
    try:
        classifier, classifier_report = None, None
        if k_total > 1:
            if several:
                classifier, classifier_report = train_context_classifier(
                    demos, pieces, feature_spec, seed=seed, labels=labels
                )
            else:
                classifier, classifier_report = train_context_classifier(
                    demo, [p[1:] for p in pieces], feature_spec, seed=seed, labels=labels
                )
        contexts = [
            Context(
                f"context {k}",
                params,
                [(a, b) for _, a, b in members[k]],
                loss,
                default_losses[k].result(),
                whole_losses[k].result(),
                [i for i, _, _ in members[k]],
            )
            for k, (params, loss) in enumerate(chosen)
        ]
        whole_default_loss = whole_default.result()
    finally:
        pool.shutdown(cancel_futures=True)

    counts = [sum(demos[i].command_count(a, b) for i, a, b in members[k]) for k in range(k_total)]
    report = {
        "segments": [[a, b] for _, a, b in pieces],
        "segment_demos": [i for i, _, _ in pieces],
        "segment_contexts": list(labels),
        "merge_threshold": merge_threshold,
        "evaluations": [r.evaluations for r in results] + ([whole.evaluations] if k_total > 1 else []),
        # (distinct evaluations, best loss so far) per search: context k, then no context.
        "convergence": [[list(p) for p in r.curve] for r in results]
        + ([[list(p) for p in whole.curve]] if k_total > 1 else []),
        "whole_demo_loss": {
            "default": whole_default_loss,
            "no_context": whole.loss,
            "appld": float(np.average([c.loss for c in contexts], weights=counts)),
        },
        "classifier": classifier_report,
        # The search's own best loss per context (before closed-loop validation).
        "search_loss": [r.loss for r in results],
        # True when no search saw the loss change with θ: the model says nothing.
        "flat_loss": bool(flat),
        "validation": validation,
        "seed": int(seed),
        "max_evals": int(max_evals),
        "epsilon": matching(epsilon, weights)[0],
        "weights": list(matching(epsilon, weights)[1]),
        "wall_time": time.perf_counter() - started,
    }
    model = Model(
        planner,
        [p.name for p in spec],
        defaults,
        {"params": whole.params, "loss": whole.loss},
        contexts,
        classifier,
        feature_spec,
        int(window),
        scan,
        report,
        robot.to_dict(),
    )
    if validate and validate.course:
        validation["course"] = validate_course(validators, model)
    report["wall_time"] = time.perf_counter() - started
    return model
