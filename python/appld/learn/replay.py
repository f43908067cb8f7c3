"""Replay and the behaviour-cloning loss (the paper's Fig. 4) from Python.

`bc_loss(demo, planner, params)` replays the demonstration (or a time slice of it)
through the C++ planner with parameters θ under the controller schedule and the compute
model, matches every demonstrated command to the newest output published within the
last ε seconds (else zero), and returns the mean weighted squared error. The θ-free part
of the replay (costmaps, distance fields, global paths) is built once per demonstration and
planner footprint and shared by every call and thread; the DWA's MapGrid grids are added to
it as evaluations need them.
"""

from __future__ import annotations

import math
import os
import threading
import weakref
from dataclasses import dataclass

import numpy as np

from appld.native.binding import array_ptr, check, ffi, lib, robot_arg, struct_defaults
from appld.native.demo import c_demo
from appld.native.planning import LocalPlanner

DEFAULT_MAX_CACHE_MB = 4096
"""The replay cache's memory limit when neither ``max_cache_mb`` nor ``APPLD_MAX_CACHE_MB``
sets one: well past a long demonstration's (a 57 s one takes ~100 MB) and within a laptop."""


def cache_limit_mb(max_cache_mb=None) -> float:
    """The replay cache's memory limit in MB: `max_cache_mb` when given, else the
    ``APPLD_MAX_CACHE_MB`` environment variable, else DEFAULT_MAX_CACHE_MB."""
    source = "max_cache_mb"
    if max_cache_mb is None:
        max_cache_mb = os.environ.get("APPLD_MAX_CACHE_MB")
        source = "APPLD_MAX_CACHE_MB"
        if max_cache_mb is None:
            return float(DEFAULT_MAX_CACHE_MB)
    try:
        limit = float(max_cache_mb)
    except (TypeError, ValueError):
        raise ValueError(f"{source} must be a number of MB, got {max_cache_mb!r}") from None
    if not (math.isfinite(limit) and limit > 0):
        raise ValueError(f"{source} must be a positive number of MB, got {max_cache_mb!r}")
    return limit


class ReplayCache:
    """The θ-independent replay inputs of one demonstration for one planner kind on one
    robot (None: the kind's built-in robot).

    Its memory is estimated before it is built (``appld_replay_cache_estimate``) and a
    cache past `max_cache_mb` (see :func:`cache_limit_mb`) is a ValueError, not an
    allocation the machine cannot hold."""

    def __init__(self, demo, planner_kind: str, robot=None, *, max_cache_mb=None):
        self.demo = demo
        self.planner_kind = planner_kind
        limit = cache_limit_mb(max_cache_mb)
        c, _keep = c_demo(demo)
        estimate = ffi.new("int64_t *")
        check(lib().appld_replay_cache_estimate(c, estimate))
        self.estimated_bytes = int(estimate[0])
        if self.estimated_bytes > limit * 2**20:
            raise ValueError(
                f"the replay cache of this {demo.duration:.0f} s demonstration ({len(demo.scan_times)} "
                f"scans) would take about {self.estimated_bytes / 2**20:.0f} MB, more than the limit of "
                f"{limit:g} MB: raise it with APPLD_MAX_CACHE_MB (or max_cache_mb), or slice the "
                "demonstration"
            )
        out = ffi.new("appld_replay_cache **")
        check(lib().appld_replay_cache_create_for(c, planner_kind.encode(), robot_arg(robot), out))
        self._handle = ffi.gc(out[0], lib().appld_replay_cache_destroy)

    @property
    def memory_bytes(self) -> int:
        out = ffi.new("int64_t *")
        check(lib().appld_replay_cache_memory(self._handle, out))
        return int(out[0])


_caches: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_caches_lock = threading.Lock()


def replay_cache(demo, planner_kind: str, robot: str | None = None, *, max_cache_mb=None) -> ReplayCache:
    """The shared cache of `demo` for `planner_kind` on `robot` (a planner's ``robot``
    JSON; None: the kind's built-in robot), built on first use (refused past
    `max_cache_mb`: see :class:`ReplayCache`)."""
    with _caches_lock:
        per_demo = _caches.setdefault(demo, {})
        cache = per_demo.get((planner_kind, robot))
        if cache is None:
            cache = per_demo[(planner_kind, robot)] = ReplayCache(
                demo, planner_kind, robot, max_cache_mb=max_cache_mb
            )
        return cache


def matching(epsilon=None, weights=None) -> tuple[float, tuple[float, float]]:
    """ε and H's diagonal (v, ω) of the BC loss: the given ones, or the C library's
    defaults (``appld_replay_options_default``: 0.25 s and the identity) for None."""
    d = struct_defaults("appld_replay_options", "appld_replay_options_default")
    eps = d["epsilon"] if epsilon is None else epsilon
    w = (d["weight_v"], d["weight_omega"]) if weights is None else weights
    if not eps > 0:
        raise ValueError(f"epsilon must be positive, got {eps}")
    w = tuple(float(x) for x in w)
    if len(w) != 2 or min(w) < 0:
        raise ValueError(f"weights must be two numbers >= 0 (H's diagonal for v, ω), got {weights}")
    return float(eps), w


def _options(segment, epsilon, weights, controller_frequency, jitter, seed):
    o = ffi.new("appld_replay_options *")
    lib().appld_replay_options_default(o)
    if segment is not None:
        t0, t1 = segment
        if not (np.isfinite(t0) and np.isfinite(t1)) or t1 <= t0:
            raise ValueError(f"segment must be (t0, t1) with t0 < t1, got {segment}")
        o.t0, o.t1 = float(t0), float(t1)
    o.epsilon, (o.weight_v, o.weight_omega) = matching(epsilon, weights)
    if controller_frequency is not None:
        o.controller_frequency = float(controller_frequency)
    o.jitter = float(jitter)
    o.seed = int(seed) & 0xFFFFFFFFFFFFFFFF
    return o


def _planner(planner, params, robot) -> LocalPlanner:
    if isinstance(planner, str):
        return LocalPlanner(params, kind=planner, robot=robot)
    if robot is not None:
        raise ValueError("robot is given by the planner object; pass a planner kind to name a robot")
    if params is not None:
        planner.set_params(params)
    return planner


def bc_loss(
    demo,
    planner,
    params=None,
    segment=None,
    epsilon: float | None = None,
    weights=None,
    *,
    controller_frequency: float | None = None,
    jitter: float = 0.0,
    seed: int = 0,
    robot=None,
) -> float:
    """BC loss of `planner` ("dwa", "eband" or a planner object) with `params` on `demo`
    (restricted to commands in `segment` = (t0, t1) when given); a planner kind runs on
    `robot` (None: the kind's built-in robot; see `appld.robot`)."""
    p = _planner(planner, params, robot)
    cache = replay_cache(demo, p.kind, p.robot)
    loss = ffi.new("double *")
    check(
        lib().appld_bc_loss(
            cache._handle,
            p._handle,
            _options(segment, epsilon, weights, controller_frequency, jitter, seed),
            loss,
            ffi.NULL,
        )
    )
    return float(loss[0])


def pieces_bc_loss(
    demo,
    planner: str,
    pieces,
    epsilon: float | None = None,
    weights=None,
    *,
    jitter: float = 0.0,
    seed: int = 0,
    robot=None,
) -> float:
    """BC loss over several stretches of `demo`, each replayed with its own θ: `pieces` is
    ``[(params, (t0, t1)), ...]``. The mean over every demonstrated command of all of them,
    i.e. each stretch's loss weighted by its command count; stretches without commands
    count for nothing, and a ValueError says so when none has any."""
    losses, counts = [], []
    for params, (t0, t1) in pieces:
        n = demo.command_count(t0, t1)
        if n:
            losses.append(
                bc_loss(
                    demo, planner, params, (t0, t1), epsilon, weights, jitter=jitter, seed=seed, robot=robot
                )
            )
            counts.append(n)
    if not counts:
        spans = ", ".join(f"({t0:.2f}, {t1:.2f})" for _, (t0, t1) in pieces)
        raise ValueError(f"the stretches {spans} hold no demonstrated command")
    return float(np.dot(losses, counts) / sum(counts))


@dataclass(frozen=True, eq=False)
class ReplayOutput:
    """What a replay produced: per planner cycle (start, publish time, v, ω) and per
    demonstrated command (time, demonstrated v, ω, matched v, ω), and the loss."""

    loss: float
    cycles: np.ndarray
    matched: np.ndarray


def replay(
    demo,
    planner,
    params=None,
    segment=None,
    epsilon: float | None = None,
    weights=None,
    *,
    controller_frequency: float | None = None,
    jitter: float = 0.0,
    seed: int = 0,
    robot=None,
) -> ReplayOutput:
    """Like `bc_loss`, returning the planner's timed outputs and the matched commands."""
    p = _planner(planner, params, robot)
    cache = replay_cache(demo, p.kind, p.robot)
    out = ffi.new("appld_replay_result **")
    check(
        lib().appld_replay_run(
            cache._handle,
            p._handle,
            _options(segment, epsilon, weights, controller_frequency, jitter, seed),
            out,
        )
    )
    result = ffi.gc(out[0], lib().appld_replay_result_destroy)
    loss = ffi.new("double *")
    check(lib().appld_replay_result_loss(result, loss))
    tables = []
    # The tables' columns are appld.h's: cycles (start, publish, v, ω), matched (t, v, ω).
    for which, cols in ((lib().APPLD_REPLAY_CYCLES, 4), (lib().APPLD_REPLAY_MATCHED, 3)):
        rows = ffi.new("int64_t *")
        check(lib().appld_replay_result_rows(result, which, rows))
        table = np.empty((rows[0], cols))
        check(lib().appld_replay_result_copy(result, which, array_ptr(table, "table"), rows[0]))
        tables.append(table)
    matched = tables[1]
    i0 = np.searchsorted(demo.cmd_times, matched[0, 0]) if len(matched) else 0
    demonstrated = demo.commands[i0 : i0 + len(matched)]
    matched = np.column_stack([matched[:, 0], demonstrated, matched[:, 1:]])
    return ReplayOutput(float(loss[0]), tables[0], matched)
