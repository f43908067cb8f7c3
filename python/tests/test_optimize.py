"""The optimiser on synthetic objectives (no replay): the compass polish, and the shared
scheduler of several searches (`optimize_all`), whose results must not depend on the
number of workers or on which evaluation ends first."""

import itertools
import math
import time
import zlib

import numpy as np
import pytest

from appld.learn.optimize import After, _Space, optimize, optimize_all
from appld.native.planning import planner_spec
from appld.tune import _top_speed, _with_top_speed

TARGET = {
    "max_vel_x": 1.2,
    "max_vel_theta": 2.0,
    "vx_samples": 7,
    "vtheta_samples": 45,
    "occdist_scale": 0.3,
    "pdist_scale": 0.6,
    "gdist_scale": 0.4,
    "inflation_radius": 0.25,
}


class Bowl(_Space):
    """A separable bowl over the DWA space with its minimum (0) at TARGET: whole sample
    counts off the target cost 0.03 each, like a sample count off the demonstrator's on
    the maze; the continuous parameters cost their squared distance in the unit box.
    `delay` sleeps up to that many seconds, differently per θ, so that evaluations end
    in an order unlike the order they began in."""

    def __init__(self, delay=0.0):
        super().__init__(planner_spec("dwa"))
        self.target = np.array([TARGET[p.name] for p in self.spec], dtype=float)
        self.delay = delay
        self.evaluated = []  # the θs given to loss(), in order (list.append is atomic)

    def loss(self, theta):
        self.evaluated.append(tuple(theta))
        if self.delay:
            time.sleep(self.delay * (zlib.crc32(np.asarray(theta).tobytes()) % 7) / 6)
        span = self.upper - self.lower
        off = (theta - self.target) / span
        return float(0.03 * np.abs(theta - self.target)[self.integer].sum() + (off[~self.integer] ** 2).sum())


def test_the_polish_walks_the_sample_counts_to_their_optimum():
    # Polish alone from the box's midpoint (11.5 → 12 and 31.5 → 32 samples): the
    # compass search steps the counts by whole numbers to 7 and 45.
    result = optimize(Bowl(), seed=0, max_evals=400, start_runs=0, ipop=False, polish_share=1.0, workers=1)
    assert result.runs == 0
    assert result.params["vx_samples"] == 7
    assert result.params["vtheta_samples"] == 45
    for p in planner_spec("dwa"):
        if not p.integer:
            assert result.params[p.name] == pytest.approx(TARGET[p.name], abs=0.01 * (p.upper - p.lower))
    assert result.loss < 1e-3
    losses = [v for _, v in result.curve]
    assert all(a >= b for a, b in itertools.pairwise(losses))


def test_the_default_search_moves_the_sample_counts_where_cma_es_alone_does_not():
    # CMA-ES alone keeps the midpoint's 12 and 32 samples on the bowl (a whole count is
    # worth less than its own step noise); the polish of the same budget's last half
    # walks them towards 7 and 45.
    alone = optimize(Bowl(), seed=0, max_evals=200, polish_share=0.0, workers=2)
    result = optimize(Bowl(), seed=0, max_evals=200, workers=2)
    assert result.evaluations <= 200
    for name in ("vx_samples", "vtheta_samples"):
        assert abs(result.params[name] - TARGET[name]) < abs(alone.params[name] - TARGET[name])
    assert result.loss < 0.5 * alone.loss


class Corner(Bowl):
    """The bowl with the planted obstacle field's trap: while occdist_scale is 0 the
    inflation radius does nothing (the loss is 0.2 over all of it); with any obstacle
    weight a thick inflation costs, and the optimum (0.1 + the bowl) lies at the thinnest
    inflation, the lower bound, with occdist_scale 0.3."""

    def loss(self, theta):
        rest = Bowl.loss(self, theta)
        u = self.unit(theta)
        i_occ, i_infl = (next(i for i, p in enumerate(self.spec) if p.name == n) for n in CORNER)
        off = ((u - self.unit(self.target)) ** 2)[[i_occ, i_infl]].sum()  # not in the trap's terms
        occ, infl = u[i_occ], u[i_infl]
        trap = 0.2 if occ == 0.0 else 0.1 + 0.4 * infl + (occ - 0.3) ** 2
        return float(rest - off + trap)


CORNER = ("occdist_scale", "inflation_radius")


def test_the_polish_moves_a_flat_parameter_to_its_bound_and_finds_the_corner():
    space = Corner()
    start = space.snap([TARGET[p.name] for p in space.spec])
    i_occ, i_infl = (next(i for i, p in enumerate(space.spec) if p.name == n) for n in CORNER)
    start[i_occ], start[i_infl] = 0.0, 0.35  # in the trap, the inflation at mid-range
    assert space.loss_of_theta(start) == pytest.approx(0.2)
    # No single step of the polish's first poll is better: a plain compass search stops here.
    for d, p in enumerate(space.spec):
        for sign in (1.0, -1.0):
            t = start.copy()
            t[d] += sign * (1.0 if p.integer else 0.1 * (p.upper - p.lower))
            assert Corner().loss_of_theta(space.snap(t)) >= 0.2
    result = optimize(
        Corner(), seed=0, max_evals=300, starts=[start], start_runs=0, ipop=False, polish_share=1.0, workers=1
    )
    assert result.params["inflation_radius"] == 0.1  # moved to its bound along the plateau
    assert result.params["occdist_scale"] == pytest.approx(0.3, abs=0.01)
    assert result.loss < 0.101


class Idle(Bowl):
    """The bowl with pdist_scale doing nothing anywhere: a plateau that leads nowhere."""

    def loss(self, theta):
        theta = np.array(theta, dtype=float)
        theta[[p.name for p in self.spec].index("pdist_scale")] = TARGET["pdist_scale"]
        return Bowl.loss(self, theta)


def test_a_plateau_that_leads_nowhere_costs_a_few_evaluations_not_the_optimum():
    # The polish moves pdist_scale to a bound, finds nothing better there, returns to the
    # incumbent with its steps and still walks the rest of the bowl to its minimum.
    result = optimize(Idle(), seed=0, max_evals=400, start_runs=0, ipop=False, polish_share=1.0, workers=1)
    plain = optimize(Bowl(), seed=0, max_evals=400, start_runs=0, ipop=False, polish_share=1.0, workers=1)
    assert result.params["vx_samples"] == 7 and result.params["vtheta_samples"] == 45
    assert result.params["pdist_scale"] in (0.0, 1.0)  # moved along the plateau
    assert result.loss == pytest.approx(plain.loss, abs=1e-9) and result.loss < 1e-3
    assert result.evaluations < 400 and result.evaluations <= plain.evaluations + 3  # converged
    losses = [v for _, v in result.curve]
    assert all(a >= b for a, b in itertools.pairwise(losses))


def test_the_archive_keeps_the_best_of_every_sample_count_combination():
    # Beyond its `count` best, the archive holds the lowest-loss θ of each combination
    # of integer values not among them, lowest loss first.
    space = Bowl()
    target = space.target
    i_vx, i_vth = (
        next(i for i, p in enumerate(space.spec) if p.name == n) for n in ("vx_samples", "vtheta_samples")
    )
    thetas = []
    for dv, (vx, vth) in itertools.product((0.0, 0.1, 0.2), ((7, 45), (7, 45), (8, 45), (7, 50))):
        t = target.copy()
        t[0] += dv + 0.01 * len(thetas)  # max_vel_x: every θ distinct
        t[i_vx], t[i_vth] = vx, vth
        thetas.append(space.snap(t))
    losses = {tuple(t): space.loss_of_theta(t) for t in thetas}
    best = sorted((loss, t) for t, loss in losses.items())
    archive = space.archive(3)
    assert [loss for loss, _ in archive[:3]] == [loss for loss, _ in best[:3]]
    assert {(t[i_vx], t[i_vth]) for _, t in best[:3]} == {(7.0, 45.0)}  # the best 3 share one
    combos = [(t[i_vx], t[i_vth]) for _, t in archive]
    assert sorted(set(combos)) == [(7.0, 45.0), (7.0, 50.0), (8.0, 45.0)]
    for combo in set(combos[3:]):
        assert combo not in combos[:3] and combos.count(combo) == 1
        first = min(loss for loss, t in best if (t[i_vx], t[i_vth]) == combo)
        assert any(loss == first for loss, t in archive[3:] if (t[i_vx], t[i_vth]) == combo)
    assert [loss for loss, _ in archive] == sorted(loss for loss, _ in archive)
    assert len(space.archive(len(thetas))) == len(thetas)  # everything, nothing twice


def _jobs(delay, seed=0):
    return [
        dict(demo=Bowl(delay), seed=seed, max_evals=60, label="a"),
        dict(demo=Bowl(delay), seed=seed + 1, max_evals=60, starts=[After(0)], label="b"),
        dict(demo=Bowl(delay), seed=seed + 2, max_evals=45, starts=[{**TARGET, "vx_samples": 12}], label="c"),
    ]


def _same(a, b):
    assert a.params == b.params
    assert a.loss == b.loss
    assert a.curve == b.curve
    assert a.evaluations == b.evaluations and a.generations == b.generations and a.runs == b.runs
    assert [(loss, p) for loss, p in a.archive] == [(loss, p) for loss, p in b.archive]


def test_interleaved_searches_give_what_each_gives_alone_for_any_number_of_workers():
    # Three searches on one pool, the second starting from the first's answer: whatever
    # the number of workers and the order evaluations end in (they sleep differently), each
    # search's result is the one it gives alone (pycma's draws do not mix).
    alone = [optimize(**job, workers=1) for job in _jobs(0.0)[:1]]
    b_alone = dict(_jobs(0.0)[1], starts=[alone[0].params])
    alone.append(optimize(**b_alone, workers=1))
    alone.append(optimize(**_jobs(0.0)[2], workers=1))
    for workers in (1, 2, 3):
        together = optimize_all(_jobs(0.002), workers=workers)
        for a, b in zip(alone, together):
            _same(a, b)
    assert all(r.runs >= 1 for r in alone)


def test_the_scheduler_evaluates_each_distinct_candidate_once_and_reports_errors():
    jobs = _jobs(0.0)
    results = optimize_all(jobs, workers=2)
    for job, r in zip(jobs, results):
        seen = job["demo"].evaluated
        assert len(seen) == len(set(seen)) == r.evaluations <= job["max_evals"]

    class Broken(Bowl):
        def loss(self, theta):
            if len(self.evaluated) >= 5:
                raise RuntimeError("replay failed")
            return super().loss(theta)

    with pytest.raises(RuntimeError, match="replay failed"):
        optimize_all([dict(demo=Bowl(), max_evals=40), dict(demo=Broken(), max_evals=40)], workers=2)
    with pytest.raises(ValueError, match="names no other search"):
        optimize_all([dict(demo=Bowl(), starts=[After(0)])])
    with pytest.raises(ValueError, match="wait for each other"):
        optimize_all([dict(demo=Bowl(), starts=[After(1)]), dict(demo=Bowl(), starts=[After(0)])])
    with pytest.raises(ValueError, match="After"):
        After(-1)
    with pytest.raises(ValueError, match="polish_share"):
        optimize(Bowl(), polish_share=1.5)
    with pytest.raises(ValueError, match="start_runs"):
        optimize(Bowl(), start_runs=-1)


def test_the_top_speed_start(curve_demo):
    spec = planner_spec("dwa")
    top = _top_speed(curve_demo, -math.inf, math.inf)
    assert top == pytest.approx(float(np.abs(curve_demo.commands[:, 0]).max()))
    assert _top_speed(curve_demo, -2.0, -1.0) == 0.0
    defaults = dict(TARGET)
    assert _with_top_speed(defaults, spec, 0.7)["max_vel_x"] == 0.7
    assert _with_top_speed(defaults, spec, 9.0)["max_vel_x"] == 2.0  # the bound
    assert _with_top_speed(defaults, spec, 0.0) == defaults  # no command: no change
