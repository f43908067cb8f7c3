"""Small, deterministic inputs the fuzz targets build their seed corpora from: everything
comes from the project's own simulator, no outside data."""

import functools

import numpy as np


@functools.cache
def short_demo(beams: int = 720):
    """Two seconds of the human-like demonstrator in the maze, with every
    ``720 // beams``-th beam kept (fewer beams: smaller files, faster executions)."""
    from appld import Demonstration
    from appld.sim import human, make_world

    demo = human(make_world("jackal_maze", 0), seed=0).slice(0, 2)
    step = 720 // beams
    return Demonstration(
        scan_times=demo.scan_times,
        ranges=np.ascontiguousarray(demo.ranges[:, ::step]),
        angle_min=demo.angle_min,
        angle_increment=demo.angle_increment * step,
        range_min=demo.range_min,
        range_max=demo.range_max,
        odom_times=demo.odom_times,
        poses=demo.poses,
        velocities=demo.velocities,
        cmd_times=demo.cmd_times,
        commands=demo.commands,
        goal=demo.goal,
        meta={"source": "appld.sim.human seed 0"},
    )


def tiny_model():
    """A two-context DWA model built without tuning (a tune costs seconds per seed): θs at
    the defaults and at the bounds' midpoints, and a 4-unit classifier fitted on 20 random
    feature rows. Its file has every section the parser reads."""
    from appld.learn.classifier import ContextClassifier
    from appld.learn.features import FeatureSpec
    from appld.model import Context, Model
    from appld.native.planning import planner_spec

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
    scan = {"beams": 72, "angle_min": -2.35, "angle_increment": 0.066, "range_min": 0.1, "range_max": 30.0}
    return Model(
        "dwa",
        [p.name for p in spec],
        defaults,
        {"params": defaults, "loss": 0.3},
        contexts,
        classifier,
        features,
        3,
        scan,
    )
