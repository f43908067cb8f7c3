"""Parameter learning: CMA-ES over a planner's parameter space with the BC loss as
objective (the paper's Algorithm 1, line 7).

The search runs in the unit box: each parameter is mapped linearly from its bounds
(read from the C++ spec) to [0, 1], CMA-ES starts at the box's midpoint as the paper
does with σ0 relative to the box, and integer parameters are rounded to integers before
evaluation (and marked as integer variables for pycma). Each generation's candidates
are evaluated in parallel threads, one planner handle per thread over the shared replay
cache; the loss of a candidate does not depend on which thread evaluates it, so a seed
gives the same result for any number of workers. Identical rounded candidates are
evaluated once.
"""

from __future__ import annotations

import math
import os
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import cma
import numpy as np

from appld.learn.replay import bc_loss, replay_cache
from appld.native.planning import LocalPlanner, param_vector, planner_spec

_RESTART_SEED_STRIDE = 1009
"""pycma's seed of restart r under seed s is s·1009 + r + 1: distinct for every (s, r) with
r < 1009, and never 0 (which pycma reads as "seed from the clock")."""


@dataclass(frozen=True)
class OptimizeResult:
    """Best parameters found (name → value), their loss, and the search's record:
    `curve` holds (distinct evaluations so far, best loss so far) after the warm starts
    and after every generation, `runs` the number of CMA-ES runs (the first and its
    restarts), and `archive` the best `archive_size` distinct evaluated θs as (loss,
    params) pairs, lowest loss first (ties in the order of θ, so any number of workers
    gives the same archive): closed-loop validation picks its candidates from it.
    `worst_loss` is the highest loss evaluated: equal to `loss`, the loss did not
    change with θ anywhere the search looked."""

    params: dict
    loss: float
    evaluations: int
    generations: int
    curve: list = field(default_factory=list)
    runs: int = 0
    wall_time: float = 0.0
    archive: list = field(default_factory=list)
    worst_loss: float = math.nan


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


class _Objective:
    """The BC loss of a unit-box point, evaluated on one or more stretches of one or more
    demonstrations: `pieces` lists (demonstration, (t0, t1) or None for all of it)."""

    def __init__(self, pieces, kind, epsilon, weights, robot=None):
        self.pieces, self.kind, self.robot = pieces, kind, robot
        self.epsilon, self.weights = epsilon, weights
        self.spec = planner_spec(kind, robot)
        self.lower = np.array([p.lower for p in self.spec])
        self.upper = np.array([p.upper for p in self.spec])
        self.integer = np.array([p.integer for p in self.spec])
        self._local = threading.local()
        self._memo: dict = {}
        self._memo_lock = threading.Lock()
        counts = [len(d.cmd_times) if seg is None else d.command_count(*seg) for d, seg in pieces]
        self.counts = np.array(counts, dtype=float)
        if self.counts.sum() == 0:
            raise ValueError("the segments hold no demonstrated command")
        robot_json = LocalPlanner(kind=kind, robot=robot).robot
        for d, _ in pieces:
            replay_cache(d, kind, robot_json)  # build the shared caches once, before the threads start

    def theta(self, z) -> np.ndarray:
        z = np.clip(np.asarray(z, dtype=float), 0.0, 1.0)
        return self.snap(self.lower + z * (self.upper - self.lower))

    def snap(self, theta) -> np.ndarray:
        """θ inside the bounds, integers rounded (a given θ is evaluated as it is)."""
        x = np.array(theta, dtype=float)
        x[self.integer] = np.round(x[self.integer])
        return np.clip(x, self.lower, self.upper)

    def unit(self, theta) -> np.ndarray:
        return (np.asarray(theta, dtype=float) - self.lower) / (self.upper - self.lower)

    def loss_of_theta(self, theta) -> float:
        key = tuple(float(v) for v in theta)
        with self._memo_lock:
            if key in self._memo:
                return self._memo[key]
        planner = getattr(self._local, "planner", None)
        if planner is None:
            planner = self._local.planner = LocalPlanner(kind=self.kind, robot=self.robot)
        planner.set_params(np.array(key))
        losses = [
            bc_loss(d, planner, None, seg, self.epsilon, self.weights) if n else 0.0
            for (d, seg), n in zip(self.pieces, self.counts)
        ]
        loss = float(np.dot(losses, self.counts) / self.counts.sum())
        with self._memo_lock:
            self._memo[key] = loss
        return loss

    def unseen(self, thetas) -> int:
        """How many distinct candidates among `thetas` have not been evaluated yet."""
        keys = {tuple(float(v) for v in t) for t in thetas}
        with self._memo_lock:
            return sum(k not in self._memo for k in keys)

    @property
    def evaluations(self) -> int:
        return len(self._memo)

    def worst(self) -> float:
        with self._memo_lock:
            return max(self._memo.values(), default=math.nan)

    def best(self, count: int) -> list:
        """The `count` lowest-loss distinct θs evaluated so far, as (loss, θ) pairs."""
        with self._memo_lock:
            items = sorted((loss, theta) for theta, loss in self._memo.items())
        return [(float(loss), np.array(theta)) for loss, theta in items[:count]]


def _pieces(demo, segments) -> list:
    """(demonstration, (t0, t1) or None) for every stretch the loss is taken over."""
    if not isinstance(demo, (list, tuple)):
        if segments is None:
            return [(demo, None)]
        return [(demo, (float(a), float(b))) for a, b in segments]
    if not demo:
        raise ValueError("no demonstration given")
    if segments is None:
        return [(d, None) for d in demo]
    pieces = []
    for k, piece in enumerate(segments):
        try:
            i, a, b = piece
        except (TypeError, ValueError):
            raise ValueError(f"segments[{k}] must be (demonstration index, t0, t1), got {piece!r}") from None
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < len(demo):
            raise ValueError(f"segments[{k}]: demonstration index {i!r} is not in 0..{len(demo) - 1}")
        pieces.append((demo[int(i)], (float(a), float(b))))
    return pieces


def progress_bar(total, desc, enabled, unit="eval"):
    """A tqdm bar on stderr (None when `enabled` is False, or None and stderr is no terminal)."""
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit=unit, leave=False, dynamic_ncols=True)


def _param_dict(spec, theta) -> dict:
    return {p.name: (int(v) if p.integer else float(v)) for p, v in zip(spec, theta)}


def optimize(
    demo,
    planner: str = "dwa",
    segments=None,
    *,
    seed: int = 0,
    workers: int | None = None,
    max_evals: int = 200,
    popsize: int | None = None,
    sigma0: float = 0.3,
    tol: float = 1e-4,
    patience: int = 8,
    restarts: int | None = None,
    starts=(),
    epsilon: float | None = None,
    weights=None,
    progress: bool | None = None,
    label: str = "",
    archive_size: int = 32,
    robot=None,
) -> OptimizeResult:
    """CMA-ES for the parameters of `planner` minimising the BC loss on `segments`
    (a list of (t0, t1); the whole demonstration when None), weighted by each
    segment's number of demonstrated commands. `demo` may be a list of demonstrations:
    `segments` then lists (demonstration index, t0, t1), or None for all of every one.

    The box's midpoint (the paper's start) and every θ in `starts` (name → value mappings
    or full vectors, e.g. the defaults and a solution found elsewhere) are evaluated
    first, and each of these points, best first, centres one CMA-ES run over the
    continuous parameters with the point's own integer sample counts: the sample counts
    make the loss multimodal, and a search that may change them early leaves a good
    start's neighbourhood before it has found its best (on the planted curve, 0.031
    against 0.0096 in 150 evaluations from the defaults). A run ends when pycma stops it
    or when its best loss has not fallen by more than `tol` for `patience` generations;
    these runs share half of the budget. Then runs over every parameter restart from the
    best θ so far with twice the population each time (IPOP). The search ends when
    `max_evals` distinct evaluations are spent (a generation that would exceed it is not
    run), after `restarts` restarts (None: no limit), when the loss reaches 0, or when two
    IPOP runs in a row found nothing better (the loss is flat). The planner runs on
    `robot` (None: the kind's built-in robot), whose space bounds the search."""
    if not isinstance(max_evals, (int, np.integer)) or max_evals < 1:
        raise ValueError(f"max_evals must be a positive integer, got {max_evals!r}")
    if restarts is not None and (not isinstance(restarts, (int, np.integer)) or restarts < 0):
        raise ValueError(f"restarts must be None or an integer >= 0, got {restarts!r}")
    if not 0 < sigma0 <= 1:
        raise ValueError(f"sigma0 is relative to the unit box and must lie in (0, 1], got {sigma0}")
    if not isinstance(patience, (int, np.integer)) or patience < 1:
        raise ValueError(f"patience must be a positive integer, got {patience!r}")
    objective = _Objective(_pieces(demo, segments), planner, epsilon, weights, robot)
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    n = len(objective.spec)
    initial = [objective.theta(np.full(n, 0.5))]
    initial += [objective.snap(param_vector(planner, s, spec=objective.spec)) for s in starts]
    started = time.perf_counter()
    bar = progress_bar(max_evals, label or "tuning", progress)
    best_theta, best_loss, curve, generations, runs = None, math.inf, [], 0, 0

    def evaluate(pool, thetas):
        nonlocal best_theta, best_loss
        before = objective.evaluations
        losses = list(pool.map(objective.loss_of_theta, thetas))
        k = int(np.argmin(losses))
        if losses[k] < best_loss:
            best_loss, best_theta = losses[k], thetas[k]
        curve.append((objective.evaluations, float(best_loss)))
        if bar is not None:
            bar.update(objective.evaluations - before)
            bar.set_postfix(best=f"{best_loss:.4f}")
        return losses

    try:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            first = initial[: max(1, max_evals)]
            first_losses = evaluate(pool, first)
            centres = []
            for i in sorted(range(len(first)), key=lambda i: first_losses[i]):
                if not any(np.array_equal(first[i], c) for c in centres):
                    centres.append(first[i])
            base_pop = popsize or 4 + int(3 * math.log(n))
            flat_runs = 0
            while objective.evaluations < max_evals and best_loss > 0 and flat_runs < 2:
                if restarts is not None and runs > restarts:
                    break
                run_start_loss = best_loss
                opts = {
                    "bounds": [0.0, 1.0],
                    "seed": int(seed) * _RESTART_SEED_STRIDE + runs + 1,
                    "verbose": -9,
                    "tolfun": tol,
                    "tolx": 1e-6,
                    "integer_variables": list(np.flatnonzero(objective.integer)),
                }
                if runs < len(centres):
                    centre, pop = centres[runs], base_pop
                else:
                    centre, pop = best_theta, base_pop * 2 ** (runs - len(centres) + 1)
                x0 = objective.unit(centre)
                # A start's run moves only the continuous parameters (its own sample counts
                # stay): CMA-ES then works in their subspace.
                free = np.flatnonzero(~objective.integer) if runs < len(centres) else np.arange(n)
                if len(free) < 2:  # pycma needs two dimensions
                    free = np.arange(n)
                if len(free) < n:
                    del opts["integer_variables"]

                def full(z, x0=x0, free=free):
                    x = x0.copy()
                    x[free] = z
                    return x

                # A budget smaller than one generation shrinks the generation.
                opts["popsize"] = max(2, min(pop, max_evals - objective.evaluations))
                es = cma.CMAEvolutionStrategy(x0[free], sigma0, opts)
                runs += 1
                spent, stale, run_best = objective.evaluations, 0, math.inf
                # The starts' runs share half the budget (a generation at least), the
                # restarts have the rest.
                cap = max(1, max_evals // (2 * len(centres))) if runs <= len(centres) else max_evals
                while not es.stop() and stale < patience and best_loss > 0:
                    if objective.evaluations - spent >= cap:
                        break
                    zs = es.ask()
                    thetas = [objective.theta(full(z)) for z in zs]
                    if objective.evaluations + objective.unseen(thetas) > max_evals:
                        break
                    losses = evaluate(pool, thetas)
                    es.tell(zs, losses)
                    generations += 1
                    if min(losses) < run_best - tol:
                        run_best, stale = min(losses), 0
                    else:
                        stale += 1
                if objective.evaluations == spent:
                    break  # not even one generation fitted in what is left
                if runs > len(centres):
                    flat_runs = flat_runs + 1 if best_loss >= run_start_loss else 0
    finally:
        if bar is not None:
            bar.close()
    return OptimizeResult(
        _param_dict(objective.spec, best_theta),
        float(best_loss),
        objective.evaluations,
        generations,
        curve,
        runs,
        time.perf_counter() - started,
        [(loss, _param_dict(objective.spec, theta)) for loss, theta in objective.best(archive_size)],
        objective.worst(),
    )
