"""`appld.tune`: the whole training half of Algorithm 1 — segment the demonstration
(CHAMP), learn θ*_k per segment with CMA-ES on the BC loss, learn one θ for the whole
demonstration (the paper's "APPLD (no context)" baseline), and train the context
classifier on the scans labelled by segment.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time

import numpy as np

from appld.learn.context import train_context_classifier
from appld.learn.features import FeatureSpec
from appld.learn.optimize import optimize
from appld.learn.replay import matching, pieces_bc_loss
from appld.learn.segment import segment as champ_segment
from appld.learn.validate import ValidationConfig, validate_contexts, validate_course
from appld.model import Context, Model
from appld.native.planning import planner_preset, planner_spec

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
        if not demo.command_count(a, b):
            raise ValueError(f"segment {k} = ({a:.2f}, {b:.2f}) holds no demonstrated command")
        out.append((a, b))
    return out


def tune(
    demo,
    planner: str = "dwa",
    *,
    seed: int = 0,
    workers: int | None = None,
    max_evals: int = 120,
    no_context_evals: int | None = None,
    segmenter=None,
    feature_spec: FeatureSpec | None = None,
    window: int = 5,
    epsilon: float | None = None,
    weights=None,
    restarts: int | None = None,
    sigma0: float = 0.3,
    validate: ValidationConfig | bool = True,
    progress: bool | None = None,
) -> Model:
    """Tunes `planner` ("dwa", "eband") to the demonstration `demo`.

    `segmenter(demo)` returns the segments as (t0, t1) slices (default: CHAMP through
    `appld.learn.segment.segment`); each becomes one context. `max_evals` is the CMA-ES budget
    per context (and for the no-context baseline unless `no_context_evals` is given);
    `window` is the mode filter's p, in scan frames. The whole demonstration's θ (the
    no-context baseline) is searched first, from the defaults; each context's search
    starts from the better of the defaults and that θ, and restarts (IPOP) until its
    budget is spent or its loss is flat (`restarts` caps the restarts; see
    `appld.learn.optimize.optimize`). The report's "convergence" holds each search's best
    loss against its evaluations.

    `validate` (a `appld.learn.validate.ValidationConfig`, True for its defaults, False
    to skip) checks the best distinct θs of each context's search in closed loop on the
    demonstration's map (its static map, else the occupancy map of its scans), from the
    segment's first pose to its last, and keeps the lowest-loss θ that succeeds in every
    trial (when none does, the most successful); then the adaptive model drives the
    whole demonstrated route. The report's "validation" holds every trial. The same
    inputs and seed give the same model for any number of `workers`.
    """
    spec = planner_spec(planner)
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
    started = time.perf_counter()
    segments = _check_segments((segmenter or champ_segment)(demo), demo)
    k_total = len(segments)

    defaults = planner_preset(planner, "default")
    search = functools.partial(
        optimize,
        demo,
        planner,
        workers=workers,
        restarts=restarts,
        sigma0=sigma0,
        epsilon=epsilon,
        weights=weights,
        progress=progress,
    )
    if k_total == 1:
        # One context is the no-context problem: the paper reports them as one.
        only = search([segments[0]], seed=seed, max_evals=max_evals, starts=[defaults], label="context 1/1")
        results = [only]
        whole = only
    else:
        # The whole demonstration's θ first: each context's search then starts from the
        # better of it and the defaults.
        whole = search(
            None,
            seed=seed + _NO_CONTEXT_SEED_OFFSET,
            max_evals=no_context_evals,
            starts=[defaults],
            label="no context",
        )
        results = [
            search(
                [seg],
                seed=seed + k,
                max_evals=max_evals,
                starts=[defaults, whole.params],
                label=f"context {k + 1}/{k_total}",
            )
            for k, seg in enumerate(segments)
        ]
    chosen = [(r.params, r.loss) for r in results]
    validation = None
    if validate:
        params, validation, validator = validate_contexts(
            demo, planner, results, [[s] for s in segments], validate, workers=workers, progress=progress
        )
        chosen = [(p, c["chosen_loss"]) for p, c in zip(params, validation["contexts"])]
        if k_total == 1:
            whole = dataclasses.replace(whole, params=chosen[0][0], loss=chosen[0][1])
    contexts = []
    for k, (seg, (params, loss)) in enumerate(zip(segments, chosen)):
        contexts.append(
            Context(
                f"context {k}",
                params,
                [seg],
                loss,
                pieces_bc_loss(demo, planner, [(defaults, seg)], epsilon, weights),
                pieces_bc_loss(demo, planner, [(whole.params, seg)], epsilon, weights),
            )
        )

    classifier, classifier_report = None, None
    if k_total > 1:
        classifier, classifier_report = train_context_classifier(demo, segments, feature_spec, seed=seed)
    report = {
        "segments": [list(s) for s in segments],
        "evaluations": [r.evaluations for r in results] + ([whole.evaluations] if k_total > 1 else []),
        # (distinct evaluations, best loss so far) per search: context k, then no context.
        "convergence": [[list(p) for p in r.curve] for r in results]
        + ([[list(p) for p in whole.curve]] if k_total > 1 else []),
        "whole_demo_loss": {
            "default": pieces_bc_loss(demo, planner, [(defaults, s) for s in segments], epsilon, weights),
            "no_context": whole.loss,
            "appld": float(
                np.average([c.loss for c in contexts], weights=[demo.command_count(*s) for s in segments])
            ),
        },
        "classifier": classifier_report,
        # The search's own best loss per context (before closed-loop validation).
        "search_loss": [r.loss for r in results],
        "validation": validation,
        "seed": int(seed),
        "max_evals": int(max_evals),
        "epsilon": matching(epsilon, weights)[0],
        "weights": list(matching(epsilon, weights)[1]),
        "wall_time": time.perf_counter() - started,
    }
    scan = {
        "beams": int(demo.ranges.shape[1]),
        "angle_min": float(demo.angle_min),
        "angle_increment": float(demo.angle_increment),
        "range_min": float(demo.range_min),
        "range_max": float(demo.range_max),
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
    )
    if validate and validate.course:
        validation["course"] = validate_course(validator, model)
    report["wall_time"] = time.perf_counter() - started
    return model
