#!/usr/bin/env python3
"""Benchmark CHAMP segmentation (appld.learn.segment.Champ.fit); prints timings.

Series: piecewise-Gaussian, 4 features at 10 Hz, one regime change every
~15 s.  Reports the best and median of several runs for 600 frames (a one
minute demonstration) and 6000 frames (ten minutes).  Not a pass/fail test.

    .venv/bin/python tools/bench/bench_segment.py [--repeat N]
"""

import argparse
import sys
import time

import numpy as np

from appld.learn.segment import Champ


def series(n, dims=4, hz=10.0, seg_s=15.0, seed=0):
    rng = np.random.default_rng(seed)
    seg = int(seg_s * hz)
    x = np.empty((n, dims))
    for i0 in range(0, n, seg):
        i1 = min(n, i0 + seg)
        x[i0:i1] = rng.normal(rng.normal(0, 2, dims), rng.uniform(0.3, 1.5, dims), (i1 - i0, dims))
    return x, np.arange(n) / hz, seg


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}")
    for n in (600, 6000):
        x, t, seg = series(n)
        for kwargs in ({}, {"models": ("gauss", "linear")}):
            times = []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                c = Champ(**kwargs).fit(x, t)
                times.append(time.perf_counter() - t0)
            planted = n // seg - (1 if n % seg == 0 else 0)
            print(
                f"n={n:5d} frames, 4 features, models={c.models!s:20s} "
                f"best {min(times) * 1e3:7.1f} ms  median {np.median(times) * 1e3:7.1f} ms  "
                f"changepoints found {len(c.changepoints_)} (planted {planted})"
            )


if __name__ == "__main__":
    main()
