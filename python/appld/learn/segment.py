"""Demonstration segmentation with CHAMP (MAP changepoint detection).

CHAMP (Niekum et al. 2015) is the maximum-a-posteriori variant of Fearnhead &
Liu's (2007) online changepoint detector with model selection: the data are
cut into segments, each explained by its own model chosen from a small set,
with a prior on segment length; a Viterbi-style recursion computes, for every
frame ``t``, the best score of any segmentation whose last changepoint falls
at ``t`` (``P_MAP(t)``), only a bounded number of candidate "last changepoint"
positions (particles) are kept alive, and the most probable changepoint
sequence is recovered by backtracking.  This module implements that recursion
in numpy for multivariate, time-stamped features: segment models are a
diagonal Gaussian (per-dimension mean and variance) and, optionally, a
per-dimension linear-in-time trend with Gaussian noise, fitted by maximum
likelihood with a variance floor from prefix sums (O(1) per particle and step)
and scored by BIC; the segment-length prior is a Gaussian truncated below at
``min_len`` and measured in *seconds* from the time stamps (frames may be
non-uniform), evaluated entirely in log space so that very long segments do
not underflow.  Deliberate simplifications relative to the reference C++
(``sniekum/changepoint``): pruning keeps the ``max_particles`` best particles
deterministically (ranked by the Fearnhead-Liu filtering weight) instead of
stratified optimal resampling, so results are reproducible and need no random
seed; one particle per candidate position carries the best model for that
segment (a max over models, which gives the same MAP path); the length prior
is properly normalised by its truncation constant; the final segment is scored
with the survival function ``1 - G`` (the demonstration ending is not a
changepoint) rather than with ``g``; and the articulation models of the
reference are not provided, only the Gaussian and linear ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.special import log_ndtr

from appld.demonstration import first_non_increasing

__all__ = [
    "DEFAULT_CLIP_MAX",
    "SEGMENT_DEFAULTS",
    "Champ",
    "LengthPrior",
    "scan_features_for_segmentation",
    "segment",
]

#: Upper clip for laser ranges used as segmentation features, in metres.
#: Beyond about 10 m obstacles no longer influence a local planner (its
#: costmap is a few metres wide), and far returns are the noisiest; leaving
#: them unclipped lets a handful of long beams dominate the mean and std.
DEFAULT_CLIP_MAX = 10.0

_LOG_2PI = math.log(2.0 * math.pi)
_MODELS = ("gauss", "linear")


# --------------------------------------------------------------------------
# features
# --------------------------------------------------------------------------


def _standardize(x: np.ndarray) -> np.ndarray:
    """Per column: zero mean, unit std; a constant column becomes all zeros."""
    mu = x.mean(axis=0)
    sd = x.std(axis=0)
    const = sd <= 1e-12 * np.maximum(1.0, np.abs(mu))
    out = (x - mu) / np.where(const, 1.0, sd)
    out[:, const] = 0.0
    return out


def scan_features_for_segmentation(
    ranges, commands, clip=(0.0, DEFAULT_CLIP_MAX), standardize=True
) -> np.ndarray:
    """Per-frame features ``[range mean, range std, v, omega]`` for CHAMP.

    Parameters
    ----------
    ranges : (n, beams) array
        Laser ranges in metres; ``+inf`` means "no return".
    commands : (n, 2) array
        Demonstrated ``(v, omega)`` aligned with the scans (one row per scan).
    clip : (lo, hi)
        Ranges are clipped to ``[lo, hi]`` (default ``[0, 10 m]``, see
        :data:`DEFAULT_CLIP_MAX` for why 10 m; pass the sensor's ``range_min``
        as ``lo``).  A ``+inf`` beam (no return) is counted *at* ``hi``: no
        return means "free at least as far as we care", and excluding such
        beams would make a scan in open space look like the few close
        obstacles it does see (and give no value at all for an all-inf scan).
    standardize : bool
        Standardise each column to zero mean and unit std (a constant column
        becomes zeros, never NaN).  Gaussian segment models with one variance
        floor need comparable scales across columns.

    Raises
    ------
    ValueError
        On wrong shapes, NaN or ``-inf`` ranges, non-finite commands, or a bad
        clip interval.
    """
    r = np.asarray(ranges, dtype=np.float64)
    c = np.asarray(commands, dtype=np.float64)
    if r.ndim != 2 or r.shape[1] == 0:
        raise ValueError(f"ranges must be a 2-D (frames x beams) array, got shape {r.shape}")
    if c.ndim != 2 or c.shape[1] != 2:
        raise ValueError(f"commands must be a (frames x 2) array of (v, omega), got shape {c.shape}")
    if c.shape[0] != r.shape[0]:
        raise ValueError(f"ranges has {r.shape[0]} frames but commands has {c.shape[0]} rows")
    lo, hi = (float(clip[0]), float(clip[1]))
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
        raise ValueError(f"clip must be finite with 0 <= lo < hi, got {clip!r}")
    bad = np.isnan(r) | (r == -np.inf)
    if bad.any():
        f, b = np.argwhere(bad)[0]
        raise ValueError(f"ranges contain NaN or -inf (first at frame {f}, beam {b})")
    if not np.isfinite(c).all():
        f = int(np.argwhere(~np.isfinite(c))[0, 0])
        raise ValueError(f"commands contain NaN or inf (first at row {f})")
    rc = np.clip(r, lo, hi)  # +inf -> hi
    feats = np.column_stack([rc.mean(axis=1), rc.std(axis=1), c[:, 0], c[:, 1]])
    return _standardize(feats) if standardize else feats


# --------------------------------------------------------------------------
# length prior
# --------------------------------------------------------------------------


def _log1mexp(x: np.ndarray) -> np.ndarray:
    """log(1 - exp(x)) for x <= 0, accurate on both sides of -ln 2."""
    x = np.asarray(x, dtype=np.float64)
    out = np.empty_like(x)
    small = x > -math.log(2.0)
    with np.errstate(divide="ignore"):
        out[small] = np.log(-np.expm1(x[small]))
        out[~small] = np.log1p(-np.exp(x[~small]))
    return out


def _log_ndtr_diff(z0: np.ndarray, z1: np.ndarray) -> np.ndarray:
    """log(Phi(z1) - Phi(z0)) for z0 <= z1, computed on the tail side.

    When the interval lies mostly above 0 the difference of upper tails
    ``Phi(-z0) - Phi(-z1)`` is used, otherwise the lower tails; both are taken
    as ``log_ndtr(big) + log1mexp(log_ndtr(small) - log_ndtr(big))``, which
    stays finite far into either tail.  Returns -inf for an empty interval.
    """
    z0, z1 = np.broadcast_arrays(np.asarray(z0, float), np.asarray(z1, float))
    upper = (z0 + z1) > 0.0
    a = np.where(upper, -z1, z0)  # smaller argument
    b = np.where(upper, -z0, z1)  # larger argument
    lb = log_ndtr(b)
    la = log_ndtr(a)
    with np.errstate(invalid="ignore"):
        d = np.minimum(la - lb, 0.0)
    d = np.where(np.isneginf(la), -np.inf, d)
    out = lb + _log1mexp(d)
    return np.where(z1 > z0, out, -np.inf)


class LengthPrior:
    """Gaussian segment-length distribution truncated below at ``min_len``.

    ``G(L) = P(length <= L)`` and its density are those of N(mean, sigma^2)
    conditioned on ``length >= min_len``.  Everything is returned as logs:

    * :meth:`log_sf` ``log(1 - G(L))`` -- survival, 0 for ``L <= min_len``;
    * :meth:`log_mass` ``log(G(L1) - G(L0))`` -- the probability that the
      length falls in ``(L0, L1]``, the discrete ``g`` of Fearnhead & Liu
      when lengths are measured between frame time stamps;
    * :meth:`log_pdf` the continuous log density.
    """

    def __init__(self, mean: float, sigma: float, min_len: float):
        self.mean = float(mean)
        self.sigma = float(sigma)
        self.min_len = float(min_len)
        za = (self.min_len - self.mean) / self.sigma
        self._za = za
        self._log_z = float(log_ndtr(-za))  # log P(N >= min_len)

    def _z(self, L):
        return (np.asarray(L, dtype=np.float64) - self.mean) / self.sigma

    def log_sf(self, L) -> np.ndarray:
        L = np.maximum(np.asarray(L, dtype=np.float64), self.min_len)
        return log_ndtr(-self._z(L)) - self._log_z

    def log_mass(self, L0, L1) -> np.ndarray:
        L0 = np.maximum(np.asarray(L0, dtype=np.float64), self.min_len)
        L1 = np.maximum(np.asarray(L1, dtype=np.float64), self.min_len)
        return _log_ndtr_diff(self._z(L0), self._z(L1)) - self._log_z

    def log_pdf(self, L) -> np.ndarray:
        L = np.asarray(L, dtype=np.float64)
        z = self._z(L)
        out = -0.5 * z * z - 0.5 * _LOG_2PI - math.log(self.sigma) - self._log_z
        return np.where(self.min_len <= L, out, -np.inf)


# --------------------------------------------------------------------------
# segment models (BIC evidence from prefix sums)
# --------------------------------------------------------------------------


class _Prefix:
    """Prefix sums of x, x^2 (and t, t^2, t*x for the linear model)."""

    def __init__(self, x: np.ndarray, t: np.ndarray, linear: bool):
        _n, d = x.shape
        z = np.zeros((1, d))
        self.S1 = np.vstack([z, np.cumsum(x, axis=0)])
        self.S2 = np.vstack([z, np.cumsum(x * x, axis=0)])
        self.d = d
        if linear:
            tc = (t - t.mean()) / max(float(np.ptp(t)), 1e-12)
            self.T1 = np.concatenate([[0.0], np.cumsum(tc)])
            self.T2 = np.concatenate([[0.0], np.cumsum(tc * tc)])
            self.TX = np.vstack([z, np.cumsum(tc[:, None] * x, axis=0)])


def _gauss_evidence(P: _Prefix, a: np.ndarray, b: int, var_floor: float, scale: float) -> np.ndarray:
    """BIC of a diagonal Gaussian on frames [a, b) for each start in ``a``, counting
    ``scale`` effective samples per frame."""
    n = (b - a).astype(np.float64)[:, None]
    s1 = P.S1[b] - P.S1[a]
    s2 = P.S2[b] - P.S2[a]
    mu = s1 / n
    vhat = np.maximum(s2 / n - mu * mu, 0.0)  # ML variance
    var = np.maximum(vhat, var_floor)
    ll = -0.5 * n * scale * (_LOG_2PI + np.log(var) + vhat / var)
    k = 2 * P.d
    return ll.sum(axis=1) - 0.5 * k * np.log(np.maximum(n[:, 0] * scale, 1.0))


def _linear_evidence(P: _Prefix, a: np.ndarray, b: int, var_floor: float, scale: float) -> np.ndarray:
    """BIC of x_k = alpha_k + beta_k t + N(0, var_k) on frames [a, b), counting
    ``scale`` effective samples per frame."""
    n = (b - a).astype(np.float64)[:, None]
    s1 = P.S1[b] - P.S1[a]
    s2 = P.S2[b] - P.S2[a]
    t1 = (P.T1[b] - P.T1[a])[:, None]
    t2 = (P.T2[b] - P.T2[a])[:, None]
    tx = P.TX[b] - P.TX[a]
    sxx = np.maximum(s2 - s1 * s1 / n, 0.0)
    stt = np.maximum(t2 - t1 * t1 / n, 0.0)
    stx = tx - t1 * s1 / n
    with np.errstate(divide="ignore", invalid="ignore"):
        expl = np.where(stt > 1e-300, stx * stx / stt, 0.0)
    vhat = np.maximum(sxx - expl, 0.0) / n
    var = np.maximum(vhat, var_floor)
    ll = -0.5 * n * scale * (_LOG_2PI + np.log(var) + vhat / var)
    k = 3 * P.d
    return ll.sum(axis=1) - 0.5 * k * np.log(np.maximum(n[:, 0] * scale, 1.0))


_EVIDENCE = {"gauss": _gauss_evidence, "linear": _linear_evidence}
_MIN_FRAMES = {"gauss": 2, "linear": 3}


# --------------------------------------------------------------------------
# CHAMP
# --------------------------------------------------------------------------


def _positive(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return v


class Champ:
    """CHAMP changepoint detector (MAP Fearnhead-Liu with model selection).

    Parameters
    ----------
    len_mean, len_sigma : float, seconds
        Mean and std of the Gaussian segment-length prior.  Defaults 15 s and
        10 s suit APPLD demonstrations: about a minute long with ~4 contexts
        of 8-25 s each; the wide sigma keeps the prior weak.
    min_len : float, seconds
        Lower truncation of the length prior: no segment is shorter than this
        (default 3 s -- shorter than any useful context, long enough for a
        parameter search to have something to imitate).  Also CHAMP's rule
        that a changepoint candidate only enters the filter once this much
        data follows it.
    max_particles : int
        Candidate last-changepoint positions kept alive after each step
        (default 100; ~10 s of history at 10 Hz beyond ``min_len``, and far
        more than enough for segments of the prior's size since old
        candidates are pruned by their weight, not their age).
    models : sequence of {"gauss", "linear"}
        Segment models to choose from per segment (uniform model prior).
        "gauss": per-dimension mean and variance (2d parameters); "linear":
        per-dimension intercept, slope in time and variance (3d parameters).
    var_floor : float
        Floor on every fitted variance, in units of the features (default
        0.05: with standardised features, fluctuations below ~0.2 of a
        feature's spread over the whole demonstration count as noise).  It
        keeps constant or very short segments from getting unbounded
        likelihood, and limits how much a few transitional frames cost a
        very steady segment (a smaller floor makes such frames split off
        extra ``min_len``-long segments).
    correlation_time : float
        Seconds over which neighbouring frames count as one independent sample
        (default 0: every frame independent, as in CHAMP). The log-likelihood and
        the BIC sample size are scaled by frame period / correlation_time, so
        autocorrelated data do not buy an extra segment per few seconds.

    Attributes (after :meth:`fit`)
    ------------------------------
    changepoints_ : (K-1,) int array
        Frame indices where a new segment starts (0 excluded).
    changepoint_times_ : (K-1,) float array
        ``times[changepoints_]``.
    segments_ : list of (i0, i1)
        Half-open frame ranges covering ``[0, n)``.
    models_ : list of str
        Model chosen for each segment.
    log_map_ : float
        Log score of the MAP segmentation.
    """

    def __init__(
        self,
        len_mean: float = 15.0,
        len_sigma: float = 10.0,
        min_len: float = 3.0,
        max_particles: int = 100,
        models: Sequence[str] = ("gauss",),
        var_floor: float = 0.05,
        correlation_time: float = 0.0,
    ):
        self.len_mean = len_mean
        self.len_sigma = len_sigma
        self.min_len = min_len
        self.max_particles = max_particles
        self.models = models
        self.var_floor = var_floor
        self.correlation_time = correlation_time
        self._validate_params()

    # -- validation --------------------------------------------------------
    def _validate_params(self):
        _positive("len_mean", self.len_mean)
        _positive("len_sigma", self.len_sigma)
        _positive("min_len", self.min_len)
        _positive("var_floor", self.var_floor)
        ct = self.correlation_time
        if isinstance(ct, bool) or not isinstance(ct, (int, float, np.floating)) or not ct >= 0:
            raise ValueError(f"correlation_time must be a number of seconds >= 0, got {ct!r}")
        mp = self.max_particles
        if isinstance(mp, bool) or not isinstance(mp, (int, np.integer)) or mp < 1:
            raise ValueError(f"max_particles must be an integer >= 1, got {mp!r}")
        if isinstance(self.models, str):
            raise ValueError(
                f"models must be a sequence of model names, e.g. ('gauss',), got the string {self.models!r}"
            )
        models = tuple(self.models)
        if not models:
            raise ValueError("models must name at least one segment model")
        for m in models:
            if m not in _MODELS:
                raise ValueError(f"unknown segment model {m!r}; choose from {_MODELS}")
        if len(set(models)) != len(models):
            raise ValueError(f"models contains duplicates: {models!r}")

    def _validate_data(self, features, times):
        x = np.asarray(features, dtype=np.float64)
        if x.ndim != 2:
            raise ValueError(
                f"features must be a 2-D (frames x dims) array, got {x.ndim}-D with shape {x.shape}"
            )
        if x.shape[1] == 0:
            raise ValueError("features must have at least one column")
        if not np.isfinite(x).all():
            f, k = np.argwhere(~np.isfinite(x))[0]
            raise ValueError(f"features contain NaN or inf (first at frame {f}, column {k})")
        if times is None:
            raise ValueError("times are required (seconds, one per frame)")
        t = np.asarray(times, dtype=np.float64)
        if t.ndim != 1:
            raise ValueError(f"times must be 1-D, got shape {t.shape}")
        if t.shape[0] != x.shape[0]:
            raise ValueError(
                f"features have {x.shape[0]} frames but times has {t.shape[0]} entries (lengths mismatch)"
            )
        if not np.isfinite(t).all():
            raise ValueError("times contain NaN or inf")
        if x.shape[0] < 2:
            raise ValueError(f"need at least 2 frames, got {x.shape[0]} (fewer frames than min_len)")
        i = first_non_increasing(t)
        if i is not None:
            raise ValueError(
                f"times must be strictly monotone increasing; times[{i + 1}]="
                f"{t[i + 1]!r} <= times[{i}]={t[i]!r}"
            )
        return x, t

    # -- main --------------------------------------------------------------
    def fit(self, features, times) -> Champ:
        """Segment ``features`` (n x d) sampled at ``times`` (n, seconds)."""
        self._validate_params()
        x, t = self._validate_data(features, times)
        n = x.shape[0]
        models = tuple(self.models)
        M = int(self.max_particles)
        prior = LengthPrior(float(self.len_mean), float(self.len_sigma), float(self.min_len))

        # Frame i occupies [edge[i], edge[i+1]); the last one gets the median period.
        edge = np.empty(n + 1)
        edge[:n] = t
        edge[n] = t[-1] + float(np.median(np.diff(t)))
        if edge[n] - edge[0] < prior.min_len:
            raise ValueError(
                f"demonstration lasts {edge[n] - edge[0]:.3g} s, fewer frames than "
                f"min_len={prior.min_len:g} s needs"
            )

        P = _Prefix(x, t, linear="linear" in models)
        # Neighbouring frames of a demonstration are strongly correlated; treating them as
        # independent overstates the evidence for every extra segment. Frames within
        # correlation_time of each other count as one sample.
        period = float(np.median(np.diff(t)))
        scale = min(1.0, period / self.correlation_time) if self.correlation_time > 0 else 1.0
        min_frames = max(_MIN_FRAMES[m] for m in models)
        log_q = -math.log(len(models))

        pmap = np.full(n + 1, -np.inf)  # P_MAP(b): best score with a changepoint at b
        pmap[0] = 0.0
        back = np.full(n + 1, -1, dtype=np.int64)
        back_model = np.zeros(n + 1, dtype=np.int64)

        active = np.zeros(0, dtype=np.int64)  # scored (mature) candidate starts
        pending = [0]  # candidates still younger than min_len
        final = None
        for b in range(1, n + 1):
            # CHAMP's min_len rule: a candidate enters the filter once the
            # segment it starts is at least min_len long (and has enough frames).
            while pending and (edge[b] - edge[pending[0]] >= prior.min_len and b - pending[0] >= min_frames):
                active = np.append(active, pending.pop(0))
            if active.size:
                a = active
                ev = np.stack([_EVIDENCE[m](P, a, b, self.var_floor, scale) for m in models])
                qbest = np.argmax(ev, axis=0)
                ev = ev[qbest, np.arange(a.size)] + log_q
                base = ev + pmap[a]
                # Fearnhead-Liu: filtering weight of "last changepoint at a,
                # segment still running at b": (1 - G(len - 1)) * L * p(q) * P_MAP(a)
                log_sf = prior.log_sf(edge[b - 1] - edge[a])
                w = log_sf + base
                if b == n:
                    final = (a, w, qbest)
                    break
                # P_MAP(b) = max_a  w_a * g(len) / (1 - G(len - 1))
                end = base + prior.log_mass(edge[b - 1] - edge[a], edge[b] - edge[a])
                i = int(np.argmax(end))
                if np.isfinite(end[i]):
                    pmap[b] = end[i]
                    back[b] = a[i]
                    back_model[b] = qbest[i]
                # pruning: keep the M best particles by filtering weight
                if a.size > M:
                    keep = np.argpartition(-w, M - 1)[:M]
                    keep = keep[np.isfinite(w[keep])]
                    active = np.sort(a[keep])
                else:
                    active = a[np.isfinite(w)]
            if b < n and np.isfinite(pmap[b]):
                pending.append(b)

        if final is None or not np.isfinite(final[1]).any():  # pragma: no cover - guarded above
            raise ValueError("no admissible segmentation (demonstration shorter than min_len?)")
        a, w, qbest = final
        i = int(np.argmax(w))
        self.log_map_ = float(w[i])
        starts, mods = [int(a[i])], [models[int(qbest[i])]]
        cur = int(a[i])
        while cur > 0:
            mods.append(models[int(back_model[cur])])
            cur = int(back[cur])
            starts.append(cur)
        starts.reverse()
        mods.reverse()
        bounds = starts + [n]
        self.segments_ = [(bounds[k], bounds[k + 1]) for k in range(len(starts))]
        self.changepoints_ = np.asarray(starts[1:], dtype=np.int64)
        self.changepoint_times_ = t[self.changepoints_]
        self.models_ = mods
        self.n_frames_ = n
        return self

    def fit_predict(self, features, times) -> np.ndarray:
        """Fit and return the segment label (0..K-1) of every frame."""
        self.fit(features, times)
        labels = np.zeros(self.n_frames_, dtype=np.int64)
        for k, (i0, i1) in enumerate(self.segments_):
            labels[i0:i1] = k
        return labels


# --------------------------------------------------------------------------
# convenience on a Demonstration
# --------------------------------------------------------------------------


def _commands_at(scan_times, cmd_times, commands):
    """The latest command at or before each scan; scans before the first
    command take the first command (a zero there would be a one-frame outlier
    that a Gaussian segment model turns into a spurious segment)."""
    st = np.asarray(scan_times, dtype=np.float64)
    ct = np.asarray(cmd_times, dtype=np.float64).reshape(-1)
    cmd = np.asarray(commands, dtype=np.float64)
    if cmd.ndim != 2 or cmd.shape[1] != 2:
        raise ValueError(f"demo.commands must be (k x 2), got shape {cmd.shape}")
    if ct.shape[0] != cmd.shape[0]:
        raise ValueError(
            f"demo.cmd_times has {ct.shape[0]} entries but demo.commands has {cmd.shape[0]} rows"
        )
    if ct.size == 0:
        raise ValueError("demo has no commands (cmd_times is empty)")
    if (np.diff(ct) < 0).any():
        raise ValueError("demo.cmd_times must be monotone increasing")
    idx = np.maximum(np.searchsorted(ct, st, side="right") - 1, 0)
    return cmd[idx]


#: What :func:`segment` passes to :class:`Champ` unless told otherwise. Chosen by a sweep
#: over (clip_max, correlation_time, len_mean, len_sigma) on the simulated jackal_maze
#: demonstrations (human seed 0 and planted), where raw CHAMP (correlation_time 0, 10 m
#: clip) split every region into ~3 s pieces: a demonstration's frames are far from
#: independent, and distant returns announce the next region seconds before the robot
#: enters it. Treating 8 s of frames as one sample and looking 2 m around the robot put
#: CHAMP's changepoints within 1 s of the region boundaries on both.
SEGMENT_DEFAULTS = {"clip_max": 2.0, "correlation_time": 8.0, "len_mean": 20.0, "len_sigma": 15.0}


def segment(demo, clip_max: float = SEGMENT_DEFAULTS["clip_max"], **champ_kwargs):
    """Segment a demonstration into contexts; returns ``[(t0, t1), ...]`` in seconds.

    ``demo`` needs (duck typing) ``scan_times`` (n), ``ranges`` (n x beams,
    +inf = no return), ``range_min``, ``range_max``, ``cmd_times`` (k) and
    ``commands`` (k x 2).  Per scan the features are the clipped range mean
    and std (ranges clipped to ``[range_min, min(range_max, clip_max)]``,
    +inf counted at the upper clip) and the latest demonstrated command at or
    before the scan (the first command for scans before it), standardised per
    column (see :func:`scan_features_for_segmentation`).  ``champ_kwargs`` go to
    :class:`Champ`, over :data:`SEGMENT_DEFAULTS` (correlation_time=8 s,
    len_mean=20 s, len_sigma=15 s; Champ's own min_len=3 s, max_particles=100,
    models=("gauss",)).

    The slices are contiguous and half-open: the first ``t0`` is
    ``scan_times[0]``, each ``t1`` is the next slice's ``t0`` (the time stamp
    of the scan that starts it), and the last ``t1`` is the end of the
    demonstration: the latest of the last command time, the last odometry
    time (if ``demo`` has ``odom_times``) and the last scan time plus the
    median scan period, so every scan falls in a slice and no command lies
    after the end.
    """
    st = np.asarray(demo.scan_times, dtype=np.float64)
    if st.ndim != 1 or st.size < 2:
        raise ValueError(f"demo.scan_times must be 1-D with at least 2 scans, got shape {st.shape}")
    hi = min(float(demo.range_max), float(clip_max))
    lo = float(demo.range_min)
    cmds = _commands_at(st, demo.cmd_times, demo.commands)
    feats = scan_features_for_segmentation(demo.ranges, cmds, clip=(lo, hi))
    options = {k: v for k, v in SEGMENT_DEFAULTS.items() if k != "clip_max"}
    options.update(champ_kwargs)
    champ = Champ(**options).fit(feats, st)
    end = float(st[-1]) + float(np.median(np.diff(st)))
    for name in ("cmd_times", "odom_times"):  # odom_times is optional
        other = np.asarray(getattr(demo, name, ()), dtype=np.float64).reshape(-1)
        if other.size:
            end = max(end, float(other[-1]))
    bounds = [float(st[0])] + [float(st[i]) for i in champ.changepoints_] + [end]
    return [(bounds[k], bounds[k + 1]) for k in range(len(bounds) - 1)]
