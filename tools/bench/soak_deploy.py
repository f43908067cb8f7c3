"""Soak of the Python deployment path, with resident memory (/proc/self/statm) sampled:

1. a small tune (a 12 s stretch of the maze demonstration, 4 evaluations per context, no
   closed-loop validation) run twice in one process: the second must leave the resident
   set where the first left it, and give the same model;
2. handles created and dropped in a loop (adaptive planner, deployed model, local
   planner, world, replay cache): after a collection no wrapper object is left alive and
   the resident set is back where it was;
3. the tuned model's adaptive planner driven for many cycles (the context step on each
   scan, a whole planning cycle every `--plan-every`-th one).

Figures only: nothing is timed or asserted on machine speed.

    .venv/bin/python tools/bench/soak_deploy.py [--cycles 100000] [--plan-every 10]
"""

import argparse
import gc
import os

import appld
from appld.learn.replay import ReplayCache
from appld.native.deploy import AdaptivePlanner, DeployedModel
from appld.native.planning import LocalPlanner, World
from appld.sim import human, make_world

PAGE_KIB = os.sysconf("SC_PAGESIZE") // 1024
WRAPPERS = (AdaptivePlanner, DeployedModel, LocalPlanner, World, ReplayCache)


def resident_kib() -> int:
    gc.collect()
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE_KIB


def live_wrappers() -> int:
    gc.collect()
    return sum(isinstance(o, WRAPPERS) for o in gc.get_objects())


def halves(demo):
    t0, t1 = demo.scan_times[0], demo.cmd_times[-1] + 0.01
    return [(t0, 0.5 * (t0 + t1)), (0.5 * (t0 + t1), t1)]


def small_tune(demo):
    return appld.tune(
        demo,
        "dwa",
        max_evals=4,
        no_context_evals=2,
        segmenter=halves,
        merge_threshold=None,
        seed=0,
        validate=False,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycles", type=int, default=100_000)
    ap.add_argument("--plan-every", type=int, default=10)
    ap.add_argument("--handle-rounds", type=int, default=300)
    args = ap.parse_args()

    world = make_world("jackal_maze", 0)
    full = human(world, seed=0)
    demo = full.slice(full.scan_times[0], full.scan_times[0] + 12.0)
    start = resident_kib()
    first = small_tune(demo)
    after_first = resident_kib()
    second = small_tune(demo)
    after_second = resident_kib()
    # The report holds the wall time; everything else must be the same.
    same = {**first.to_dict(), "report": None} == {**second.to_dict(), "report": None}
    print(f"tune ({demo.duration:.1f} s, {len(first.contexts)} contexts) twice in one process:")
    print(f"  RSS before {start} KiB, after the first {after_first} KiB, after the second {after_second} KiB")
    print(f"  second minus first: {after_second - after_first:+d} KiB; models identical: {same}")

    model = first
    baseline_wrappers = live_wrappers()
    for _ in range(3):  # warm-up: allocator pools reach their working size
        (
            AdaptivePlanner(model),
            LocalPlanner(kind="dwa"),
            World(world.occupancy, world.resolution, world.origin),
        )
    before = resident_kib()
    for i in range(args.handle_rounds):
        AdaptivePlanner(model).classify(demo.ranges[i % len(demo.ranges)])
        DeployedModel(model)
        LocalPlanner(kind="eband" if i % 2 else "dwa")
        World(world.occupancy, world.resolution, world.origin)
        if i % 30 == 0:
            ReplayCache(demo, "dwa")
    after = resident_kib()
    left = live_wrappers() - baseline_wrappers
    print(f"{args.handle_rounds} rounds of creating and dropping every handle kind:")
    print(f"  wrappers left alive: {left}; RSS {before} -> {after} KiB ({after - before:+d} KiB)")

    planner = model.adaptive_planner()
    n = len(demo.scan_times)
    samples = []
    for c in range(args.cycles):
        j = c % n
        if c % args.plan_every == 0:
            k = min(j, len(demo.poses) - 1)
            planner.plan(demo.ranges[j], demo.poses[k], demo.velocities[k], demo.goal)
        else:
            planner.classify(demo.ranges[j])
        if (c + 1) % (args.cycles // 10) == 0:
            samples.append((c + 1, resident_kib()))
    print(
        f"adaptive planner, {args.cycles} cycles (plan every {args.plan_every}th), "
        f"{planner.switches} switches:"
    )
    for c, rss in samples:
        print(f"  {c:>8} cycles  RSS {rss} KiB  ({rss - samples[0][1]:+d} KiB from the first tenth)")


if __name__ == "__main__":
    main()
