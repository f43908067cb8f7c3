"""The context classifier f_φ (paper §III-C): :class:`ContextClassifier` is the paper's
"two-layer neural network with ReLU", a scikit-learn ``MLPClassifier`` behind a
``StandardScaler``. :meth:`ContextClassifier.to_dict` exports it as plain
JSON-serialisable lists, the model file's ``classifier``; the C++ library validates that
export and evaluates it (``cpp/include/appld/deploy/context_classifier.hpp``), in
deployment and for :meth:`appld.Model.predict_context` alike.

Exported classifier layout (every array a nested list of floats, row-major)::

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
"""

from __future__ import annotations

import copy
import numbers
import warnings
from collections.abc import Sequence

import numpy as np

from appld.learn.features import FeatureSpec

FORMAT = "appld.context_classifier"
FORMAT_VERSION = 1


def _as_list(a: np.ndarray):
    return np.asarray(a, dtype=np.float64).tolist()


class ContextClassifier:
    """f_φ: a two-layer ReLU MLP on standardised scan features (scikit-learn style).

    ``hidden`` are the hidden layer widths (two layers by default, as in the paper);
    training is ``MLPClassifier(activation="relu", solver="adam", alpha, learning_rate_init,
    max_iter, random_state=seed, early_stopping=False)``, deterministic for a given seed
    and data.  Labels must be integers (context indices), at least two distinct ones.
    After fitting: ``classes_``, ``n_iter_``, ``converged_`` (False when training stopped
    at ``max_iter``; the ConvergenceWarning is recorded there rather than emitted).

    The exported arrays (:meth:`to_dict`) are what the model file carries; the C++
    library's forward pass evaluates them (``appld_model_predict_*``, through
    :meth:`appld.Model.predict_context`), exactly as the robot does. A classifier read back
    from a model file holds only those arrays: it has no scikit-learn estimator, so it
    exports but does not predict by itself.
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
        self._export = None  # the exported dict (to_dict)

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
        self._export = self._build_dict()
        self.classes_ = np.array(self._export["classes"], dtype=np.int64)
        return self

    def _check_fitted(self):
        if self._export is None:
            raise RuntimeError("ContextClassifier is not fitted (call fit)")

    def _check_estimator(self):
        self._check_fitted()
        if self._mlp is None:
            raise RuntimeError(
                "this classifier was read from a model file and has no scikit-learn estimator; "
                "predict through the model (Model.predict_context, the C++ forward pass)"
            )

    # -- prediction (scikit-learn, for the training report)

    def predict(self, features) -> np.ndarray:
        """Context per feature row (int64), scikit-learn's predict."""
        self._check_estimator()
        return np.asarray(self._mlp.predict(self._scaler.transform(self._checked(features))), dtype=np.int64)

    def predict_proba(self, features) -> np.ndarray:
        """n × K probabilities, columns in ``classes_`` order."""
        self._check_estimator()
        return self._mlp.predict_proba(self._scaler.transform(self._checked(features)))

    def _checked(self, features) -> np.ndarray:
        x = np.asarray(features, dtype=np.float64)
        f = self._export["n_features"]
        if x.ndim != 2 or x.shape[1] != f:
            raise ValueError(f"features must be n × {f}, got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError("features must be finite")
        return x

    # -- export

    def _build_dict(self) -> dict:
        mlp, scaler = self._mlp, self._scaler
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "feature_spec": None if self.spec is None else self.spec.to_dict(),
            "n_features": int(scaler.mean_.shape[0]),
            "classes": [int(c) for c in mlp.classes_],
            "activation": "relu",
            "output_activation": str(mlp.out_activation_),
            "scaler_mean": _as_list(scaler.mean_),
            "scaler_scale": _as_list(scaler.scale_),
            "coefs": [_as_list(w) for w in mlp.coefs_],
            "intercepts": [_as_list(b) for b in mlp.intercepts_],
        }

    def to_dict(self) -> dict:
        """Everything a deployment needs, as plain JSON-serialisable values (layout in the
        module docstring).  A fresh copy each call."""
        self._check_fitted()
        return copy.deepcopy(self._export)

    @classmethod
    def _from_export(cls, d: dict, spec: FeatureSpec) -> ContextClassifier:
        """The classifier of a model file whose contents the C library has validated."""
        obj = cls(hidden=tuple(len(b) for b in d["intercepts"][:-1]) or (1,), spec=spec)
        obj._export = copy.deepcopy(d)
        obj.classes_ = np.array(d["classes"], dtype=np.int64)
        return obj

    def __repr__(self):
        state = "unfitted" if self._export is None else f"classes={list(self.classes_)}"
        return f"ContextClassifier(hidden={self.hidden}, seed={self.seed}, {state})"
