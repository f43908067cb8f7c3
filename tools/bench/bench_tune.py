"""Benchmark: the whole `appld tune` of a simulated demonstration on this machine — wall
time, evaluations per second and the losses (targets: the jackal_maze human DWA tune
<= 60 s on 2 workers with per-context losses below DEFAULT and no context; the
bwi_hallway e-band tune <= 60 s). With --scaling the same tune also runs on 1 worker:
the models must be identical, and 2 workers should be >= 1.8x as fast.

Run: .venv/bin/python tools/bench/bench_tune.py [--world jackal_maze|bwi_hallway]
     [--max-evals N] [--workers N] [--scaling]
"""

import argparse
import time

import appld
from appld.sim import human, make_world


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--world", default="jackal_maze")
    ap.add_argument("--max-evals", type=int, default=None, help="per context (default: tune's)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scaling", action="store_true", help="also tune on 1 worker and compare")
    args = ap.parse_args()
    budget = {} if args.max_evals is None else {"max_evals": args.max_evals}
    spec = make_world(args.world, 0)
    demo = human(spec, seed=0)
    planner = "eband" if spec.robot == "bwibot" else "dwa"
    t = time.perf_counter()
    model = appld.tune(demo, planner, workers=args.workers, seed=0, **budget)
    wall = time.perf_counter() - t
    evals = sum(model.report["evaluations"])
    print(f"{args.world} ({planner}), {demo.duration:.1f} s demonstration, {len(model.contexts)} contexts")
    print(
        f"tune wall time {wall:.1f} s on {args.workers} workers, {evals} evaluations, "
        f"{evals / wall:.2f} evaluations/s"
    )
    if args.scaling:
        t = time.perf_counter()
        single = appld.tune(demo, planner, workers=1, seed=0, **budget)
        one = time.perf_counter() - t
        same = [c.params for c in single.contexts] == [c.params for c in model.contexts]
        print(
            f"on 1 worker {one:.1f} s: {args.workers} workers are {one / wall:.2f}x as fast; "
            f"models {'identical' if same else 'DIFFER'}"
        )
    ok = True
    print(
        f"  search losses {[round(v, 4) for v in model.report['search_loss']]},"
        f" no context {model.no_context['loss']:.4f}"
    )
    for c in model.contexts:
        below = c.loss < c.default_loss and (len(model.contexts) == 1 or c.loss < c.no_context_loss)
        ok &= below
        print(
            f"  {c.name}: APPLD {c.loss:.4f}  DEFAULT {c.default_loss:.4f}"
            f"  NO CONTEXT {c.no_context_loss:.4f}"
            f"  {'below both' if below else 'NOT below both'}"
        )
    w = model.report["whole_demo_loss"]
    print(
        f"  whole demo: APPLD {w['appld']:.4f}  DEFAULT {w['default']:.4f}  NO CONTEXT {w['no_context']:.4f}"
    )
    print("every context below DEFAULT and NO CONTEXT" if ok else "some context is not below both")


if __name__ == "__main__":
    main()
