"""Benchmark: does the optimiser find a known answer? The planted maze demonstration is
driven by the project's DWA with a known θ per region (PLANTED_DWA_PARAMS), so replaying
a region with its own θ reproduces it. `appld.tune` runs on it; per context the table
gives the tuned loss (after closed-loop validation; "search": the search's own best),
the planted θ's own loss on the same segment (the context's
majority region's θ: the best single θ known for it), the defaults' loss, and the
fraction of the gap between the defaults and the planted θ that tuning closed (target:
>= 95 % in every context), with the wall time and the evaluations spent.

Run: .venv/bin/python tools/bench/bench_planted.py [--max-evals N] [--workers N]
     [--demo planted.npz]   (loads it when it exists, else simulates and saves it there)
"""

import argparse
import os
import time

import appld
from appld.demonstration import Demonstration
from appld.learn.replay import bc_loss
from appld.sim import PLANTED_DWA_PARAMS, make_world, planted, region_spans


def majority_region(spans, segment):
    """The region whose span overlaps `segment` = (t0, t1) the longest."""
    t0, t1 = segment
    return max(spans, key=lambda r: min(t1, spans[r][1]) - max(t0, spans[r][0]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-evals", type=int, default=None, help="per context (default: tune's)")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--demo", default=None, help="planted demonstration .npz to load or save")
    args = ap.parse_args()
    if args.demo and os.path.exists(args.demo):
        demo = Demonstration.load(args.demo)
    else:
        demo = planted(make_world("jackal_maze", 0), PLANTED_DWA_PARAMS)
        if args.demo:
            demo.save(args.demo)
    spans = region_spans(demo)
    budget = {} if args.max_evals is None else {"max_evals": args.max_evals}
    t = time.perf_counter()
    model = appld.tune(demo, "dwa", seed=args.seed, workers=args.workers, **budget)
    wall = time.perf_counter() - t
    evals = sum(model.report["evaluations"])
    print(f"planted jackal_maze, {demo.duration:.1f} s, {len(model.contexts)} contexts")
    print(f"tune wall time {wall:.1f} s, {evals} evaluations ({evals / wall:.1f}/s)")
    print(
        f"{'context':<10} {'region':<9} {'tuned':>8} {'search':>8} {'planted':>8} {'default':>8}"
        f" {'gap closed':>11}"
    )
    worst = 1.0
    for c, searched in zip(model.contexts, model.report["search_loss"]):
        seg = tuple(c.segments[0])
        region = majority_region(spans, seg)
        own = bc_loss(demo, appld.DwaPlanner(PLANTED_DWA_PARAMS[region]), None, seg)
        gap = c.default_loss - own
        closed = (c.default_loss - c.loss) / gap if gap > 0 else float("nan")
        worst = min(worst, closed) if gap > 0 else worst
        print(
            f"{c.name:<10} {region:<9} {c.loss:8.4f} {searched:8.4f} {own:8.4f} {c.default_loss:8.4f}"
            f" {closed:10.1%}"
        )
    print(f"smallest fraction of the gap closed: {worst:.1%} (target >= 95 %)")


if __name__ == "__main__":
    main()
