"""Independent reference implementations, in numpy, of what the C++ library owns: the
classifier's forward pass over an exported dict and the mode filter B_φ (eq. 3). The tests
check the library against them; the package itself never uses them."""

from __future__ import annotations

import numbers
from collections import Counter, deque

import numpy as np
from scipy.special import expit


def _check_window(window) -> int:
    if isinstance(window, bool) or not isinstance(window, numbers.Integral):
        raise ValueError(f"window must be a positive integer, got {window!r}")
    if window < 1:
        raise ValueError(f"window must be at least 1, got {window}")
    return int(window)


class ModeFilter:
    """B_φ (eq. 3): the mode of the last ``window`` predictions.

    ``update(prediction)`` appends one prediction and returns the filtered context.
    Until ``window`` predictions have arrived the mode is over those seen so far.

    Tie rule (deterministic): among the predictions tied for the highest count, keep the
    currently active context (the previous output) if it is one of them; otherwise take
    the tied prediction that occurred most recently in the window.  So a context switches
    only when another context strictly out-counts it in the window (or the active one has
    left the window entirely and a tie remains).  window = 1 is the identity.
    """

    def __init__(self, window: int):
        self.window = _check_window(window)
        self.reset()

    def reset(self) -> None:
        """Forget all predictions and the active context."""
        self._buf: deque = deque(maxlen=self.window)
        self._counts: Counter = Counter()
        self.active = None

    def update(self, prediction):
        if len(self._buf) == self.window:
            old = self._buf[0]
            self._counts[old] -= 1
            if self._counts[old] == 0:
                del self._counts[old]
        self._buf.append(prediction)
        self._counts[prediction] += 1
        best = max(self._counts.values())
        tied = [c for c, n in self._counts.items() if n == best]
        if len(tied) == 1:
            self.active = tied[0]
        elif self.active not in tied:
            tied_set = set(tied)
            for c in reversed(self._buf):
                if c in tied_set:
                    self.active = c
                    break
        return self.active


def mode_filter(predictions, window: int) -> np.ndarray:
    """Offline :class:`ModeFilter`: the filtered context for every prediction of a 1-D
    sequence, identical to feeding them one by one to a fresh ``ModeFilter(window)``.

    Window counts are vectorised (cumulative one-hot sums); only frames with a tie for
    the top count, whose answer depends on the previous output, are resolved in a loop.
    """
    window = _check_window(window)
    pred = np.asarray(predictions)
    if pred.ndim != 1:
        raise ValueError(f"predictions must be 1-D, got shape {pred.shape}")
    n = pred.size
    if n == 0:
        return pred.copy()
    values, codes = np.unique(pred, return_inverse=True)
    codes = codes.reshape(-1)
    k = values.size
    onehot = np.zeros((n + 1, k), dtype=np.int64)
    onehot[np.arange(1, n + 1), codes] = 1
    cum = np.cumsum(onehot, axis=0)
    lo = np.maximum(np.arange(1, n + 1) - window, 0)
    counts = cum[1:] - cum[lo]  # counts[t] over pred[max(0,t-p+1) .. t]
    best = counts.max(axis=1)
    is_top = counts == best[:, None]
    n_top = is_top.sum(axis=1)
    out = np.argmax(counts, axis=1)  # right wherever the top is unique
    for t in np.flatnonzero(n_top > 1):  # t >= 1: a single frame cannot tie
        prev = out[t - 1]
        if is_top[t, prev]:
            out[t] = prev
        else:
            for i in range(t, max(t - window, -1), -1):
                if is_top[t, codes[i]]:
                    out[t] = codes[i]
                    break
    return values[out]


def forward(export: dict, features) -> np.ndarray:
    """Contexts (int64) of an exported classifier dict on an n × F feature array, step for
    step as scikit-learn's StandardScaler.transform + MLPClassifier.predict (softmax or the
    logistic function before deciding, as scikit-learn does)."""
    x = (np.asarray(features, dtype=np.float64) - export["scaler_mean"]) / np.asarray(export["scaler_scale"])
    coefs = [np.asarray(w, dtype=np.float64) for w in export["coefs"]]
    for i, (w, b) in enumerate(zip(coefs, export["intercepts"])):
        x = x @ w + np.asarray(b)
        if i != len(coefs) - 1:
            x = np.maximum(x, 0)
    classes = np.asarray(export["classes"], dtype=np.int64)
    if export["output_activation"] == "logistic":
        return classes[(expit(x).ravel() > 0.5).astype(np.int64)]
    p = np.exp(x - x.max(axis=1)[:, np.newaxis])
    p /= p.sum(axis=1)[:, np.newaxis]
    return classes[np.argmax(p, axis=1)]
