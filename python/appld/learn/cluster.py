"""Contexts from segments: segments that look alike, in one demonstration or across
several, become one context (the paper's future work: "a context that recurs").

Each segment is described by its frames' features: the scan's clipped range mean and
spread and the demonstrated speed and turn rate (|ω|, so a left and a right bend look
alike). Two segments are one context when their mean features differ by less than
`threshold` of their own frame-to-frame spread: the distance between segments p and q
is the root mean square over features of (μp − μq)² / ((σp² + σq²) / 2), a standardised
effect size, so it needs no scale fitted across demonstrations. Complete linkage (every
pair inside a context within the threshold) makes the grouping independent of the
segments' order, and the number of contexts follows from the threshold, not a constant.

On the simulated maze the same region in two runs (one driven in each direction) is at
0.08–0.52 and different regions at ≥ 0.84; the default threshold 0.75 sits between.
"""

from __future__ import annotations

import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import squareform

from appld.learn.segment import SEGMENT_DEFAULTS, _commands_at, scan_features_for_segmentation

MERGE_THRESHOLD = 0.75
"""Segments closer than this (standardised effect size, see the module doc) are one context."""


def segment_statistics(demo, segment, clip_max: float = SEGMENT_DEFAULTS["clip_max"]):
    """(mean, variance) of the frames' [range mean, range std, v, |ω|] in `segment`."""
    t0, t1 = segment
    inside = (demo.scan_times >= t0) & (demo.scan_times < t1)
    if not inside.any():
        raise ValueError(f"segment ({t0:.2f}, {t1:.2f}) holds no scan")
    times = demo.scan_times[inside]
    commands = _commands_at(times, demo.cmd_times, demo.commands)
    hi = min(float(demo.range_max), float(clip_max))
    feats = scan_features_for_segmentation(
        demo.ranges[inside], commands, clip=(float(demo.range_min), hi), standardize=False
    )
    feats[:, 3] = np.abs(feats[:, 3])
    return feats.mean(axis=0), feats.var(axis=0)


def segment_distances(stats) -> np.ndarray:
    """The matrix of standardised distances between segments given as (mean, variance)."""
    n = len(stats)
    out = np.zeros((n, n))
    for p in range(n):
        for q in range(p + 1, n):
            (mp, vp), (mq, vq) = stats[p], stats[q]
            pooled = np.maximum(0.5 * (vp + vq), 1e-12)
            out[p, q] = out[q, p] = float(np.sqrt(np.mean((mp - mq) ** 2 / pooled)))
    return out


def cluster_segments(demos, pieces, threshold: float | None = MERGE_THRESHOLD) -> list:
    """The context of every piece (demonstration index, t0, t1), numbered in order of
    first appearance. `threshold` None or 0 keeps every segment its own context."""
    if threshold is not None and not (isinstance(threshold, (int, float)) and threshold >= 0):
        raise ValueError(f"the merge threshold must be a number >= 0 or None, got {threshold!r}")
    n = len(pieces)
    if n == 0:
        raise ValueError("no segments to group into contexts")
    if not threshold or n == 1:
        return list(range(n))
    stats = [segment_statistics(demos[i], (t0, t1)) for i, t0, t1 in pieces]
    distances = segment_distances(stats)
    groups = fcluster(linkage(squareform(distances, checks=False), "complete"), threshold, "distance")
    order = {}
    return [order.setdefault(int(g), len(order)) for g in groups]
