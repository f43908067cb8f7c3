""":func:`train_context_classifier` labels a demonstration's scans by segment and trains
the classifier, reporting accuracy on a time-blocked held-out split.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from appld.learn.classifier import ContextClassifier
from appld.learn.features import FeatureSpec, scan_features


def _segment_labels(times: np.ndarray, segments, labels):
    segs = []
    for k, seg in enumerate(segments):
        try:
            t0, t1 = (float(v) for v in seg)
        except (TypeError, ValueError):
            raise ValueError(f"segments[{k}] must be a (t0, t1) pair, got {seg!r}") from None
        if not (math.isfinite(t0) and math.isfinite(t1) and t0 < t1):
            raise ValueError(f"segments[{k}] must have finite t0 < t1, got ({t0}, {t1})")
        if segs and t0 < segs[-1][1]:
            raise ValueError(
                f"segments[{k}] starts at {t0}, before segments[{k - 1}] ends "
                f"({segs[-1][1]}): segments must be in order and not overlap"
            )
        segs.append((t0, t1))
    if not segs:
        raise ValueError("segments is empty")
    if labels is None:
        contexts = list(range(len(segs)))
    else:
        contexts = list(labels)
        if len(contexts) != len(segs):
            raise ValueError(f"labels has {len(contexts)} entries for {len(segs)} segments")
        for k, c in enumerate(contexts):
            if isinstance(c, bool) or not isinstance(c, numbers.Integral) or c < 0:
                raise ValueError(f"labels[{k}] must be a non-negative integer, got {c!r}")
        contexts = [int(c) for c in contexts]
    seg_of = np.full(times.shape, -1, dtype=np.int64)
    for k, (t0, t1) in enumerate(segs):
        inside = (times >= t0) & (times < t1)
        if not inside.any():
            raise ValueError(f"segments[{k}] = [{t0}, {t1}) contains no scans")
        seg_of[inside] = k
    return segs, np.array(contexts, dtype=np.int64), seg_of


def _split_pieces(demos, segments) -> list:
    """For each demonstration, the indices of the pieces (demonstration index, t0, t1)
    that fall in it."""
    out = [[] for _ in demos]
    for k, piece in enumerate(segments):
        if not isinstance(piece, (list, tuple)) or len(piece) != 3:
            raise ValueError(f"segments[{k}] must be (demonstration index, t0, t1), got {piece!r}")
        i = piece[0]
        if isinstance(i, bool) or not isinstance(i, numbers.Integral) or not 0 <= i < len(demos):
            raise ValueError(f"segments[{k}]: demonstration index {i!r} is not in 0..{len(demos) - 1}")
        out[int(i)].append(k)
    return out


def train_context_classifier(
    demo,
    segments,
    spec: FeatureSpec | None = None,
    seed: int = 0,
    holdout: float = 0.2,
    labels=None,
    **classifier_kwargs,
):
    """Train f_φ on a demonstration's scans labelled by segment.

    ``segments`` are the half-open time slices ``[(t0, t1), ...]`` (in order, not
    overlapping, e.g. from :func:`appld.learn.segment.segment`); a scan at time t gets the index
    of the slice holding it, or ``labels[k]`` when a ``labels`` list maps segments to
    contexts.  Scans outside every slice are left out (counted in the report).  With a
    list of demonstrations, ``segments`` lists (demonstration index, t0, t1), in order
    within each demonstration, and the frames of all of them train one classifier.

    Evaluation is time-blocked: the last ``holdout`` fraction (rounded) of EACH segment's
    frames is held out, a classifier is trained on the rest, and its training and
    held-out accuracies are reported; then the returned classifier is refitted on all
    frames with the same seed.  ``holdout=0`` skips the evaluation fit.
    ``classifier_kwargs`` go to :class:`ContextClassifier` (hidden, alpha, max_iter, ...).

    Returns ``(classifier, report)``; the report is a plain dict: n_frames, n_unlabelled,
    n_train, n_heldout, train_accuracy, heldout_accuracy (None without a held-out set),
    heldout_accuracy_per_segment (list; None for a segment with no held-out frames),
    final_train_accuracy, converged, n_iter, classes, feature_spec, seed, holdout.
    """
    if not isinstance(holdout, numbers.Real) or not (0.0 <= holdout < 1.0):
        raise ValueError(f"holdout must be in [0, 1), got {holdout!r}")
    spec = FeatureSpec() if spec is None else spec
    several = isinstance(demo, (list, tuple))
    demos = list(demo) if several else [demo]
    segments = list(segments)
    if not segments:
        raise ValueError("segments is empty")
    per_demo = _split_pieces(demos, segments) if several else [list(range(len(segments)))]
    n_pieces = len(segments)
    if labels is not None and len(labels) != n_pieces:
        raise ValueError(f"labels has {len(labels)} entries for {n_pieces} segments")
    segs, feats_parts, seg_parts, n_frames = [None] * n_pieces, [], [], 0
    contexts = np.arange(n_pieces, dtype=np.int64)
    for d, index in zip(demos, per_demo):
        if not index:
            continue
        times = np.asarray(d.scan_times, dtype=np.float64)
        local = [segments[k][1:] if several else segments[k] for k in index]
        local_labels = None if labels is None else [labels[k] for k in index]
        d_segs, d_contexts, seg_of = _segment_labels(times, local, local_labels)
        for j, k in enumerate(index):
            segs[k], contexts[k] = d_segs[j], d_contexts[j]
        keep = seg_of >= 0
        feats_parts.append(scan_features(d.ranges, d.range_min, d.range_max, spec)[keep])
        seg_parts.append(np.asarray(index, dtype=np.int64)[seg_of[keep]])
        n_frames += times.size
    feats, seg_idx = np.concatenate(feats_parts), np.concatenate(seg_parts)
    y = contexts[seg_idx]
    n_labelled = int(seg_idx.size)

    train_mask = np.ones(y.shape, dtype=bool)
    per_seg_rows = []
    for k in range(len(segs)):
        rows = np.flatnonzero(seg_idx == k)  # in time order
        n_hold = int(round(holdout * rows.size))
        n_hold = min(n_hold, rows.size - 1)  # keep at least one training frame
        held = rows[rows.size - n_hold :] if n_hold > 0 else rows[:0]
        train_mask[held] = False
        per_seg_rows.append(held)

    report = {
        "n_frames": int(n_frames),
        "n_unlabelled": int(n_frames - n_labelled),
        "n_train": int(train_mask.sum()),
        "n_heldout": int((~train_mask).sum()),
        "train_accuracy": None,
        "heldout_accuracy": None,
        "heldout_accuracy_per_segment": [None] * len(segs),
        "classes": sorted(int(c) for c in set(contexts.tolist())),
        "feature_spec": spec.to_dict(),
        "seed": int(seed),
        "holdout": float(holdout),
    }

    if report["n_heldout"] > 0:
        if np.unique(y[train_mask]).size < 2:
            raise ValueError("the training split has fewer than two contexts")
        probe = ContextClassifier(seed=seed, spec=spec, **classifier_kwargs).fit(
            feats[train_mask], y[train_mask]
        )
        report["train_accuracy"] = float(np.mean(probe.predict(feats[train_mask]) == y[train_mask]))
        pred_held = probe.predict(feats[~train_mask])
        report["heldout_accuracy"] = float(np.mean(pred_held == y[~train_mask]))
        for k, held in enumerate(per_seg_rows):
            if held.size:
                report["heldout_accuracy_per_segment"][k] = float(
                    np.mean(probe.predict(feats[held]) == y[held])
                )

    clf = ContextClassifier(seed=seed, spec=spec, **classifier_kwargs).fit(feats, y)
    report["final_train_accuracy"] = float(np.mean(clf.predict(feats) == y))
    if report["train_accuracy"] is None:
        report["train_accuracy"] = report["final_train_accuracy"]
    report["converged"] = bool(clf.converged_)
    report["n_iter"] = int(clf.n_iter_)
    return clf, report
