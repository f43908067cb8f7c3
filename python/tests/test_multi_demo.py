"""Several demonstrations into one model, and contexts that recur (appld.learn.cluster)."""

import numpy as np
import pytest
from conftest import halves, with_fields

import appld
from appld.learn.cluster import cluster_segments, segment_distances
from appld.sim import human, region_spans


def test_distance_is_the_standardised_mean_difference():
    # Means 1 apart in every feature with unit variances: the effect size is 1. With
    # variances 1 and 3 the pooled variance is 2, so (2² / 2) per feature → √2.
    one, ones = np.zeros(4), np.ones(4)
    d = segment_distances([(one, ones), (ones, ones), (one + 2.0, 3.0 * ones)])
    assert d[0, 1] == pytest.approx(1.0)
    assert d[0, 2] == pytest.approx(np.sqrt(2.0))
    assert d[1, 0] == d[0, 1] and d[2, 2] == 0.0


def test_the_two_halves_of_one_bendy_drive_are_one_context(curve_demo):
    pieces = [(0, a, b) for a, b in halves(curve_demo)]
    assert cluster_segments([curve_demo], pieces) == [0, 0]
    assert cluster_segments([curve_demo], pieces, threshold=None) == [0, 1]
    with pytest.raises(ValueError, match="merge threshold"):
        cluster_segments([curve_demo], pieces, threshold=-1.0)


@pytest.fixture(scope="module")
def both_ways(maze):
    return human(maze, seed=0), human(maze.reversed(), seed=1)


def test_a_reversed_world_meets_the_regions_in_the_opposite_order(maze, both_ways):
    back = maze.reversed()
    assert [r.name for r in back.regions] == [r.name for r in reversed(maze.regions)]
    assert back.start[:2] == maze.goal[:2] and back.goal[:2] == maze.start[:2]
    spans = region_spans(both_ways[1])
    assert sorted(spans, key=lambda r: spans[r][0]) == ["open", "corridor", "obstacle", "curve"]


@pytest.mark.slow
def test_the_maze_driven_both_ways_gives_four_contexts_not_eight(both_ways):
    forward, backward = both_ways
    model = appld.tune([forward, backward], "dwa", max_evals=4, no_context_evals=4, seed=0, validate=False)
    # CHAMP cuts the forward run into its four regions and the backward run into three
    # (obstacle field and curve run together): seven segments, four contexts.
    assert len(model.report["segments"]) == 7
    assert len(model.contexts) == 4
    regions = []
    for c in model.contexts:
        names = set()
        for i, (a, b) in zip(c.demos, c.segments):
            demo = both_ways[i]
            inside = (demo.scan_times >= a) & (demo.scan_times < b)
            labels = demo.region_labels[inside]
            names.add(demo.region_names[int(np.bincount(labels).argmax())])
        regions.append(names)
    # Each context is one region of the maze, met in one or both runs.
    assert all(len(n) == 1 for n in regions), regions
    assert sorted(n.pop() for n in regions) == ["corridor", "curve", "obstacle", "open"]
    assert sorted(len(c.segments) for c in model.contexts) == [1, 2, 2, 2]
    assert model.classifier is not None and model.report["classifier"]["n_frames"] == (
        len(forward.scan_times) + len(backward.scan_times)
    )
    for c in model.contexts:  # a context's loss is over all its segments, in both runs
        counts = [both_ways[i].command_count(a, b) for i, (a, b) in zip(c.demos, c.segments)]
        losses = [appld.bc_loss(both_ways[i], "dwa", c.params, s) for i, s in zip(c.demos, c.segments)]
        assert c.loss == pytest.approx(np.dot(losses, counts) / sum(counts), rel=1e-12)


def test_demonstrations_with_other_scans_are_refused(both_ways, curve_demo):
    with pytest.raises(ValueError, match="one kind of scan"):
        appld.tune(
            [
                both_ways[0],
                with_fields(
                    curve_demo,
                    ranges=curve_demo.ranges[:, ::2],
                    angle_increment=2 * curve_demo.angle_increment,
                ),
            ],
            "dwa",
            max_evals=2,
        )
    with pytest.raises(ValueError, match="no demonstration"):
        appld.tune([], "dwa", max_evals=2)
