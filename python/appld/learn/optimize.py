"""Parameter learning: CMA-ES over a planner's parameter space with the BC loss as
objective (the paper's Algorithm 1, line 7).

The search runs in the unit box: each parameter is mapped linearly from its bounds
(read from the C++ spec) to [0, 1], CMA-ES starts at the box's midpoint as the paper
does with σ0 relative to the box, and integer parameters are rounded to integers before
evaluation (and marked as integer variables for pycma). Candidates are evaluated in
parallel threads, one planner handle per thread over the shared replay cache, and
several searches (`optimize_all`: a tune's contexts) share one pool, so that a slow
candidate of one search does not idle the other workers. The loss of a candidate does
not depend on which thread evaluates it, and each search sees only its own losses and
draws from its own random state, so a seed gives the same result for any number of
workers. Identical rounded candidates are evaluated once.
"""

from __future__ import annotations

import contextlib
import heapq
import itertools
import math
import os
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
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
    restarts), and `archive` the best `archive_size` distinct evaluated θs and the best
    θ of every other combination of integer parameter values the search evaluated, as
    (loss, params) pairs, lowest loss first (ties in the order of θ, so any number of
    workers gives the same archive): closed-loop validation picks its candidates from it.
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


class _Space:
    """A search's parameter space (`spec`: the planner's parameter specs) and the memo of
    its evaluated θs; `loss(θ)` is the objective (a subclass's)."""

    def __init__(self, spec):
        self.spec = spec
        self.lower = np.array([p.lower for p in self.spec], dtype=float)
        self.upper = np.array([p.upper for p in self.spec], dtype=float)
        self.integer = np.array([p.integer for p in self.spec], dtype=bool)
        self._memo: dict = {}
        self._memo_lock = threading.Lock()

    def loss(self, theta: np.ndarray) -> float:
        raise NotImplementedError

    def theta(self, z) -> np.ndarray:
        z = np.clip(np.asarray(z, dtype=float), 0.0, 1.0)
        return self.snap(self.lower + z * (self.upper - self.lower))

    def snap(self, theta) -> np.ndarray:
        """θ inside the bounds, integers rounded (a given θ is evaluated as it is)."""
        x = np.array(theta, dtype=float)
        x[self.integer] = np.round(x[self.integer])
        return np.clip(x, self.lower, self.upper)

    def nearer_bound(self, theta) -> np.ndarray:
        """Each parameter's bound nearer to its value in θ (the lower one at mid-range)."""
        theta = np.asarray(theta, dtype=float)
        return np.where(theta - self.lower <= self.upper - theta, self.lower, self.upper)

    def unit(self, theta) -> np.ndarray:
        return (np.asarray(theta, dtype=float) - self.lower) / (self.upper - self.lower)

    def unknown(self, keys) -> list:
        """The distinct keys (see `_key`) among `keys` not evaluated yet, in order."""
        with self._memo_lock:
            return list(dict.fromkeys(k for k in keys if k not in self._memo))

    def known(self, keys) -> list:
        with self._memo_lock:
            return [self._memo[k] for k in keys]

    def loss_of_theta(self, theta) -> float:
        return self.loss_of_key(_key(theta))

    def loss_of_key(self, key) -> float:
        with self._memo_lock:
            if key in self._memo:
                return self._memo[key]
        loss = float(self.loss(np.array(key)))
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

    def archive(self, count: int) -> list:
        """The `count` lowest-loss distinct θs evaluated so far and, beyond them, the
        lowest-loss θ of every other combination of the integer parameters evaluated, as
        (loss, θ) pairs, lowest loss first (ties in the order of θ): a converged search's
        best θs all share one combination of sample counts, and the closed-loop check
        needs the best of the others too."""
        with self._memo_lock:
            items = sorted((loss, theta) for theta, loss in self._memo.items())
        taken = items[:count]
        lattices = {_lattice(theta, self.integer) for _, theta in taken}
        for loss, theta in items[count:]:
            lattice = _lattice(theta, self.integer)
            if lattice not in lattices:
                lattices.add(lattice)
                taken.append((loss, theta))
        return [(float(loss), np.array(theta)) for loss, theta in taken]


class _Objective(_Space):
    """The BC loss of a θ, evaluated on one or more stretches of one or more
    demonstrations: `pieces` lists (demonstration, (t0, t1) or None for all of it)."""

    def __init__(self, pieces, kind, epsilon, weights, robot=None):
        super().__init__(planner_spec(kind, robot))
        self.pieces, self.kind, self.robot = pieces, kind, robot
        self.epsilon, self.weights = epsilon, weights
        self._local = threading.local()
        counts = [len(d.cmd_times) if seg is None else d.command_count(*seg) for d, seg in pieces]
        self.counts = np.array(counts, dtype=float)
        if self.counts.sum() == 0:
            raise ValueError("the segments hold no demonstrated command")
        robot_json = LocalPlanner(kind=kind, robot=robot).robot
        for d, _ in pieces:
            replay_cache(d, kind, robot_json)  # build the shared caches once, before the threads start

    def loss(self, theta):
        planner = getattr(self._local, "planner", None)
        if planner is None:
            planner = self._local.planner = LocalPlanner(kind=self.kind, robot=self.robot)
        planner.set_params(theta)
        losses = [
            bc_loss(d, planner, None, seg, self.epsilon, self.weights) if n else 0.0
            for (d, seg), n in zip(self.pieces, self.counts)
        ]
        return float(np.dot(losses, self.counts) / self.counts.sum())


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


class After:
    """A start that is another search's answer: the parameters found by search `index` of
    the same `optimize_all` call. The search that needs it evaluates its other starts,
    then waits for that search to end (which depends on nothing but that search's own
    inputs, so the result does not depend on the scheduling)."""

    def __init__(self, index: int):
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or index < 0:
            raise ValueError(f"After needs a search index >= 0, got {index!r}")
        self.index = int(index)

    def __repr__(self):
        return f"After({self.index})"


def optimize(
    demo, planner: str = "dwa", segments=None, *, workers: int | None = None, **kwargs
) -> OptimizeResult:
    """CMA-ES for the parameters of `planner` minimising the BC loss on `segments`
    (a list of (t0, t1); the whole demonstration when None), weighted by each
    segment's number of demonstrated commands. `demo` may be a list of demonstrations:
    `segments` then lists (demonstration index, t0, t1), or None for all of every one.
    The other keywords are `_search`'s (seed, max_evals, popsize, sigma0, tol, patience,
    restarts, starts, epsilon, weights, progress, label, archive_size, robot); see there.
    Evaluations run on `workers` threads (None: one per core)."""
    return optimize_all([dict(kwargs, demo=demo, planner=planner, segments=segments)], workers=workers)[0]


def optimize_all(jobs, *, workers: int | None = None) -> list:
    """Several independent searches on one pool of `workers` threads: `jobs` lists the
    keyword arguments of `optimize` (demo, planner, segments, seed, max_evals, …) per
    search; a start may be `After(i)`, the answer of search i. A worker takes the next
    candidate of whichever search has one waiting (searches earlier in `jobs` first), so
    a slow candidate of one search does not leave the other workers idle while the rest
    of its generation is done. Each search sees only its own losses, in the order it
    asked for them: the results do not depend on `workers` or on timing. Returns the
    OptimizeResults in the order of `jobs`."""
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    searches = [_Search(**job) for job in jobs]
    for i, s in enumerate(searches):
        for start in s.starts:
            if isinstance(start, After) and not (start.index < len(searches) and start.index != i):
                raise ValueError(f"search {i}: {start!r} names no other search of the {len(searches)}")
    return _drive(searches, workers)


def _drive(searches, workers) -> list:
    """Runs the searches' generators to their ends, evaluating the candidates they ask
    for on `workers` threads, at most `workers` evaluations in flight (so the lowest
    index's candidates go first whenever a worker frees up)."""
    results = [None] * len(searches)
    gens = [s.run() for s in searches]
    waiting = {}  # search → the search whose result it waits for
    batches = {}  # search → (its keys in order, keys still to evaluate)
    ready = []  # heap of (search, order, key) to evaluate
    inflight = {}
    order = itertools.count()

    def advance(i, value):
        while True:
            try:
                request = gens[i].send(value)
            except StopIteration as stop:
                results[i] = stop.value
                for j in [j for j, k in waiting.items() if k == i]:
                    del waiting[j]
                    advance(j, results[i].params)
                return
            if isinstance(request, After):
                if results[request.index] is None:
                    waiting[i] = request.index
                    return
                value = results[request.index].params
                continue
            keys = [_key(t) for t in request]
            todo = searches[i].objective.unknown(keys)
            if not todo:
                value = searches[i].objective.known(keys)
                continue
            batches[i] = (keys, set(todo))
            for key in todo:
                heapq.heappush(ready, (i, next(order), key))
            return

    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        for i in range(len(gens)):
            advance(i, None)
        while ready or inflight:
            while ready and len(inflight) < workers:
                i, _, key = heapq.heappop(ready)
                inflight[pool.submit(searches[i].objective.loss_of_key, key)] = (i, key)
            done, _ = wait(list(inflight), return_when=FIRST_COMPLETED)
            for future in sorted(done, key=lambda f: inflight[f]):
                i, key = inflight.pop(future)
                future.result()  # raises the evaluation's error, if any
                keys, todo = batches[i]
                todo.discard(key)
                if not todo:
                    del batches[i]
                    advance(i, searches[i].objective.known(keys))
        if waiting:
            raise ValueError(f"searches {sorted(waiting)} wait for each other's results")
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        for g in gens:
            g.close()
    return results


def _key(theta) -> tuple:
    return tuple(float(v) for v in theta)


def _lattice(theta, integer) -> tuple:
    """The integer parameters' values of θ (`integer`: which parameters are integers)."""
    return tuple(v for v, i in zip(theta, integer) if i)


class _Search:
    """One search's inputs, checked, and its generator (`run`)."""

    def __init__(
        self,
        demo,
        planner: str = "dwa",
        segments=None,
        *,
        seed: int = 0,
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
        start_share: float = 0.4,
        start_sigma: float | None = 0.15,
        start_runs: int | None = 2,
        polish_share: float = 0.5,
        polish_step: float = 0.1,
        ipop: bool = True,
    ):
        """The box's midpoint (the paper's start) and every θ in `starts` (name → value
        mappings, full vectors or `After(i)`, e.g. the defaults and a solution found
        elsewhere) are evaluated first, and each of the `start_runs` best of these points
        (None: all) centres one CMA-ES run (σ `start_sigma`, None: `sigma0`) over the
        continuous parameters with the point's own integer sample counts: the sample
        counts make the loss multimodal, and a search that may change them early leaves a
        good start's neighbourhood before it has found its best. These runs share
        `start_share` of the budget. A run ends when pycma stops it or when its best loss
        has not fallen by more than `tol` for `patience` generations. Then, while
        `1 - polish_share` of the budget lasts, runs over every parameter (σ `sigma0`)
        restart from the best θ so far with twice the population each time (IPOP; `ipop`
        False skips them), and a compass search polishes the best θ with the rest: each
        poll tries every parameter one step up and down (`polish_step` of its range at
        first, integers by whole counts), moves to the best improvement, and halves the
        steps when there is none (on the planted maze demonstration at 120 evaluations
        the integer sample counts of the obstacle field were found only so). The search
        ends when `max_evals` distinct evaluations are spent (a generation that would
        exceed it is not run), after `restarts` restarts (None: no limit), when the loss
        reaches 0, when two IPOP runs in a row found nothing better (the loss is flat)
        and the polish has converged. The planner runs on `robot` (None: the kind's
        built-in robot), whose space bounds the search."""
        if not isinstance(max_evals, (int, np.integer)) or max_evals < 1:
            raise ValueError(f"max_evals must be a positive integer, got {max_evals!r}")
        if restarts is not None and (not isinstance(restarts, (int, np.integer)) or restarts < 0):
            raise ValueError(f"restarts must be None or an integer >= 0, got {restarts!r}")
        if not 0 < sigma0 <= 1:
            raise ValueError(f"sigma0 is relative to the unit box and must lie in (0, 1], got {sigma0}")
        if not isinstance(patience, (int, np.integer)) or patience < 1:
            raise ValueError(f"patience must be a positive integer, got {patience!r}")
        for name, value in (("start_share", start_share), ("polish_share", polish_share)):
            if not 0 <= value <= 1:
                raise ValueError(f"{name} is a fraction of the budget and must lie in [0, 1], got {value}")
        if start_sigma is not None and not 0 < start_sigma <= 1:
            raise ValueError(f"start_sigma must be None or lie in (0, 1], got {start_sigma}")
        if not 0 < polish_step <= 1:
            raise ValueError(
                f"polish_step is relative to each range and must lie in (0, 1], got {polish_step}"
            )
        if start_runs is not None and (
            isinstance(start_runs, bool) or not isinstance(start_runs, (int, np.integer)) or start_runs < 0
        ):
            raise ValueError(f"start_runs must be None or an integer >= 0, got {start_runs!r}")
        # (A _Space stands for the demonstration in tests: a synthetic objective.)
        if isinstance(demo, _Space):
            self.objective = demo
        else:
            self.objective = _Objective(_pieces(demo, segments), planner, epsilon, weights, robot)
        self.planner = planner
        self.starts = [
            s
            if isinstance(s, After)
            else self.objective.snap(param_vector(planner, s, spec=self.objective.spec))
            for s in starts
        ]
        self.seed, self.max_evals, self.popsize, self.sigma0 = seed, max_evals, popsize, sigma0
        self.tol, self.patience, self.restarts = tol, patience, restarts
        self.progress, self.label, self.archive_size = progress, label, archive_size
        self.start_share, self.start_sigma, self.start_runs = start_share, start_sigma, start_runs
        self.polish_share, self.polish_step, self.ipop = polish_share, polish_step, ipop
        self._state = None  # numpy's global random state while this search's pycma runs

    @contextlib.contextmanager
    def _random(self):
        """pycma draws from numpy's global generator (and seeds it when a run starts):
        while the searches interleave, each one's draws come from its own state, so its
        stream does not depend on what the others drew in between."""
        outer = np.random.get_state()
        if self._state is not None:
            np.random.set_state(self._state)
        try:
            yield
        finally:
            self._state = np.random.get_state()
            np.random.set_state(outer)

    def _polish(self, best, evaluate, curve, limit):
        """Compass search around the incumbent until `limit` evaluations: each poll tries
        every parameter one step up and one step down (integers by whole counts); a
        parameter whose step improved on the incumbent doubles its step, the others halve
        theirs; the incumbent moves to the best θ seen, which includes, when several
        parameters improved, all their improving steps taken together. A poll that
        improves nothing but finds a continuous parameter flat (both its steps score the
        incumbent's loss exactly: it does nothing there, e.g. the inflation radius while
        occdist_scale is 0) moves the centre along that plateau to the parameter's nearer
        bound, when that scores the same too, and polls there: a parameter that does
        nothing where the search converged can matter once another one moves, and the
        optimum may lie at a bound (on the planted maze demonstration the obstacle
        field's is at the thinnest inflation, reached so). Each parameter moves so at most
        once; the result is still the best θ seen. Before the first poll, the continuous
        parameters within 2 % of their range of a bound (CMA-ES leaves them near, not at,
        the bound it presses against) are put on it, and when that scores the same the
        polish starts there. It ends when a poll at the smallest steps improves nothing and
        nothing is left to move."""
        objective = self.objective
        n = len(objective.spec)
        span = objective.upper - objective.lower
        step = np.where(
            objective.integer, np.maximum(1.0, np.round(self.polish_step * span)), self.polish_step * span
        )
        floor = np.where(objective.integer, 1.0, 1e-3 * span)
        ceiling = np.where(objective.integer, span, 0.25 * span)
        plateau = None  # (θ, loss): the centre after a move along a plateau
        plateau_step = step
        moved = set()
        theta, loss = best()
        near = ~objective.integer & (
            np.minimum(theta - objective.lower, objective.upper - theta) < 0.02 * span
        )
        if loss > 0 and near.any() and objective.evaluations < limit:
            snapped = theta.copy()
            snapped[near] = objective.nearer_bound(theta)[near]
            if objective.unseen([snapped]):
                (value,) = yield from evaluate([snapped])
                if value == loss:
                    plateau, plateau_step = (snapped, loss), step.copy()
        while objective.evaluations < limit:
            theta, loss = plateau if plateau is not None else best()
            if loss <= 0:
                return
            cands = []
            for d in range(n):
                for sign in (1.0, -1.0):
                    t = theta.copy()
                    t[d] += sign * step[d]
                    t = objective.snap(t)
                    if not np.array_equal(t, theta) and not any(np.array_equal(t, c) for _, c in cands):
                        cands.append((d, t))
            # A θ evaluated before is no better than the incumbent, the best of them all.
            todo = [c for c in cands if objective.unseen([c[1]])][: limit - objective.evaluations]
            if todo:
                yield from evaluate([t for _, t in todo])
            known = [c for c in cands if not objective.unseen([c[1]])]
            values = objective.known([_key(t) for _, t in known])
            better, scores = {}, {}
            for (d, t), value in zip(known, values):
                scores.setdefault(d, []).append(value)
                if value < loss and (d not in better or value < better[d][0]):
                    better[d] = (value, t)
            if plateau is not None and not better:
                # Nothing better next to the plateau's end: back to the incumbent, with
                # the steps it had.
                plateau, step = None, plateau_step
                curve.append((objective.evaluations, float(best()[1])))
                continue
            plateau = None
            smallest = np.all(step <= floor)
            improved = np.zeros(n, dtype=bool)
            improved[list(better)] = True
            halved = np.where(objective.integer, np.floor(step / 2), step / 2)
            step = np.clip(np.where(improved, step * 2, halved), floor, ceiling)
            if len(better) > 1 and objective.evaluations < limit:
                joint = theta.copy()
                for d, (_, t) in better.items():
                    joint[d] = t[d]
                joint = objective.snap(joint)
                if objective.unseen([joint]):
                    yield from evaluate([joint])
            flat = [
                d
                for d in range(n)
                if not objective.integer[d]
                and d not in moved
                and len(scores.get(d, [])) == 2
                and all(v == loss for v in scores[d])
            ]
            centre, level = best()
            moves = []
            for d in flat:
                t = centre.copy()
                t[d] = objective.nearer_bound(centre)[d]
                if objective.unseen([t]):
                    moves.append((d, t))
            moves = moves[: limit - objective.evaluations]
            moved.update(flat)
            if moves:
                values = yield from evaluate([t for _, t in moves])
                same = [t for (_, t), v in zip(moves, values) if v == level]
                if best()[1] < level:
                    plateau = None
                elif same:
                    plateau, plateau_step = (same[0], level), step.copy()
            elif not better and smallest:
                return
            curve.append((objective.evaluations, float(best()[1])))

    def run(self):
        """The search as a generator: yields a list of θs to evaluate (and receives their
        losses, in order) or an `After` (and receives that search's parameters); returns
        the OptimizeResult."""
        objective, max_evals, seed, sigma0, tol = (
            self.objective,
            self.max_evals,
            self.seed,
            self.sigma0,
            self.tol,
        )
        patience, restarts = self.patience, self.restarts
        n = len(objective.spec)
        started = time.perf_counter()
        bar = progress_bar(max_evals, self.label or "tuning", self.progress)
        best_theta, best_loss, curve, generations, runs = None, math.inf, [], 0, 0

        def best():
            return best_theta, best_loss

        def evaluate(thetas):
            nonlocal best_theta, best_loss
            before = objective.evaluations
            losses = yield thetas
            k = int(np.argmin(losses))
            if losses[k] < best_loss:
                best_loss, best_theta = losses[k], thetas[k]
            if bar is not None:
                bar.update(objective.evaluations - before)
                bar.set_postfix(best=f"{best_loss:.4f}")
            return losses

        try:
            # The midpoint and the given starts, as many as the budget allows; those that
            # wait for another search are evaluated after the others.
            slots = [objective.theta(np.full(n, 0.5))] + list(self.starts[: max(0, max_evals - 1)])
            losses = yield from evaluate([t for t in slots if not isinstance(t, After)])
            loss_of = dict(zip([i for i, t in enumerate(slots) if not isinstance(t, After)], losses))
            for i, s in enumerate(slots):
                if isinstance(s, After):
                    slots[i] = objective.snap(param_vector(self.planner, (yield s), spec=objective.spec))
                    loss_of[i] = (yield from evaluate([slots[i]]))[0]
            curve.append((objective.evaluations, float(best_loss)))
            centres = []  # best first, ties in the order of the starts
            for i in sorted(range(len(slots)), key=loss_of.__getitem__):
                if not any(np.array_equal(slots[i], c) for c in centres):
                    centres.append(slots[i])
            base_pop = self.popsize or 4 + int(3 * math.log(n))
            flat_runs = 0
            n_starts = len(centres) if self.start_runs is None else min(len(centres), self.start_runs)
            reserve = int(round(self.polish_share * max_evals))
            cma_evals = max_evals - reserve
            while objective.evaluations < cma_evals and best_loss > 0 and flat_runs < 2:
                if restarts is not None and runs > restarts:
                    break
                if runs >= n_starts and not self.ipop:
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
                if runs < n_starts:
                    centre, pop = centres[runs], base_pop
                else:
                    centre, pop = best_theta, base_pop * 2 ** (runs - n_starts + 1)
                x0 = objective.unit(centre)
                # A start's run moves only the continuous parameters (its own sample counts
                # stay): CMA-ES then works in their subspace.
                free = np.flatnonzero(~objective.integer) if runs < n_starts else np.arange(n)
                if len(free) < 2:  # pycma needs two dimensions
                    free = np.arange(n)
                if len(free) < n:
                    del opts["integer_variables"]

                def full(z, x0=x0, free=free):
                    x = x0.copy()
                    x[free] = z
                    return x

                # A budget smaller than one generation shrinks the generation.
                opts["popsize"] = max(2, min(pop, cma_evals - objective.evaluations))
                sigma = sigma0 if runs >= n_starts or self.start_sigma is None else self.start_sigma
                with self._random():
                    es = cma.CMAEvolutionStrategy(x0[free], sigma, opts)
                runs += 1
                spent, stale, run_best = objective.evaluations, 0, math.inf
                # The starts' runs share half the budget (a generation at least), the
                # restarts have the rest.
                share = int(self.start_share * max_evals)
                cap = max(1, share // n_starts) if runs <= n_starts else max_evals
                while stale < patience and best_loss > 0:
                    with self._random():
                        if es.stop():
                            break
                    if objective.evaluations - spent >= cap:
                        break
                    with self._random():
                        zs = es.ask()
                    thetas = [objective.theta(full(z)) for z in zs]
                    if objective.evaluations + objective.unseen(thetas) > cma_evals:
                        break
                    losses = yield from evaluate(thetas)
                    curve.append((objective.evaluations, float(best_loss)))
                    with self._random():
                        es.tell(zs, losses)
                    generations += 1
                    if min(losses) < run_best - tol:
                        run_best, stale = min(losses), 0
                    else:
                        stale += 1
                if objective.evaluations == spent:
                    break  # not even one generation fitted in what is left
                if runs > n_starts:
                    flat_runs = flat_runs + 1 if best_loss >= run_start_loss else 0
            if reserve or self.polish_share:
                yield from self._polish(best, evaluate, curve, max_evals)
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
            [
                (loss, _param_dict(objective.spec, theta))
                for loss, theta in objective.archive(self.archive_size)
            ],
            objective.worst(),
        )
