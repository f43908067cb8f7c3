#!/usr/bin/env python3
"""Benchmark online context prediction on the Python path; prints µs per frame.

Per frame, as a deployment would run it: scan features of one 720-beam scan through the
C++ core (appld.learn.features.scan_features), the exported classifier's numpy forward pass
(ContextClassifier.from_dict(to_dict()).forward, 36 features → 64 → 64 → 4 classes), and
one ModeFilter.update.  Also reports the batched offline path (features of all frames at
once, one forward over the batch, mode_filter) divided by the frame count.  Not a
pass/fail test.

    APPLD_LIBRARY=build python3 tools/bench/bench_context.py [--frames N] [--repeat R]
"""

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from appld.learn.classifier import ContextClassifier, forward
from appld.learn.features import FeatureSpec, scan_features
from appld.learn.mode_filter import ModeFilter, mode_filter

BEAMS = 720
RANGE_MIN, RANGE_MAX = 0.1, 30.0


def scans(n, seed=0):
    rng = np.random.default_rng(seed)
    r = rng.uniform(0.3, 12.0, (n, BEAMS))
    r[rng.random(r.shape) < 0.05] = np.inf
    return r


def best_median(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times), float(np.median(times))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--window", type=int, default=5)
    args = ap.parse_args()
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}")

    spec = FeatureSpec()
    train = scans(800, seed=1)
    feats = scan_features(train, RANGE_MIN, RANGE_MAX, spec)
    labels = np.arange(800) * 4 // 800
    clf = ContextClassifier(spec=spec, max_iter=50, seed=0).fit(feats, labels)
    model = clf.to_dict()
    loaded = ContextClassifier.from_dict(model)  # a deployment: validated once, numpy forward
    frames = scans(args.frames, seed=2)
    n = args.frames

    def per_frame():
        f = ModeFilter(args.window)
        for i in range(n):
            x = scan_features(frames[i], RANGE_MIN, RANGE_MAX, spec)
            f.update(int(loaded.forward(x)[0]))

    def features_only():
        for i in range(n):
            scan_features(frames[i], RANGE_MIN, RANGE_MAX, spec)

    x1 = scan_features(frames[0], RANGE_MIN, RANGE_MAX, spec)

    def forward_only():
        for _ in range(n):
            loaded.forward(x1)

    def filter_only():
        f = ModeFilter(args.window)
        for i in range(n):
            f.update(i % 3 == 0)

    def batched():
        x = scan_features(frames, RANGE_MIN, RANGE_MAX, spec)
        mode_filter(forward(model, x), args.window)

    print(
        f"{BEAMS}-beam scans, {spec.bins} bins, hidden {clf.hidden}, {len(clf.classes_)} classes, "
        f"window {args.window}, {n} frames; best / median of {args.repeat} runs, µs per frame"
    )
    for name, fn in (
        ("per frame: features + forward + mode filter", per_frame),
        ("  features only (C++ via cffi)", features_only),
        ("  forward only (numpy)", forward_only),
        ("  ModeFilter.update only", filter_only),
        ("batched offline: features + forward + mode_filter", batched),
    ):
        best, med = best_median(fn, args.repeat)
        print(f"{name:52s} {1e6 * best / n:8.1f} {1e6 * med / n:8.1f}")


if __name__ == "__main__":
    main()
