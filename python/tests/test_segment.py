"""Tests for appld.learn.segment (CHAMP changepoint detection)."""

import itertools
import math
import types

import numpy as np
import pytest
from scipy.stats import norm

from appld.learn.segment import (
    Champ,
    LengthPrior,
    scan_features_for_segmentation,
    segment,
)

HZ = 10.0


def piecewise_gaussian(seed, bounds, n_dims=4, mean_scale=2.0, min_shift=1.5):
    """Piecewise-Gaussian series with segments [bounds[k], bounds[k+1]).

    Means and stds are drawn at random, redrawn until each pair of adjacent
    segments differs by at least ``min_shift`` (in units of the larger std) in
    some dimension, so every planted change is detectable to within a few
    frames.
    """
    rng = np.random.default_rng(seed)
    n = bounds[-1]
    k_seg = len(bounds) - 1
    while True:
        mu = rng.normal(0.0, mean_scale, (k_seg, n_dims))
        sd = rng.uniform(0.3, 1.5, (k_seg, n_dims))
        sep = np.abs(np.diff(mu, axis=0)) / np.maximum(sd[1:], sd[:-1])
        if k_seg == 1 or np.all(sep.max(axis=1) >= min_shift):
            break
    x = np.empty((n, n_dims))
    for k in range(k_seg):
        x[bounds[k] : bounds[k + 1]] = rng.normal(mu[k], sd[k], (bounds[k + 1] - bounds[k], n_dims))
    return x


# ---------------------------------------------------------------- detection


@pytest.mark.parametrize("seed", range(10))
def test_finds_planted_changepoints(seed):
    planted = [150, 320, 450]  # 15 s, 17 s, 13 s, 15 s at 10 Hz
    x = piecewise_gaussian(seed, [0] + planted + [600])
    t = np.arange(600) / HZ
    c = Champ().fit(x, t)
    assert len(c.changepoints_) == len(planted), c.changepoints_
    assert np.all(np.abs(c.changepoints_ - planted) <= 3), c.changepoints_
    np.testing.assert_allclose(c.changepoint_times_, t[c.changepoints_])
    assert c.segments_ == [
        (0, c.changepoints_[0]),
        (c.changepoints_[0], c.changepoints_[1]),
        (c.changepoints_[1], c.changepoints_[2]),
        (c.changepoints_[2], 600),
    ]
    assert c.models_ == ["gauss"] * 4
    labels = Champ().fit_predict(x, t)
    assert labels[0] == 0 and labels[-1] == 3 and np.all(np.diff(labels) >= 0)


def test_variance_only_change_is_found():
    rng = np.random.default_rng(3)
    x = np.vstack([rng.normal(0, 0.3, (200, 4)), rng.normal(0, 2.0, (200, 4))])
    c = Champ().fit(x, np.arange(400) / HZ)
    assert len(c.changepoints_) == 1 and abs(c.changepoints_[0] - 200) <= 3


def test_non_uniform_times_lengths_in_seconds():
    # Same data, but the clock is jittered: changepoints stay put and no
    # segment is shorter than min_len seconds.
    planted = [150, 320, 450]
    x = piecewise_gaussian(7, [0] + planted + [600])
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.05, 0.15, 600))
    c = Champ(min_len=3.0).fit(x, t)
    assert np.all(np.abs(c.changepoints_ - planted) <= 3), c.changepoints_
    starts = [i0 for i0, _ in c.segments_]
    ends = [t[i1] if i1 < 600 else np.inf for _, i1 in c.segments_]
    assert all(e - t[s] >= 3.0 for s, e in zip(starts, ends))


def test_min_len_is_respected():
    # a 1 s burst cannot become its own segment when min_len = 3 s
    rng = np.random.default_rng(1)
    x = rng.normal(0, 1, (300, 2))
    x[150:160] += 8.0
    t = np.arange(300) / HZ
    c = Champ(min_len=3.0).fit(x, t)
    lens = [(i1 - i0) / HZ for i0, i1 in c.segments_]
    assert min(lens) >= 3.0 - 1e-9
    # with a short min_len the burst is isolated
    c2 = Champ(min_len=0.5, len_mean=5.0).fit(x, t)
    assert 150 in c2.changepoints_ and 160 in c2.changepoints_


@pytest.mark.parametrize("seed", range(5))
def test_stationary_series_has_no_changepoints(seed):
    x = np.random.default_rng(100 + seed).normal(0.5, 1.3, (600, 4))
    c = Champ().fit(x, np.arange(600) / HZ)
    assert c.changepoints_.size == 0
    assert c.segments_ == [(0, 600)]
    assert c.changepoint_times_.size == 0


def test_constant_series_has_no_changepoints():
    x = np.zeros((300, 3))
    c = Champ().fit(x, np.arange(300) / HZ)
    assert c.segments_ == [(0, 300)]


def test_linear_model_selected_for_a_ramp():
    rng = np.random.default_rng(4)
    t = np.arange(300) / HZ
    ramp = np.column_stack([0.2 * t, -0.1 * t]) + rng.normal(0, 0.1, (300, 2))
    c = Champ(models=("gauss", "linear")).fit(ramp, t)
    assert c.models_ == ["linear"]
    # a gauss-only detector has to cut the ramp into steps
    assert len(Champ(models=("gauss",)).fit(ramp, t).segments_) > 1


def test_pruning_to_few_particles_still_works():
    planted = [150, 320, 450]
    x = piecewise_gaussian(2, [0] + planted + [600])
    c = Champ(max_particles=5).fit(x, np.arange(600) / HZ)
    assert np.all(np.abs(c.changepoints_ - planted) <= 3), c.changepoints_


# ---------------------------------------------------------------- length prior


def test_length_prior_no_underflow_for_very_long_segments():
    p = LengthPrior(15.0, 10.0, 3.0)
    L = np.array([1e3, 1e4, 1e4 + 0.1])
    sf = p.log_sf(L)
    mass = p.log_mass(L - 0.1, L)
    assert np.all(np.isfinite(sf)) and np.all(np.isfinite(mass))
    assert np.all(sf < -1e3) and np.all(mass < -1e3)
    # the naive form underflows to log(0) there
    with np.errstate(divide="ignore"):
        naive = np.log(norm.cdf((1e4 - 15) / 10) - norm.cdf((1e4 - 0.1 - 15) / 10))
    assert naive == -np.inf
    # asymptotically log mass ~ log(0.1 * pdf) at this scale
    z = (1e4 - 15.0) / 10.0
    approx = (
        -0.5 * z * z
        - math.log(10.0 * math.sqrt(2 * math.pi))
        + math.log(0.1)
        - norm.logsf((3.0 - 15.0) / 10.0)
    )
    assert abs(mass[1] - approx) < 0.01 * abs(approx)
    # monotone: longer is less likely in the far tail
    assert sf[0] > sf[1] > sf[2]


@pytest.mark.parametrize(
    "L0,L1",
    [(3.0, 3.1), (4.0, 5.0), (14.9, 15.0), (15.0, 40.0), (30.0, 30.1), (60.0, 60.1), (1.0, 3.5), (0.0, 2.0)],
)
def test_length_prior_matches_direct_computation(L0, L1):
    mu, sig, a = 15.0, 10.0, 3.0
    p = LengthPrior(mu, sig, a)
    Z = 1.0 - norm.cdf((a - mu) / sig)

    def G(L):
        L = max(L, a)
        return (norm.cdf((L - mu) / sig) - norm.cdf((a - mu) / sig)) / Z

    with np.errstate(divide="ignore"):
        direct_mass = math.log(G(L1) - G(L0)) if G(L1) > G(L0) else -np.inf
    assert float(p.log_mass(L0, L1)) == pytest.approx(direct_mass, rel=1e-9, abs=1e-12)
    assert float(p.log_sf(L1)) == pytest.approx(math.log1p(-G(L1)), rel=1e-9, abs=1e-12)
    if a < L1:
        direct_pdf = norm.logpdf(L1, mu, sig) - math.log(Z)
        assert float(p.log_pdf(L1)) == pytest.approx(direct_pdf, rel=1e-12)


def test_length_prior_masses_sum_to_cdf():
    p = LengthPrior(15.0, 10.0, 3.0)
    edges = np.arange(0.0, 200.0, 0.1)
    total = np.exp(p.log_mass(edges[:-1], edges[1:])).sum()
    assert total == pytest.approx(1.0 - math.exp(float(p.log_sf(edges[-1]))), abs=1e-9)
    assert total == pytest.approx(1.0, abs=1e-9)


# ---------------------------------------------------------------- features


def test_scan_features_standardised_and_inf_counted_at_clip():
    n, beams = 50, 30
    rng = np.random.default_rng(0)
    ranges = rng.uniform(0.5, 20.0, (n, beams))
    ranges[:, :5] = np.inf
    ranges[0, :] = np.inf  # a scan with no return at all
    cmds = np.column_stack([np.full(n, 0.5), rng.normal(0, 0.3, n)])  # v constant
    raw = scan_features_for_segmentation(ranges, cmds, clip=(0.1, 10.0), standardize=False)
    assert raw.shape == (n, 4)
    assert raw[0, 0] == pytest.approx(10.0) and raw[0, 1] == pytest.approx(0.0)
    expected = np.clip(np.where(np.isinf(ranges), 10.0, ranges), 0.1, 10.0)
    np.testing.assert_allclose(raw[:, 0], expected.mean(axis=1))
    np.testing.assert_allclose(raw[:, 1], expected.std(axis=1))
    f = scan_features_for_segmentation(ranges, cmds, clip=(0.1, 10.0))
    assert np.all(np.isfinite(f))
    np.testing.assert_allclose(f.mean(axis=0), 0.0, atol=1e-12)
    np.testing.assert_allclose(f[:, [0, 1, 3]].std(axis=0), 1.0)
    np.testing.assert_array_equal(f[:, 2], 0.0)  # constant column -> zeros, not NaN


def test_scan_features_bad_input():
    r = np.ones((5, 4))
    c = np.zeros((5, 2))
    with pytest.raises(ValueError, match="NaN"):
        bad = r.copy()
        bad[2, 1] = np.nan
        scan_features_for_segmentation(bad, c)
    with pytest.raises(ValueError, match="commands"):
        scan_features_for_segmentation(r, np.zeros((4, 2)))
    with pytest.raises(ValueError, match="ranges"):
        scan_features_for_segmentation(np.ones(5), c)
    with pytest.raises(ValueError, match="clip"):
        scan_features_for_segmentation(r, c, clip=(5.0, 1.0))


# ---------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "kwargs,msg",
    [
        (dict(len_mean=0.0), "len_mean"),
        (dict(len_mean=-1.0), "len_mean"),
        (dict(len_sigma=0.0), "len_sigma"),
        (dict(min_len=-3.0), "min_len"),
        (dict(min_len=float("nan")), "min_len"),
        (dict(max_particles=0), "max_particles"),
        (dict(max_particles=2.5), "max_particles"),
        (dict(models=()), "models"),
        (dict(models=("poisson",)), "poisson"),
        (dict(models="gauss"), "models"),
        (dict(var_floor=0.0), "var_floor"),
    ],
)
def test_bad_parameters_raise(kwargs, msg):
    with pytest.raises(ValueError, match=msg):
        Champ(**kwargs)


def test_bad_parameters_set_after_init_raise_in_fit():
    c = Champ()
    c.len_sigma = -1.0
    with pytest.raises(ValueError, match="len_sigma"):
        c.fit(np.zeros((100, 2)), np.arange(100) / HZ)


def test_bad_data_raise():
    t = np.arange(100) / HZ
    x = np.random.default_rng(0).normal(size=(100, 3))
    with pytest.raises(ValueError, match="2-D"):
        Champ().fit(x[:, 0], t)
    with pytest.raises(ValueError, match="mismatch"):
        Champ().fit(x, t[:-1])
    xn = x.copy()
    xn[10, 2] = np.nan
    with pytest.raises(ValueError, match=r"NaN.*frame 10, column 2"):
        Champ().fit(xn, t)
    tb = t.copy()
    tb[50] = tb[49]
    with pytest.raises(ValueError, match="monotone"):
        Champ().fit(x, tb)
    with pytest.raises(ValueError, match="monotone"):
        Champ().fit(x, t[::-1])
    with pytest.raises(ValueError, match="min_len"):
        Champ(min_len=20.0).fit(x, t)  # 10 s of data
    with pytest.raises(ValueError, match="frames"):
        Champ().fit(x[:1], t[:1])


# ---------------------------------------------------------------- segment(demo)


def make_demo(seed=0, n=600, beams=60, hz=10.0, cmd_hz=20.0):
    """Four contexts: open space, narrow corridor, obstacle field, open + turning."""
    rng = np.random.default_rng(seed)
    scan_times = 100.0 + np.arange(n) / hz
    bounds = [0, 150, 320, 450, n]
    regimes = [  # (range mean, range spread, v, omega, omega noise)
        (8.0, 1.0, 1.5, 0.0, 0.05),
        (1.0, 0.2, 0.5, 0.0, 0.05),
        (3.0, 2.0, 0.8, 0.0, 0.6),
        (6.0, 1.5, 1.0, 0.8, 0.1),
    ]
    ranges = np.empty((n, beams))
    for k, (m, s, *_rest) in enumerate(regimes):
        i0, i1 = bounds[k], bounds[k + 1]
        ranges[i0:i1] = np.abs(rng.normal(m, s, (i1 - i0, beams))) + 0.1
    ranges[ranges > 9.0] = np.inf  # no return beyond the sensor's reach
    # commands at 20 Hz, each issued 10 ms before the scan it goes with
    cmd_times = 100.0 + np.arange(int((n / hz) * cmd_hz)) / cmd_hz - 0.01
    seg_of_cmd = np.searchsorted(scan_times[bounds[1:-1]] - 0.02, cmd_times, side="right")
    commands = np.empty((cmd_times.size, 2))
    for k, (_m, _s, v, w, wn) in enumerate(regimes):
        sel = seg_of_cmd == k
        commands[sel, 0] = v + rng.normal(0, 0.05, sel.sum())
        commands[sel, 1] = w + rng.normal(0, wn, sel.sum())
    return types.SimpleNamespace(
        scan_times=scan_times,
        ranges=ranges,
        range_min=0.1,
        range_max=30.0,
        cmd_times=cmd_times,
        commands=commands,
    ), bounds


def test_segment_demo_covers_and_finds_contexts():
    demo, bounds = make_demo()
    slices = segment(demo)
    assert slices[0][0] == demo.scan_times[0]
    assert slices[-1][1] >= demo.scan_times[-1] and slices[-1][1] >= demo.cmd_times[-1]
    for (a0, a1), (b0, _b1) in itertools.pairwise(slices):
        assert a1 == b0 and a0 < a1
    # every scan falls in exactly one half-open slice
    counts = sum(((demo.scan_times >= t0) & (demo.scan_times < t1)).astype(int) for t0, t1 in slices)
    assert np.all(counts == 1)
    assert len(slices) == 4
    found = np.array([t0 for t0, _ in slices[1:]])
    planted = demo.scan_times[bounds[1:-1]]
    assert np.all(np.abs(found - planted) <= 0.35), (found, planted)


def test_segment_demo_end_includes_odometry():
    demo, _ = make_demo()
    demo.odom_times = np.append(demo.scan_times, demo.scan_times[-1] + 2.0)
    assert segment(demo)[-1][1] == pytest.approx(demo.scan_times[-1] + 2.0)


def test_segment_demo_stationary_single_slice_and_kwargs():
    demo, _ = make_demo()
    rng = np.random.default_rng(5)
    demo.ranges = np.abs(rng.normal(4.0, 1.0, demo.ranges.shape)) + 0.1
    demo.commands = np.column_stack(
        [1.0 + rng.normal(0, 0.05, len(demo.cmd_times)), rng.normal(0, 0.1, len(demo.cmd_times))]
    )
    slices = segment(demo, min_len=2.0, max_particles=50)
    assert len(slices) == 1
    assert slices[0][0] == demo.scan_times[0]
    with pytest.raises(ValueError, match="len_mean"):
        segment(demo, len_mean=-1.0)


def test_segment_demo_command_alignment():
    from appld.learn.segment import _commands_at

    st = np.array([0.0, 0.1, 0.2, 0.3])
    ct = np.array([0.15, 0.25])
    cmd = np.array([[1.0, 0.1], [2.0, 0.2]])
    out = _commands_at(st, ct, cmd)
    # before the first command: the first command; otherwise the latest one
    np.testing.assert_array_equal(out, [[1.0, 0.1], [1.0, 0.1], [1.0, 0.1], [2.0, 0.2]])
    # a command exactly at the scan time counts as "at or before"
    np.testing.assert_array_equal(_commands_at(np.array([0.25]), ct, cmd), [[2.0, 0.2]])
    with pytest.raises(ValueError, match="cmd_times"):
        _commands_at(st, ct[:1], cmd)
    with pytest.raises(ValueError, match="no commands"):
        _commands_at(st, np.zeros(0), np.zeros((0, 2)))


def test_segment_demo_nan_range_raises():
    demo, _ = make_demo()
    demo.ranges = demo.ranges.copy()
    demo.ranges[7, 3] = np.nan
    with pytest.raises(ValueError, match="frame 7"):
        segment(demo)
