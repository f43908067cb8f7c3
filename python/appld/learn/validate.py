"""Closed-loop validation of tuned parameters (beyond the paper).

The BC loss is open loop: it scores each command against the demonstrator's in the
demonstrator's own state, so a θ can imitate well and still, once it drives, drift into
a bend and stop. After CMA-ES, `appld.tune` therefore drives a few θs of each context's
search through that context's stretch of the demonstration in the simulator — the best
θ of each combination of sample counts the search evaluated, then the runners-up — and
keeps the first that gets through every trial; then it drives the whole demonstrated
route with the adaptive model (classifier, mode filter, switching).

The world of the check is the demonstration's static map when it has one, else the
occupancy map built from its own scans and odometry, so a real recording is validated
like a simulated one. A leg runs from the demonstrator's pose at the segment's first
odometry sample to its pose at the segment's end; each trial has its own seed (LiDAR
noise and compute jitter, as in the paper's evaluation).
"""

from __future__ import annotations

import math
import os
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from appld.demonstration import OCCUPIED, UNKNOWN
from appld.learn.optimize import progress_bar
from appld.native.planning import LocalPlanner, World, planner_spec
from appld.native.simulator import RunConfig, Simulator
from appld.robot import robot_profile


@dataclass(frozen=True)
class ValidationConfig:
    """How tuned θs are checked in closed loop. `candidates` distinct θs per context from
    the search's archive (two θs are distinct when they differ by more than
    `min_distance` in the unit box of the parameter bounds, Euclidean): first the best θ
    of each combination of integer parameter values (sample counts), combinations by
    their best BC loss, then the others, lowest loss first (`distinct_candidates`); each
    is driven `trials` times, in that order, and the first that succeeds in every trial
    is kept; a leg's time limit is `time_factor` × the demonstrator's time plus
    `time_margin` seconds. `unknown_reach`: see `validation_world`. `course` also
    drives the whole demonstrated route with the adaptive model. `seed` seeds the trials
    (trial t of every candidate gets the same noise)."""

    trials: int = 3
    candidates: int = 8
    min_distance: float = 0.05
    time_factor: float = 3.0
    time_margin: float = 10.0
    jitter: float = 0.1
    unknown_reach: float = 1.0
    course: bool = True
    seed: int = 0

    def __post_init__(self):
        for name in ("trials", "candidates"):
            value = getattr(self, name)
            if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < 1:
                raise ValueError(f"validation {name} must be a positive integer, got {value!r}")
        for name in ("min_distance", "time_margin", "jitter", "unknown_reach"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"validation {name} must be a finite number >= 0, got {value!r}")
        if not (isinstance(self.time_factor, (int, float)) and math.isfinite(self.time_factor)):
            raise ValueError(f"validation time_factor must be a finite number, got {self.time_factor!r}")
        if self.time_factor <= 0:
            raise ValueError(f"validation time_factor must be > 0, got {self.time_factor!r}")

    @classmethod
    def parse(cls, text: str) -> ValidationConfig:
        """From the command line's ``key=value,key=value`` (e.g. ``trials=3,candidates=8``)."""
        kinds = {"trials": int, "candidates": int, "seed": int, "course": _parse_bool}
        values = {}
        for item in filter(None, (s.strip() for s in text.split(","))):
            key, sep, value = item.partition("=")
            key = key.strip()
            if not sep or key not in cls.__dataclass_fields__:
                known = ", ".join(cls.__dataclass_fields__)
                raise ValueError(f"--validate: expected key=value with key one of {known}, got {item!r}")
            try:
                values[key] = kinds.get(key, float)(value.strip())
            except ValueError:
                raise ValueError(f"--validate: {key}={value!r} is not a valid value") from None
        return cls(**values)


def _parse_bool(text: str) -> bool:
    lowered = text.lower()
    if lowered in ("1", "true", "yes", "on"):
        return True
    if lowered in ("0", "false", "no", "off"):
        return False
    raise ValueError(text)


def validation_world(demo, robot="jackal", unknown_reach: float = 1.0):
    """(World, source): the simulator world of the check, from the demonstration's static
    map ("static map") or from its scans ("scans"). On the map of the scans, an unknown
    cell within the robot's body radius plus `unknown_reach` metres of a demonstrated
    pose is free: every scan leaves the laser's blind spot (behind a Jackal, 90°) and
    the robot's own cell unknown, yet the robot drove there, and walls made of that
    blind spot would stand in the robot's way on the first cycle. Farther unknown cells
    are walls, so the check stays in the mapped area."""
    if demo.static_map is None:
        from appld.native.occupancy import occupancy_map

        grid, source = occupancy_map(demo), "scans"
    else:
        grid, source = demo.static_map, "static map"
    cells = np.asarray(grid.occupancy)
    unknown = cells == UNKNOWN
    blocked = ((cells >= 65) & (cells <= OCCUPIED)) | unknown
    if source == "scans":
        blocked &= ~(unknown & _near_path(demo, grid, _body_radius(robot) + unknown_reach))
    return World(blocked.astype(np.uint8), grid.map_resolution, grid.map_origin), source


def _body_radius(robot) -> float:
    return Simulator(World(np.zeros((1, 1), np.uint8)), robot).body_radius


def _near_path(demo, grid, reach: float) -> np.ndarray:
    """Cells within `reach` of a demonstrated pose (measured from the centre of the
    pose's cell, plus a cell's diagonal: the pose lies anywhere in its cell, and a cell
    is near when any of it is)."""
    from scipy.ndimage import distance_transform_edt

    h, w = grid.occupancy.shape
    res, (ox, oy) = grid.map_resolution, grid.map_origin
    cols = np.floor((demo.poses[:, 0] - ox) / res).astype(np.int64)
    rows = np.floor((demo.poses[:, 1] - oy) / res).astype(np.int64)
    inside = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
    visited = np.ones((h, w), dtype=bool)
    visited[rows[inside], cols[inside]] = False
    return distance_transform_edt(visited) * res <= reach + res * math.sqrt(2.0)


def pose_at(demo, t: float) -> np.ndarray:
    """The demonstrator's newest odometry pose at or before `t` (the first before it)."""
    i = int(np.searchsorted(demo.odom_times, t, side="right")) - 1
    return np.array(demo.poses[max(i, 0)], dtype=float)


def distinct_candidates(archive, kind: str, count: int, min_distance: float, robot=None) -> list:
    """Up to `count` (loss, θ) pairs from `archive` ((loss, θ) pairs, lowest loss first),
    in the order closed-loop validation drives them: first the lowest-loss θ of every
    combination of the integer parameters (the sample counts), combinations in the order
    of their best loss; then the other θs, lowest loss first. A θ within `min_distance`
    (Euclidean, unit box of the space on `robot`) of one already taken is skipped.

    The sample counts decide what a DWA can do at all (with 3 rotational samples it
    cannot follow a bend), and a search that converged has its best θs in one such
    combination, all imitating alike and all failing alike once they drive: so the best
    of each other combination is tried before the second-best of the first. The order
    depends on the archive alone (ties keep the archive's order)."""
    spec = planner_spec(kind, robot)
    lower = np.array([p.lower for p in spec])
    span = np.array([p.upper - p.lower for p in spec])
    integer = [p.name for p in spec if p.integer]
    entries = [
        (float(loss), dict(params), (np.array([float(params[p.name]) for p in spec]) - lower) / span)
        for loss, params in archive
    ]
    firsts, seen = [], set()
    for j, (_, params, _) in enumerate(entries):
        lattice = tuple(float(params[name]) for name in integer)
        if lattice not in seen:
            seen.add(lattice)
            firsts.append(j)
    first = set(firsts)
    order = firsts + [j for j in range(len(entries)) if j not in first]
    taken, units = [], []
    for j in order:
        loss, params, u = entries[j]
        if any(np.linalg.norm(u - v) <= min_distance for v in units):
            continue
        taken.append((loss, params))
        units.append(u)
        if len(taken) == count:
            break
    return taken


class Validator:
    """Drives θs through legs of one demonstration's world in closed loop, with `robot`
    (a profile; None: the planner kind's built-in robot) as planner and simulated body."""

    def __init__(self, demo, kind: str, config: ValidationConfig, workers: int | None = None, robot=None):
        self.demo, self.kind, self.config = demo, kind, config
        self.robot = robot_profile(robot, kind)
        self.world, self.source = validation_world(demo, self.robot, config.unknown_reach)
        self.workers = workers or max(1, os.cpu_count() or 1)

    def leg(self, segment) -> dict:
        """Start, goal and time limit of the stretch `segment` = (t0, t1)."""
        t0, t1 = segment
        end = min(t1, float(self.demo.odom_times[-1]))
        return {
            "start": pose_at(self.demo, t0),
            "goal": pose_at(self.demo, end),
            "time_limit": self.config.time_factor * (end - t0) + self.config.time_margin,
        }

    def course(self) -> dict:
        """The whole demonstrated route: first pose to the demonstration's goal."""
        t0, t1 = float(self.demo.odom_times[0]), float(self.demo.odom_times[-1])
        return {
            "start": pose_at(self.demo, t0),
            "goal": np.array(self.demo.goal, dtype=float),
            "time_limit": self.config.time_factor * (t1 - t0) + self.config.time_margin,
        }

    def _config(self, leg, trial: int) -> RunConfig:
        return RunConfig(
            time_limit=leg["time_limit"], jitter=self.config.jitter, seed=self.config.seed * 1000 + trial
        )

    def _run(self, leg, trial, params=None, model=None):
        sim = Simulator(self.world, self.robot)
        if model is not None:
            from appld.native.deploy import run_model

            r = run_model(sim, model, leg["start"], leg["goal"], self._config(leg, trial))
        else:
            r = sim.run(
                LocalPlanner(params, kind=self.kind, robot=self.robot),
                leg["start"],
                leg["goal"],
                self._config(leg, trial),
            )
        return {"outcome": r.outcome, "time": float(r.time)}

    def choose(self, candidates, leg, pool, bar=None) -> dict:
        """Drives `candidates` ((loss, θ), in `distinct_candidates`' order) in order and
        stops at the first that succeeds in every trial. Returns the chosen index (None
        when none succeeded everywhere) and every tried candidate's trials."""
        tried = []
        for loss, params in candidates:
            runs = list(pool.map(lambda t, p=params: self._run(leg, t, p), range(self.config.trials)))
            if bar is not None:
                bar.update(len(runs))
            successes = sum(r["outcome"] == "success" for r in runs)
            tried.append({"loss": loss, "params": params, "successes": successes, "runs": runs})
            if successes == self.config.trials:
                break
        full = [i for i, c in enumerate(tried) if c["successes"] == self.config.trials]
        return {"chosen": full[0] if full else None, "tried": tried}

    def drive_model(self, model, pool) -> dict:
        leg = self.course()
        runs = list(pool.map(lambda t: self._run(leg, t, model=model), range(self.config.trials)))
        return {
            "trials": len(runs),
            "successes": sum(r["outcome"] == "success" for r in runs),
            "runs": runs,
            "time_limit": leg["time_limit"],
        }


def validate_contexts(
    demos, kind, searches, members, config: ValidationConfig, *, workers=None, progress=None, robot=None
):
    """Per context k (its search result `searches[k]` with an archive, where it occurred
    `members[k]` as (demonstration index, (t0, t1))): the validated choice, driven on the
    leg of its first segment. `demos` is one demonstration or a list. Returns (chosen θ
    per context, report, the validators by demonstration index)."""
    demos = list(demos) if isinstance(demos, (list, tuple)) else [demos]
    validators = {}

    def validator(i):
        if i not in validators:
            validators[i] = Validator(demos[i], kind, config, workers, robot)
        return validators[i]

    started = time.perf_counter()
    total = len(searches) * config.candidates * config.trials
    bar = progress_bar(total, "validating in closed loop", progress, unit="run")
    chosen, contexts = [], []
    workers = workers or max(1, os.cpu_count() or 1)
    try:
        legs = []
        for search, where in zip(searches, members):
            # The search's best θ is always the first candidate, even if the archive is
            # empty or lists another θ of the same loss first.
            candidates = distinct_candidates(
                [(search.loss, dict(search.params))] + list(search.archive),
                kind,
                config.candidates,
                config.min_distance,
                robot,
            )
            i, segment = where[0]
            legs.append((search, i, segment, validator(i).leg(segment), candidates))
        # The contexts are checked side by side, their trials on one pool, so that the
        # workers stay busy when a context's trials do not divide among them; each
        # context still tries its candidates in order, so the outcome is the same.
        with (
            ThreadPoolExecutor(max_workers=workers) as pool,
            ThreadPoolExecutor(max_workers=max(1, len(legs))) as per_context,
        ):
            results = [
                per_context.submit(validator(i).choose, candidates, leg, pool, bar)
                for _, i, _, leg, candidates in legs
            ]
            for (search, i, segment, leg, _), future in zip(legs, results):
                result = future.result()
                tried = result["tried"]
                if bar is not None:  # the candidates not needed count as done
                    bar.update((config.candidates - len(tried)) * config.trials)
                if result["chosen"] is None:
                    # None got through every trial: keep the most successful, the earliest
                    # candidate among equals (the search's best when none succeeded at all).
                    pick = max(range(len(tried)), key=lambda j: (tried[j]["successes"], -j))
                else:
                    pick = result["chosen"]
                chosen.append(tried[pick])
                contexts.append(
                    {
                        "demo": int(i),
                        "segment": list(segment),
                        "start": leg["start"].tolist(),
                        "goal": leg["goal"].tolist(),
                        "time_limit": leg["time_limit"],
                        "validated": result["chosen"] is not None,
                        "chosen": pick,
                        "chosen_loss": tried[pick]["loss"],
                        "best_loss": tried[0]["loss"],
                        "search_params": dict(search.params),
                        "successes": tried[pick]["successes"],
                        "trials": config.trials,
                        "best_success_rate": tried[pick]["successes"] / config.trials,
                        "candidates_tried": len(tried),
                        "tried": [
                            {
                                "loss": c["loss"],
                                "successes": c["successes"],
                                "outcomes": [r["outcome"] for r in c["runs"]],
                                "times": [r["time"] for r in c["runs"]],
                            }
                            for c in tried
                        ],
                    }
                )
        first = validator(0)
        return (
            [c["params"] for c in chosen],
            {
                "world": first.source,
                "robot": first.robot.name,
                "config": {k: getattr(config, k) for k in config.__dataclass_fields__},
                "contexts": contexts,
                "wall_time": time.perf_counter() - started,
            },
            [validator(i) for i in range(len(demos))],
        )
    finally:
        if bar is not None:
            bar.close()


def validate_course(validators, model) -> dict:
    """Every demonstrated route (one validator per demonstration) driven by `model`'s
    adaptive planner, `trials` times each."""
    started = time.perf_counter()
    runs, limits = [], []
    workers = max(v.workers for v in validators)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        for i, v in enumerate(validators):
            result = v.drive_model(model, pool)
            runs += [{**r, "demo": i} for r in result["runs"]]
            limits.append(result["time_limit"])
    return {
        "trials": len(runs),
        "successes": sum(r["outcome"] == "success" for r in runs),
        "runs": runs,
        "time_limit": limits[0] if len(limits) == 1 else limits,
        "wall_time": time.perf_counter() - started,
    }
