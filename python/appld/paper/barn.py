"""The BARN benchmark (Perille et al. 2020) with the BARN Challenge's protocol
(``run.py`` of ``Daffan/the-barn-challenge``), in the project's closed loop.

Protocol, as run.py has it: the Jackal starts at (−2.25, 3) facing +y, the goal lies 10 m
ahead at (−2.25, 13); a run succeeds once the robot is within 1 m of the goal, fails on a
collision of its body (the unpadded footprint) and times out 100 s after the clock
started, which is when the robot has first moved 0.1 m from its start; there is no stuck
detection (a robot standing still, or whose move_base has aborted, times out). The score of
a run is ``success · T_opt / clip(T, 2 T_opt, 8 T_opt)`` with ``T_opt = L / 2`` and ``L``
the length of start → the world's reference path → goal. move_base plans on a global
costmap built from the scans (``global_map="sensed"``), as the challenge's move_base does.

A robot that never moves 0.1 m would make run.py wait forever; here it times out after
:data:`START_GRACE` seconds more than the limit.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

TEST_WORLDS = tuple(range(0, 300, 6))
"""The BARN Challenge's 50 test worlds: 0, 6, …, 294."""

GROUPS = (("0-96", 0, 96), ("102-198", 102, 198), ("204-294", 204, 294))
"""World groups of the report (BARN worlds grow harder with their index)."""

TIME_LIMIT = 100.0  # s after the clock starts
CLOCK_START_DISTANCE = 0.1  # m moved from the start
GOAL_RADIUS = 1.0  # m
MAX_SPEED = 2.0  # m/s, T_opt = L / MAX_SPEED
START_GRACE = 10.0
"""Seconds a run may take to move 0.1 m before its 100 s clock has to have started."""


@dataclasses.dataclass(frozen=True)
class BarnRun:
    world: int
    seed: int
    status: str  # "success", "collision" or "timeout"
    time: float  # on the challenge's clock (from the first 0.1 m of motion)
    score: float
    reason: str  # why the closed loop ended (its RunResult.reason)
    recoveries: int  # move_base recovery behaviours that ran


def parse_worlds(text: str) -> list[int]:
    """``test`` (0, 6, …, 294), ``all`` (0 … 299) or a comma-separated list of indices."""
    from appld.sim.barn import BARN_COUNT

    if text == "test":
        return list(TEST_WORLDS)
    if text == "all":
        return list(range(BARN_COUNT))
    try:
        worlds = [int(w) for w in text.split(",") if w.strip()]
    except ValueError:
        raise ValueError(f"--worlds must be 'test', 'all' or indices like 0,6,12; got {text!r}") from None
    bad = [w for w in worlds if not 0 <= w < BARN_COUNT]
    if not worlds or bad:
        raise ValueError(f"BARN world indices must be 0..{BARN_COUNT - 1}; got {text!r}")
    return worlds


def barn_score(success: bool, actual_time: float, path_length: float) -> float:
    """The challenge's score of one run."""
    optimal = path_length / MAX_SPEED
    return float(success) * optimal / float(np.clip(actual_time, 2 * optimal, 8 * optimal))


def judge(result, path_length: float) -> tuple[str, float, float]:
    """(status, time on the challenge's clock, score) of a closed-loop run under run.py's
    rules. The run itself ran to ``TIME_LIMIT + START_GRACE``; outcomes after the 100 s
    clock ran out count as timeouts."""
    odom = result.odom
    moved = np.hypot(odom[:, 1] - odom[0, 1], odom[:, 2] - odom[0, 2]) >= CLOCK_START_DISTANCE
    if not moved.any():  # the clock never started
        return ("collision", 0.0, 0.0) if result.outcome == "collision" else ("timeout", TIME_LIMIT, 0.0)
    clock = odom[int(np.argmax(moved)), 0]
    elapsed = result.time - clock
    if elapsed >= TIME_LIMIT or result.outcome not in ("success", "collision"):
        return "timeout", TIME_LIMIT, 0.0
    if result.outcome == "collision":
        return "collision", elapsed, 0.0
    return "success", elapsed, barn_score(True, elapsed, path_length)


def run_benchmark(
    barn_path,
    worlds,
    trials: int = 10,
    planner: str = "dwa",
    params=None,
    model_path=None,
    workers: int | None = None,
    progress: bool | None = None,
    on_result=None,
) -> list[BarnRun]:
    """Runs `trials` seeds (0 … trials−1) in every world with the planner's `params`
    (a mapping, or None for the defaults) or, with `model_path`, a tuned model's adaptive
    planner. Results come back (and go to `on_result` as they do) seed by seed, each in
    the order of `worlds`, whatever the number of workers."""
    from appld.native.planning import LocalPlanner
    from appld.native.simulator import RunConfig, Simulator
    from appld.sim.worlds import make_world

    if not isinstance(trials, int) or trials < 1:
        raise ValueError(f"trials must be a positive integer, got {trials!r}")
    specs = {worlds[0]: make_world(f"barn_{worlds[0]}", barn_path=barn_path)} if worlds else {}
    built = threading.Lock()
    # seed-major, so that the runs finished so far always cover every world
    jobs = [(w, s) for s in range(trials) for w in worlds]

    def spec_of(world):
        # Built on first use, in a worker: while one thread builds (holding the GIL) the
        # other's run goes on in C++.
        with built:
            if world not in specs:
                specs[world] = make_world(f"barn_{world}", barn_path=barn_path)
            return specs[world]

    def run(job):
        world, seed = job
        spec = spec_of(world)
        config = RunConfig(
            time_limit=TIME_LIMIT + START_GRACE,
            goal_tolerance=GOAL_RADIUS,
            stuck_window=0.0,
            global_map="sensed",
            seed=seed,
        )
        sim = Simulator(spec)
        if model_path is not None:
            from appld.native.deploy import run_model

            result = run_model(sim, model_path, spec.start, spec.goal, config)
        else:
            result = sim.run(LocalPlanner(params, kind=planner), spec.start, spec.goal, config)
        status, elapsed, score = judge(result, spec.meta["benchmark_path_length"])
        return BarnRun(world, seed, status, elapsed, score, result.reason, len(result.recoveries))

    bar = None
    if progress or (progress is None and __import__("sys").stderr.isatty()):
        from tqdm import tqdm

        bar = tqdm(total=len(jobs), desc="BARN", unit="run", dynamic_ncols=True)
    runs = []
    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        for r in pool.map(run, jobs):
            runs.append(r)
            if on_result is not None:
                on_result(r)
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    return runs


def _rates(runs) -> dict:
    n = len(runs)
    successes = [r.time for r in runs if r.status == "success"]
    return {
        "runs": n,
        "success_rate": sum(r.status == "success" for r in runs) / n,
        "collision_rate": sum(r.status == "collision" for r in runs) / n,
        "timeout_rate": sum(r.status == "timeout" for r in runs) / n,
        "mean_success_time": float(np.mean(successes)) if successes else math.nan,
        "score": float(np.mean([r.score for r in runs])),
    }


def summarize(runs, **about) -> dict:
    """summary.json's content: the rates over all runs and by world group, plus `about`."""
    out = _rates(runs)
    out["groups"] = {
        name: _rates(sel) for name, lo, hi in GROUPS if (sel := [r for r in runs if lo <= r.world <= hi])
    }
    out.update(about)
    return out


def table(summary: dict) -> str:
    """The report's table: success / collision / timeout by world group and overall."""
    rows = [("worlds", "runs", "success", "collision", "timeout", "mean time", "score")]
    for name, g in [*summary["groups"].items(), ("all", summary)]:
        rows.append(
            (
                name,
                str(g["runs"]),
                f"{100 * g['success_rate']:.1f} %",
                f"{100 * g['collision_rate']:.1f} %",
                f"{100 * g['timeout_rate']:.1f} %",
                f"{g['mean_success_time']:.1f} s",
                f"{g['score']:.4f}",
            )
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in rows)


def _csv_row(r: BarnRun) -> list:
    return [r.world, r.seed, r.status, f"{r.time:.3f}", f"{r.score:.5f}", r.reason, r.recoveries]


def benchmark(barn_path, worlds, trials, planner, params, model_path, workers, output, progress=None):
    """Runs, summarises and writes OUTPUT/worlds.csv (row by row as the runs finish) and
    OUTPUT/summary.json; returns (summary, written paths)."""
    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with open(out / "worlds.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([field.name for field in dataclasses.fields(BarnRun)])

        def row(r):
            w.writerow(_csv_row(r))
            f.flush()

        runs = run_benchmark(barn_path, worlds, trials, planner, params, model_path, workers, progress, row)
    wall = time.perf_counter() - t0
    summary = summarize(
        runs,
        planner=planner,
        params="model " + str(model_path) if model_path is not None else (params or "default"),
        worlds=list(worlds),
        trials=trials,
        workers=workers or os.cpu_count() or 1,
        wall_time_s=wall,
    )
    with open(out / "summary.json", "w") as f:
        json.dump(summary, f, indent=2, allow_nan=True)
    return summary, [out / "summary.json", out / "worlds.csv"]
