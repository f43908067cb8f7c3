"""Closed-loop evaluation, the paper's Table III: each parameter policy drives the
simulated robot through every region of a world (from the region's start to its goal,
as the paper timed each context) and through the whole course, for N trials with
seeded sensor noise and compute jitter.

Policies: "DEFAULT" (the planner's defaults), a fixed θ (e.g. the model's no-context
parameters), or a tuned model switching θ online through the C++ adaptive planner.
Per region the report gives the BC loss on the demonstration's stretch of that region
(mean ± std over trials, the jitter seeded per trial), the traversal time (mean ± std,
a failed trial — collision, stuck, timeout — counted as `penalty` seconds and the
figure marked with *), the failure count, and the demonstrator's own time.
"""

from __future__ import annotations

import csv
import json
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from appld.learn.replay import bc_loss, pieces_bc_loss
from appld.native.planning import LocalPlanner, planner_spec
from appld.native.simulator import RunConfig, Simulator

PENALTY = 60.0


def trial_seed(seed: int, trial: int) -> int:
    """The seed of closed-loop trial `trial` of an evaluation seeded `seed` (LiDAR noise and
    compute jitter): the same trial gets the same seed in every cell, so policies are
    compared on the same noise."""
    return seed * 1000 + trial


@dataclass
class Cell:
    """One policy in one region (or the whole course)."""

    policy: str
    region: str
    times: list = field(default_factory=list)  # per trial, failures at the penalty
    outcomes: list = field(default_factory=list)
    losses: list = field(default_factory=list)  # per trial (empty for the demonstrator)

    @property
    def failures(self) -> int:
        return sum(o != "success" for o in self.outcomes)

    def summary(self) -> dict:
        out = {
            "policy": self.policy,
            "region": self.region,
            "trials": len(self.times),
            "failures": self.failures,
            "outcomes": list(self.outcomes),
            "time_mean": float(np.mean(self.times)) if self.times else None,
            "time_std": float(np.std(self.times)) if self.times else None,
            "loss_mean": float(np.mean(self.losses)) if self.losses else None,
            "loss_std": float(np.std(self.losses)) if self.losses else None,
        }
        return out


@dataclass
class Evaluation:
    world: str
    planner: str
    trials: int
    penalty: float
    cells: list

    def table(self) -> str:
        """The paper's Table III."""
        lines = []
        regions = list(dict.fromkeys(c.region for c in self.cells))
        for r in regions:
            lines.append(f"({r})")
            lines.append(f"  {'':18s} {'BC loss':>20s} {'time (s)':>18s} {'failures':>9s}")
            for c in (c for c in self.cells if c.region == r):
                s = c.summary()
                loss = "N/A" if s["loss_mean"] is None else f"{s['loss_mean']:.4f}±{s['loss_std']:.4f}"
                star = "*" if c.failures else ""
                time = (
                    f"{star}{s['time_mean']:.2f}±{s['time_std']:.2f}"
                    if c.policy != "Demonstration"
                    else f"{s['time_mean']:.2f}"
                )
                fails = "" if c.policy == "Demonstration" else f"{c.failures}/{len(c.times)}"
                lines.append(f"  {c.policy:18s} {loss:>20s} {time:>18s} {fails:>9s}")
        lines.append(
            f"(* = at least one failed trial; a failure counts as {self.penalty:.0f} s in a region "
            f"and as the time limit on the whole course)"
        )
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {
            "world": self.world,
            "planner": self.planner,
            "trials": self.trials,
            "penalty": self.penalty,
            "cells": [c.summary() for c in self.cells],
        }

    def write(self, directory, stem="evaluation") -> tuple:
        os.makedirs(directory, exist_ok=True)
        jpath = os.path.join(directory, f"{stem}.json")
        cpath = os.path.join(directory, f"{stem}.csv")
        with open(jpath, "w") as f:
            json.dump(self.to_dict(), f, indent=1)
        with open(cpath, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(
                ["region", "policy", "trials", "failures", "time_mean", "time_std", "loss_mean", "loss_std"]
            )
            for c in self.cells:
                s = c.summary()
                w.writerow(
                    [
                        c.region,
                        c.policy,
                        s["trials"],
                        s["failures"],
                        s["time_mean"],
                        s["time_std"],
                        s["loss_mean"],
                        s["loss_std"],
                    ]
                )
        return jpath, cpath


def _policy_params(policy, model):
    """(label, kind of policy, fixed θ or None)."""
    if isinstance(policy, str):
        if policy == "DEFAULT":
            return policy, "fixed", None
        if policy == "NO CONTEXT":
            if model is None:
                raise ValueError("the NO CONTEXT policy needs a model")
            return policy, "fixed", model.no_context["params"]
        if policy == "APPLD":
            if model is None:
                raise ValueError("the APPLD policy needs a model")
            return policy, "model", None
        raise ValueError(f"unknown policy {policy!r} (DEFAULT, NO CONTEXT, APPLD, or (label, θ))")
    label, params = policy
    return str(label), "fixed", params


def _region_loss(demo, kind, policy_kind, params, model, span, seed, jitter):
    """BC loss of a policy on the demonstration's stretch `span`; a model uses, on each
    piece of the span, the θ of the context whose segment covers it."""
    if policy_kind == "fixed":
        return bc_loss(demo, kind, params, span, jitter=jitter, seed=seed)
    pieces = [
        (c.params, (max(a, span[0]), min(b, span[1])))
        for c in model.contexts
        for a, b in c.segments
        if min(b, span[1]) > max(a, span[0])
    ]
    if not pieces:
        raise ValueError(f"the model's segments do not cover {span}")
    return pieces_bc_loss(demo, kind, pieces, jitter=jitter, seed=seed)


def evaluate(
    world_spec,
    policies,
    *,
    model=None,
    model_path=None,
    demo=None,
    trials: int = 10,
    seed: int = 0,
    planner: str | None = None,
    jitter: float = 0.1,
    penalty: float = PENALTY,
    course_time_limit: float = 180.0,
    regions: bool = True,
    course: bool = True,
    workers: int | None = None,
    progress: bool | None = None,
) -> Evaluation:
    """Runs every policy in every region of `world_spec` (and the whole course) for
    `trials` trials. `policies` lists "DEFAULT", "NO CONTEXT", "APPLD" (these two need
    `model`, and APPLD its file `model_path` for the C++ deployment) or (label, θ)
    pairs. With `demo` (a demonstration with region labels) the report adds BC losses
    and the demonstrator's times."""
    from appld.sim import region_spans

    if not isinstance(trials, int) or trials < 1:
        raise ValueError(f"trials must be a positive integer, got {trials!r}")
    kind = planner or (
        model.planner if model is not None else ("eband" if world_spec.robot == "bwibot" else "dwa")
    )
    # A model drives its own robot (planner footprint and simulated body); else the world's.
    robot = model.robot if model is not None else None
    planner_spec(kind, robot)
    resolved = [_policy_params(p, model) for p in policies]
    if any(k == "model" for _, k, _ in resolved) and model_path is None:
        raise ValueError("the APPLD policy needs model_path (the saved model file) for the C++ deployment")
    spans = region_spans(demo) if demo is not None and demo.region_labels is not None else {}
    legs = []
    if regions:
        legs += [(r.name, r.start, r.goal, penalty, r.name) for r in world_spec.regions]
    if course:
        legs.append(("whole course", world_spec.start, world_spec.goal, course_time_limit, None))

    jobs = [(li, pi, t) for li in range(len(legs)) for pi in range(len(resolved)) for t in range(trials)]

    def run(job):
        li, pi, t = job
        _name, start, goal, limit, _ = legs[li]
        _label, pkind, params = resolved[pi]
        sim = Simulator(world_spec, robot)
        config = RunConfig(time_limit=limit, jitter=jitter, seed=trial_seed(seed, t))
        if pkind == "model":
            from appld.native.deploy import run_model

            result = run_model(sim, model_path, start, goal, config)
        else:
            result = sim.run(LocalPlanner(params, kind=kind, robot=robot), start, goal, config)
        return result

    bar = None
    if progress or (progress is None and __import__("sys").stderr.isatty()):
        from tqdm import tqdm

        bar = tqdm(total=len(jobs), desc=f"evaluating in {world_spec.name}", unit="run", leave=False)
    results = {}
    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        for job, r in zip(jobs, pool.map(run, jobs)):
            results[job] = r
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()

    cells = []
    for li, (name, _start, _goal, limit, region) in enumerate(legs):
        if region in spans or (region is None and demo is not None):
            demo_time = (spans[region][1] - spans[region][0]) if region in spans else demo.duration
            cells.append(Cell("Demonstration", name, [demo_time], ["success"], []))
        for pi, (label, pkind, params) in enumerate(resolved):
            cell = Cell(label, name)
            for t in range(trials):
                r = results[(li, pi, t)]
                cell.outcomes.append(r.outcome)
                cell.times.append(r.time if r.success else limit)
                if demo is not None and (region in spans or region is None):
                    span = (
                        spans[region]
                        if region is not None
                        else (demo.scan_times[0], demo.cmd_times[-1] + 1e-6)
                    )
                    cell.losses.append(
                        _region_loss(demo, kind, pkind, params, model, span, trial_seed(seed, t), jitter)
                    )
            cells.append(cell)
    return Evaluation(world_spec.name, kind, trials, penalty, cells)
