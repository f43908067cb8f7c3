"""Benchmark: one BC-loss evaluation over a simulated demonstration, at the Jackal
defaults and at the densest sampling; scaling with demonstration length; and the
throughput of 2 threads against 1 on one shared replay cache; the cache's size when
built, after those evaluations, and after evaluations at other inflation radii (each
blocking adds its MapGrid grids).

Run: .venv/bin/python tools/bench/bench_replay.py [demo.npz]   (default: a closed-loop DWA run
through jackal_maze, simulated here). Prints figures; the targets are <= 100 ms per
evaluation at defaults for a one-minute demonstration, linear in length, and 2 threads
>= 1.7x the throughput of 1.
"""

import sys
import time
from concurrent.futures import ThreadPoolExecutor

import appld
from appld.demonstration import Demonstration
from appld.learn.replay import bc_loss, replay_cache
from appld.native.simulator import RunConfig, Simulator
from appld.sim import make_world

DENSE = {"max_vel_x": 2.0, "vx_samples": 20, "vtheta_samples": 60}


def timed(f, reps=3):
    f()
    t = time.perf_counter()
    for _ in range(reps):
        f()
    return (time.perf_counter() - t) / reps


def main():
    if len(sys.argv) > 1:
        demo = Demonstration.load(sys.argv[1])
    else:
        spec = make_world("jackal_maze", 0)
        run = Simulator(spec).run(
            appld.DwaPlanner({"max_vel_x": 1.0}), spec.start, spec.goal, RunConfig(time_limit=90)
        )
        demo = run.to_demonstration()
    duration = demo.duration
    planner = appld.DwaPlanner()
    t = time.perf_counter()
    # The cache bc_loss reads: one per demonstration, planner kind and robot.
    cache = replay_cache(demo, planner.kind, planner.robot)
    print(f"demonstration: {duration:.1f} s, {len(demo.scan_times)} scans, {len(demo.cmd_times)} commands")
    print(f"replay cache: built in {time.perf_counter() - t:.2f} s, {cache.memory_bytes / 1e6:.0f} MB")
    for name, params in (("defaults", None), ("densest (20 x 60, 2 m/s)", DENSE)):
        planner.set_params(params)
        s = timed(lambda: bc_loss(demo, planner))
        print(f"one BC-loss evaluation, {name}: {s * 1e3:.0f} ms = {duration / s:.0f}x real time")
    print(f"replay cache after those: {cache.memory_bytes / 1e6:.0f} MB")
    for radius in (0.1, 0.2, 0.5):
        bc_loss(demo, appld.DwaPlanner({"inflation_radius": radius}))
        print(f"  and one evaluation at inflation_radius {radius}: {cache.memory_bytes / 1e6:.0f} MB")
    planner.set_params(None)
    for frac in (0.25, 0.5, 1.0):
        t0 = demo.scan_times[0]
        seg = (t0, t0 + frac * duration)
        s = timed(lambda seg=seg: bc_loss(demo, planner, None, seg))
        per_second = s / (frac * duration) * 1e3
        head = f"  first {frac * duration:5.1f} s of it"
        print(f"{head}: {s * 1e3:.0f} ms ({per_second:.1f} ms per demo second)")
    thetas = [{"max_vel_x": 0.3 + 0.1 * k, "vtheta_samples": 10 + 2 * k} for k in range(8)]

    def evaluate(theta):
        return bc_loss(demo, appld.DwaPlanner(theta))

    rates = {}
    for workers in (1, 2):
        with ThreadPoolExecutor(workers) as pool:
            t = time.perf_counter()
            list(pool.map(evaluate, thetas))
            rates[workers] = len(thetas) / (time.perf_counter() - t)
    print(
        f"throughput: 1 thread {rates[1]:.2f} eval/s, 2 threads {rates[2]:.2f} eval/s "
        f"= {rates[2] / rates[1]:.2f}x"
    )


if __name__ == "__main__":
    main()
