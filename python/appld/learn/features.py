"""Context features (paper §III-C): :func:`scan_features` computes, through the C++ core
(``appld_scan_features``), the features the classifier sees: per angular sector the
smallest valid range, clipped and divided by the clip distance, so training here and
deployment in C++ share one definition (see ``cpp/include/appld/scan_features.hpp``).
"""

from __future__ import annotations

import functools
import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from appld.native.binding import check, ffi, lib


@dataclass(frozen=True)
class FeatureSpec:
    """How scans become classifier features: ``bins`` equal angular sectors, ranges
    clipped at ``clip`` metres (no return counts as ``clip``), divided by ``clip``.

    The 2 m clip looks at the robot's immediate surroundings: on the simulated maze
    demonstration it raised the time-blocked held-out accuracy from 0.58 (5 m) to 0.89,
    because distant returns show the next region while the robot is still in this one
    (measured with train_context_classifier on the human seed-0 demonstration)."""

    bins: int = field(default_factory=lambda: _default_spec()[0])
    clip: float = field(default_factory=lambda: _default_spec()[1])

    def __post_init__(self):
        if isinstance(self.bins, bool) or not isinstance(self.bins, numbers.Integral):
            raise ValueError(f"FeatureSpec.bins must be an integer, got {self.bins!r}")
        if self.bins < 1:
            raise ValueError(f"FeatureSpec.bins must be at least 1, got {self.bins}")
        if isinstance(self.clip, bool) or not isinstance(self.clip, numbers.Real):
            raise ValueError(f"FeatureSpec.clip must be a number, got {self.clip!r}")
        if not (math.isfinite(self.clip) and self.clip > 0):
            raise ValueError(f"FeatureSpec.clip must be positive and finite, got {self.clip}")
        object.__setattr__(self, "bins", int(self.bins))
        object.__setattr__(self, "clip", float(self.clip))

    def to_dict(self) -> dict:
        return {"bins": self.bins, "clip": self.clip}


@functools.cache
def _default_spec() -> tuple[int, float]:
    """The C library's default feature spec (``appld_feature_spec_default``)."""
    bins, clip = ffi.new("int32_t *"), ffi.new("double *")
    lib().appld_feature_spec_default(bins, clip)
    return int(bins[0]), float(clip[0])


def scan_features(ranges, range_min: float, range_max: float, spec: FeatureSpec | None = None) -> np.ndarray:
    """Classifier features of one scan (1-D, ``beams``) or a batch (2-D, n × beams).

    Returns an (n, bins) float64 array (n = 1 for a single scan), every value in [0, 1]
    (1 = nothing within ``spec.clip`` in that sector).  Ranges outside
    [range_min, range_max], inf and NaN count as no return.  Computed per row by the C++
    core; the input is converted to C-contiguous float64 once (no copy when it already
    is).  Bad input (bins > beams, empty scans) is a ValueError.
    """
    spec = FeatureSpec() if spec is None else spec
    if not isinstance(spec, FeatureSpec):
        raise TypeError(f"spec must be a FeatureSpec, got {type(spec).__name__}")
    arr = np.ascontiguousarray(ranges, dtype=np.float64)
    if arr.ndim == 1:
        arr = arr[np.newaxis, :]
    if arr.ndim != 2:
        raise ValueError(f"ranges must be one scan (1-D) or a batch (2-D), got shape {arr.shape}")
    n, beams = arr.shape
    if beams == 0:
        raise ValueError("ranges has no beams")
    out = np.empty((n, spec.bins), dtype=np.float64)
    if n == 0:
        return out
    rmin, rmax = float(range_min), float(range_max)
    c = lib()
    src = ffi.cast("double *", ffi.from_buffer(arr))
    dst = ffi.cast("double *", ffi.from_buffer(out))
    for i in range(n):
        check(
            c.appld_scan_features(
                src + i * beams, beams, rmin, rmax, spec.bins, spec.clip, dst + i * spec.bins
            )
        )
    return out
