"""What the demonstrators share: their failure, and the ground-truth region labels of a
run."""

from __future__ import annotations

import numpy as np


class DemonstrationFailed(RuntimeError):
    """A demonstrator collided or did not reach the goal within its time limit."""


def labels_along(spec, x, y) -> np.ndarray:
    """Region of each point; points outside every region take the previous (or next) label."""
    labels = np.asarray(spec.region_at(np.asarray(x), np.asarray(y)), dtype=np.int64).copy()
    valid = labels >= 0
    if not valid.any():
        raise ValueError(f"the robot never was inside a region of {spec.name!r}")
    idx = np.where(valid, np.arange(len(labels)), -1)
    idx = np.maximum.accumulate(idx)
    first = int(np.argmax(valid))
    idx[idx < 0] = first
    return labels[idx]


def region_spans(demo) -> dict:
    """(t0, t1) per region name of a demonstration with ground-truth labels: from the
    region's first scan to the next region's first scan (the last one to the end)."""
    if demo.region_labels is None:
        raise ValueError("the demonstration has no region labels")
    labels = demo.region_labels
    names = demo.region_names or [str(c) for c in range(int(labels.max()) + 1)]
    end = float(max(demo.scan_times[-1], demo.cmd_times[-1], demo.odom_times[-1])) + 1e-6
    spans = {}
    change = np.flatnonzero(np.diff(labels)) + 1
    starts = np.concatenate([[0], change])
    for i, s in enumerate(starts):
        t0 = float(demo.scan_times[s])
        t1 = float(demo.scan_times[starts[i + 1]]) if i + 1 < len(starts) else end
        name = names[labels[s]]
        if name in spans:  # a region entered twice: keep the whole extent
            t0 = spans[name][0]
        spans[name] = (t0, t1)
    return spans
