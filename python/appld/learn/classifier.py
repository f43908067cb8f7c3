"""The context classifier f_φ (paper §III-C).

:class:`ContextClassifier` is the paper's "two-layer neural network with ReLU": a
  scikit-learn ``MLPClassifier`` behind a ``StandardScaler``.  :meth:`ContextClassifier.to_dict`
  exports it as plain JSON-serialisable lists, and :func:`forward` evaluates that dict with
  numpy as a plain forward pass (x → (x − mean)/scale → affine+ReLU layers → affine →
  softmax/logistic → class), equal to scikit-learn's ``predict``; a C++ deployment
  reproduces it from the same dict.
- :class:`ModeFilter` / :func:`mode_filter` are eq. 3: the context reported at time t is
  the mode of the last ``window`` predictions.
- :func:`train_context_classifier` labels a demonstration's scans by segment and trains
  the classifier, reporting accuracy on a time-blocked held-out split.

Exported classifier layout (``ContextClassifier.to_dict``; every array a nested list of
floats, row-major)::

    format            "appld.context_classifier"
    version           1
    feature_spec      {"bins": int, "clip": float} or None (unknown feature source)
    n_features        F (== feature_spec["bins"] when feature_spec is given)
    classes           [int] * K, K >= 2, distinct; prediction j means context classes[j]
    activation        "relu" (hidden layers)
    output_activation "softmax" when K > 2, "logistic" when K == 2
    scaler_mean       [F]
    scaler_scale      [F], all > 0
    coefs             L matrices (L >= 1); coefs[0] is F × H1, coefs[i] is H_i × H_{i+1},
                      coefs[L-1] is H_{L-1} × O with O = K (softmax) or 1 (logistic)
    intercepts        L vectors; intercepts[i] has coefs[i]'s column count

Forward pass for one feature row x (length F)::

    a = (x - scaler_mean) / scaler_scale
    for i in 0 .. L-2:  a = max(0, a @ coefs[i] + intercepts[i])
    z = a @ coefs[L-1] + intercepts[L-1]
    softmax:  class = classes[argmax_j z_j]           (first maximum on ties)
    logistic: class = classes[1] if z_0 > 0 else classes[0]

(numpy here applies softmax / the logistic function before deciding, as scikit-learn
does, so it matches ``predict`` bit for bit; deciding on the logits is the same decision
except for logits that agree to within rounding.)
"""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Sequence

import numpy as np

from appld.learn.features import FeatureSpec

FORMAT = "appld.context_classifier"
FORMAT_VERSION = 1


def _as_list(a: np.ndarray):
    return np.asarray(a, dtype=np.float64).tolist()


def _array(value, name: str, ndim: int) -> np.ndarray:
    """``value`` as a finite float64 array of ``ndim`` dimensions, or ValueError naming it."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be a rectangular array of numbers ({e})") from None
    if arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-D, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} holds non-finite values")
    return arr


def _validate_export(d) -> dict:
    """Checks an exported classifier dict; returns {"spec", "classes", "mean", "scale",
    "coefs", "intercepts", "output"} as numpy arrays.  Raises ValueError naming the field."""
    if not isinstance(d, dict):
        raise ValueError(f"classifier must be a dict, got {type(d).__name__}")
    required = (
        "format",
        "version",
        "feature_spec",
        "n_features",
        "classes",
        "activation",
        "output_activation",
        "scaler_mean",
        "scaler_scale",
        "coefs",
        "intercepts",
    )
    missing = [k for k in required if k not in d]
    if missing:
        raise ValueError(f"classifier dict is missing {', '.join(missing)}")
    extra = sorted(set(d) - set(required))
    if extra:
        raise ValueError(f"classifier dict has unknown keys {', '.join(map(str, extra))}")
    if d["format"] != FORMAT:
        raise ValueError(f"format must be {FORMAT!r}, got {d['format']!r}")
    if d["version"] != FORMAT_VERSION or isinstance(d["version"], bool):
        raise ValueError(f"version must be {FORMAT_VERSION}, got {d['version']!r}")
    spec = None if d["feature_spec"] is None else FeatureSpec.from_dict(d["feature_spec"])

    nf = d["n_features"]
    if isinstance(nf, bool) or not isinstance(nf, numbers.Integral) or nf < 1:
        raise ValueError(f"n_features must be a positive integer, got {nf!r}")
    nf = int(nf)
    if spec is not None and spec.bins != nf:
        raise ValueError(f"n_features ({nf}) must equal feature_spec.bins ({spec.bins})")

    classes = d["classes"]
    if not isinstance(classes, (list, tuple)) or any(
        isinstance(c, bool) or not isinstance(c, numbers.Integral) for c in classes
    ):
        raise ValueError(f"classes must be a list of integers, got {classes!r}")
    if len(classes) < 2:
        raise ValueError(f"classes must list at least two contexts, got {list(classes)}")
    if len(set(classes)) != len(classes):
        raise ValueError(f"classes must be distinct, got {list(classes)}")
    classes = np.array([int(c) for c in classes], dtype=np.int64)
    k = len(classes)

    if d["activation"] != "relu":
        raise ValueError(f"activation must be 'relu', got {d['activation']!r}")
    want_out = "logistic" if k == 2 else "softmax"
    if d["output_activation"] != want_out:
        raise ValueError(
            f"output_activation must be {want_out!r} for {k} classes, got {d['output_activation']!r}"
        )

    mean = _array(d["scaler_mean"], "scaler_mean", 1)
    scale = _array(d["scaler_scale"], "scaler_scale", 1)
    for name, arr in (("scaler_mean", mean), ("scaler_scale", scale)):
        if arr.shape != (nf,):
            raise ValueError(f"{name} must have n_features = {nf} entries, got shape {arr.shape}")
    if not np.all(scale > 0):
        raise ValueError("scaler_scale must be positive")

    for key in ("coefs", "intercepts"):
        if not isinstance(d[key], (list, tuple)) or len(d[key]) == 0:
            raise ValueError(f"{key} must be a non-empty list of layers")
    if len(d["coefs"]) != len(d["intercepts"]):
        raise ValueError(f"coefs has {len(d['coefs'])} layers but intercepts has {len(d['intercepts'])}")
    coefs, intercepts = [], []
    width = nf
    n_layers = len(d["coefs"])
    out_width = 1 if k == 2 else k
    for i, (w, b) in enumerate(zip(d["coefs"], d["intercepts"])):
        w = _array(w, f"coefs[{i}]", 2)
        b = _array(b, f"intercepts[{i}]", 1)
        if w.shape[0] != width:
            raise ValueError(
                f"coefs[{i}] must have {width} rows (the previous layer's width), got shape {w.shape}"
            )
        if w.shape[1] < 1:
            raise ValueError(f"coefs[{i}] has no columns")
        if i == n_layers - 1 and w.shape[1] != out_width:
            raise ValueError(
                f"coefs[{i}] (the output layer) must have {out_width} columns "
                f"for {k} classes, got shape {w.shape}"
            )
        if b.shape != (w.shape[1],):
            raise ValueError(f"intercepts[{i}] must have {w.shape[1]} entries, got shape {b.shape}")
        coefs.append(w)
        intercepts.append(b)
        width = w.shape[1]
    return {
        "spec": spec,
        "classes": classes,
        "mean": mean,
        "scale": scale,
        "coefs": coefs,
        "intercepts": intercepts,
        "output": want_out,
    }


def _forward_proba(m: dict, features) -> np.ndarray:
    """Class probabilities (n × K) from validated export arrays, step for step as
    scikit-learn's StandardScaler.transform + MLPClassifier.predict_proba."""
    from scipy.special import expit

    x = np.array(features, dtype=np.float64)  # a copy: scaled in place below
    if x.ndim != 2 or x.shape[1] != m["mean"].shape[0]:
        raise ValueError(f"features must be n × {m['mean'].shape[0]}, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("features must be finite")
    x -= m["mean"]
    x /= m["scale"]
    a = x
    last = len(m["coefs"]) - 1
    for i, (w, b) in enumerate(zip(m["coefs"], m["intercepts"])):
        a = a @ w
        a += b
        if i != last:
            np.maximum(a, 0, out=a)
    if m["output"] == "logistic":
        p = expit(a).ravel()
        return np.vstack([1 - p, p]).T
    tmp = a - a.max(axis=1)[:, np.newaxis]
    np.exp(tmp, out=a)
    a /= a.sum(axis=1)[:, np.newaxis]
    return a


def _decide(m: dict, proba: np.ndarray) -> np.ndarray:
    if m["output"] == "logistic":
        return m["classes"][(proba[:, 1] > 0.5).astype(np.int64)]
    return m["classes"][np.argmax(proba, axis=1)]


def forward(model: dict, features) -> np.ndarray:
    """Predicted contexts (n, int64) of an exported classifier dict (see the module
    docstring for the layout) on an n × F feature array: the plain forward pass a C++
    deployment implements.  Validates the dict first (ValueError naming the field)."""
    m = _validate_export(model)
    return _decide(m, _forward_proba(m, features))


class ContextClassifier:
    """f_φ: a two-layer ReLU MLP on standardised scan features (scikit-learn style).

    ``hidden`` are the hidden layer widths (two layers by default, as in the paper);
    training is ``MLPClassifier(activation="relu", solver="adam", alpha, learning_rate_init,
    max_iter, random_state=seed, early_stopping=False)``, deterministic for a given seed
    and data.  Labels must be integers (context indices), at least two distinct ones.
    After fitting: ``classes_``, ``n_iter_``, ``converged_`` (False when training stopped
    at ``max_iter``; the ConvergenceWarning is recorded there rather than emitted).

    A classifier built by :meth:`from_dict` has no scikit-learn estimator; it predicts
    with :func:`forward` from the exported arrays, which gives the same answers.
    """

    def __init__(
        self,
        hidden: Sequence[int] = (64, 64),
        *,
        alpha: float = 1e-4,
        learning_rate_init: float = 1e-3,
        max_iter: int = 1000,
        seed: int = 0,
        spec: FeatureSpec | None = None,
    ):
        hidden = tuple(hidden)
        if not hidden or any(
            isinstance(h, bool) or not isinstance(h, numbers.Integral) or h < 1 for h in hidden
        ):
            raise ValueError(f"hidden must be a non-empty sequence of positive integers, got {hidden}")
        if not (isinstance(max_iter, numbers.Integral) and max_iter >= 1):
            raise ValueError(f"max_iter must be a positive integer, got {max_iter!r}")
        if spec is not None and not isinstance(spec, FeatureSpec):
            raise TypeError(f"spec must be a FeatureSpec or None, got {type(spec).__name__}")
        self.hidden = tuple(int(h) for h in hidden)
        self.alpha = float(alpha)
        self.learning_rate_init = float(learning_rate_init)
        self.max_iter = int(max_iter)
        self.seed = int(seed)
        self.spec = spec
        self._scaler = None
        self._mlp = None
        self._export = None  # validated export arrays, used by forward()

    # -- training

    def fit(self, features, labels) -> ContextClassifier:
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.neural_network import MLPClassifier
        from sklearn.preprocessing import StandardScaler

        x = np.ascontiguousarray(features, dtype=np.float64)
        if x.ndim != 2 or x.shape[0] == 0 or x.shape[1] == 0:
            raise ValueError(f"features must be a non-empty n × F array, got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError("features must be finite")
        if self.spec is not None and x.shape[1] != self.spec.bins:
            raise ValueError(f"features have {x.shape[1]} columns but spec.bins is {self.spec.bins}")
        y = np.asarray(labels)
        if y.shape != (x.shape[0],):
            raise ValueError(f"labels must be one per feature row ({x.shape[0]}), got shape {y.shape}")
        if y.dtype == bool or not np.issubdtype(y.dtype, np.integer):
            raise ValueError(f"labels must be integers (context indices), got dtype {y.dtype}")
        y = y.astype(np.int64)
        if np.unique(y).size < 2:
            raise ValueError(
                "labels must contain at least two contexts (with one context there is nothing to predict)"
            )

        scaler = StandardScaler().fit(x)
        mlp = MLPClassifier(
            hidden_layer_sizes=self.hidden,
            activation="relu",
            solver="adam",
            alpha=self.alpha,
            learning_rate_init=self.learning_rate_init,
            max_iter=self.max_iter,
            random_state=self.seed,
            early_stopping=False,
        )
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ConvergenceWarning)
            mlp.fit(scaler.transform(x), y)
        self.converged_ = not any(issubclass(w.category, ConvergenceWarning) for w in caught)
        for w in caught:  # re-emit anything else
            if not issubclass(w.category, ConvergenceWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        self._scaler, self._mlp = scaler, mlp
        self.n_iter_ = int(mlp.n_iter_)
        self._export = _validate_export(self._build_dict())
        self.classes_ = self._export["classes"].copy()
        return self

    def _check_fitted(self):
        if self._export is None:
            raise RuntimeError("ContextClassifier is not fitted (call fit or from_dict)")

    # -- prediction

    def predict(self, features) -> np.ndarray:
        """Context per feature row (int64).  scikit-learn's predict when trained here,
        :func:`forward` when loaded from a dict."""
        self._check_fitted()
        if self._mlp is None:
            return _decide(self._export, _forward_proba(self._export, features))
        x = self._checked(features)
        return np.asarray(self._mlp.predict(self._scaler.transform(x)), dtype=np.int64)

    def predict_proba(self, features) -> np.ndarray:
        """n × K probabilities, columns in ``classes_`` order."""
        self._check_fitted()
        if self._mlp is None:
            return _forward_proba(self._export, features)
        return self._mlp.predict_proba(self._scaler.transform(self._checked(features)))

    def forward(self, features) -> np.ndarray:
        """Prediction by the plain numpy forward pass over the exported arrays."""
        self._check_fitted()
        return _decide(self._export, _forward_proba(self._export, features))

    def _checked(self, features) -> np.ndarray:
        x = np.asarray(features, dtype=np.float64)
        f = self._export["mean"].shape[0]
        if x.ndim != 2 or x.shape[1] != f:
            raise ValueError(f"features must be n × {f}, got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError("features must be finite")
        return x

    # -- export

    def _build_dict(self) -> dict:
        mlp, scaler = self._mlp, self._scaler
        classes = [int(c) for c in mlp.classes_]
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "feature_spec": None if self.spec is None else self.spec.to_dict(),
            "n_features": int(scaler.mean_.shape[0]),
            "classes": classes,
            "activation": "relu",
            "output_activation": str(mlp.out_activation_),
            "scaler_mean": _as_list(scaler.mean_),
            "scaler_scale": _as_list(scaler.scale_),
            "coefs": [_as_list(w) for w in mlp.coefs_],
            "intercepts": [_as_list(b) for b in mlp.intercepts_],
        }

    def to_dict(self) -> dict:
        """Everything a deployment needs, as plain JSON-serialisable values (layout in the
        module docstring).  A fresh dict each call."""
        self._check_fitted()
        m = self._export
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "feature_spec": None if m["spec"] is None else m["spec"].to_dict(),
            "n_features": int(m["mean"].shape[0]),
            "classes": [int(c) for c in m["classes"]],
            "activation": "relu",
            "output_activation": m["output"],
            "scaler_mean": _as_list(m["mean"]),
            "scaler_scale": _as_list(m["scale"]),
            "coefs": [_as_list(w) for w in m["coefs"]],
            "intercepts": [_as_list(b) for b in m["intercepts"]],
        }

    @classmethod
    def from_dict(cls, d) -> ContextClassifier:
        """A classifier from :meth:`to_dict` output (e.g. after a JSON round trip).
        Raises ValueError naming the field for missing keys, wrong shapes or values."""
        m = _validate_export(d)
        hidden = tuple(w.shape[1] for w in m["coefs"][:-1]) or (1,)
        obj = cls(hidden=hidden, spec=m["spec"])
        obj._export = m
        obj.classes_ = m["classes"].copy()
        return obj

    def __repr__(self):
        state = "unfitted" if self._export is None else f"classes={list(self.classes_)}"
        return f"ContextClassifier(hidden={self.hidden}, seed={self.seed}, {state})"
