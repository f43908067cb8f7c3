"""The tuned model: planner parameters per context, the context classifier, and how to
switch between them — written as JSON (no pickle; loading never runs code from the file)
and read back by Python here and by the C++ deployment.

File layout (``format`` "appld.model", ``version`` 1)::

    planner          "dwa" | "eband"
    param_names      the planner's tunable parameters, in spec order
    default_params   {name: value}
    no_context       {"params": {name: value}, "loss": float}     one θ for the whole demo
    contexts         [{"name", "params": {name: value}, "segments": [[t0, t1], ...],
                       "loss", "default_loss", "no_context_loss"}]  in order of first appearance
    classifier       appld.learn.classifier's exported classifier (its classes are context indices),
                     or null when there is a single context
    feature_spec     {"bins": int, "clip": float}
    window           p, the mode filter's window (in scan frames)
    scan             {"beams", "angle_min", "angle_increment", "range_min", "range_max"}
    report           training facts (segmentation, accuracies, evaluations, wall time)
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

from appld.learn.classifier import ContextClassifier
from appld.learn.features import FeatureSpec, scan_features
from appld.learn.mode_filter import mode_filter
from appld.native.planning import LocalPlanner, planner_spec

FORMAT = "appld.model"
FORMAT_VERSION = 1


@dataclass
class Context:
    """One context: its tuned parameters, where it occurred, and its BC losses."""

    name: str
    params: dict
    segments: list
    loss: float
    default_loss: float
    no_context_loss: float

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "params": dict(self.params),
            "segments": [[float(a), float(b)] for a, b in self.segments],
            "loss": self.loss,
            "default_loss": self.default_loss,
            "no_context_loss": self.no_context_loss,
        }


@dataclass
class Model:
    """What `appld.tune` returns; see the module docstring for the file layout."""

    planner: str
    param_names: list
    default_params: dict
    no_context: dict
    contexts: list
    classifier: ContextClassifier | None
    feature_spec: FeatureSpec
    window: int
    scan: dict
    report: dict = field(default_factory=dict)

    def params_for(self, context: int) -> dict:
        """θ* of context index `context`."""
        if not isinstance(context, (int, np.integer)) or not 0 <= context < len(self.contexts):
            raise ValueError(f"context must be an index in 0..{len(self.contexts) - 1}, got {context!r}")
        return dict(self.contexts[int(context)].params)

    def features(self, scans) -> np.ndarray:
        """Classifier features of scans (n × beams, or one scan)."""
        scans = np.asarray(scans, dtype=np.float64)
        beams = scans.shape[-1]
        if beams != self.scan["beams"]:
            raise ValueError(f"the model was trained on {self.scan['beams']}-beam scans, got {beams} beams")
        return scan_features(scans, self.scan["range_min"], self.scan["range_max"], self.feature_spec)

    def predict_context(self, scans_or_features) -> np.ndarray:
        """f_φ's context per frame (no mode filter) from scans (n × beams) or features
        (n × bins)."""
        x = np.atleast_2d(np.asarray(scans_or_features, dtype=np.float64))
        if x.shape[1] == self.scan["beams"]:
            x = self.features(x)
        elif x.shape[1] != self.feature_spec.bins:
            raise ValueError(
                f"expected scans with {self.scan['beams']} beams or features with "
                f"{self.feature_spec.bins} bins, got {x.shape[1]} columns"
            )
        if self.classifier is None:
            return np.zeros(len(x), dtype=np.int64)
        return np.asarray(self.classifier.predict(x), dtype=np.int64)

    def filtered_contexts(self, scans_or_features) -> np.ndarray:
        """B_φ: the mode of the last `window` predictions, per frame (eq. 3)."""
        return mode_filter(self.predict_context(scans_or_features), self.window)

    def planner_for(self, context: int) -> LocalPlanner:
        """A plain planner with context `context`'s parameters."""
        return LocalPlanner(self.params_for(context), kind=self.planner)

    def adaptive_planner(self):
        """The C++ deployment of this model: classify, mode-filter, switch θ, plan."""
        from appld.native.deploy import AdaptivePlanner

        return AdaptivePlanner(self)

    def to_dict(self) -> dict:
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "planner": self.planner,
            "param_names": list(self.param_names),
            "default_params": dict(self.default_params),
            "no_context": {"params": dict(self.no_context["params"]), "loss": self.no_context["loss"]},
            "contexts": [c.to_dict() for c in self.contexts],
            "classifier": None if self.classifier is None else self.classifier.to_dict(),
            "feature_spec": self.feature_spec.to_dict(),
            "window": int(self.window),
            "scan": dict(self.scan),
            "report": _plain(self.report),
        }

    def save(self, path) -> None:
        text = json.dumps(self.to_dict(), indent=1, allow_nan=True)
        tmp = f"{os.fspath(path)}.tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)

    @classmethod
    def from_dict(cls, d) -> Model:
        return _parse(d)


def load_model(path) -> Model:
    """Reads a model file written by `Model.save`; a truncated or tampered file is a
    ValueError naming the problem."""
    try:
        with open(path) as f:
            d = json.load(f)
    except FileNotFoundError:
        raise ValueError(f"model file {path} does not exist") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"model file {path} is not valid JSON (truncated?): {e}") from None
    try:
        return _parse(d)
    except ValueError as e:
        raise ValueError(f"model file {path}: {e}") from None


def _require(d, key, kind, where="model"):
    if not isinstance(d, dict) or key not in d:
        raise ValueError(f"{where} is missing '{key}'")
    value = d[key]
    if kind is float:
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise ValueError(f"{where}.{key} must be a number")
        return float(value)
    if not isinstance(value, kind):
        raise ValueError(f"{where}.{key} must be a {kind.__name__}")
    return value


def _params(d, spec, where):
    if not isinstance(d, dict):
        raise ValueError(f"{where} must be a mapping of parameter names to values")
    names = [p.name for p in spec]
    if sorted(d) != sorted(names):
        raise ValueError(f"{where} must hold exactly the parameters {names}, got {sorted(d)}")
    out = {}
    for p in spec:
        v = d[p.name]
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            raise ValueError(f"{where}.{p.name} must be a finite number")
        if not p.lower <= v <= p.upper:
            raise ValueError(f"{where}.{p.name} = {v} is outside [{p.lower}, {p.upper}]")
        if p.integer and v != int(v):
            raise ValueError(f"{where}.{p.name} must be an integer")
        out[p.name] = int(v) if p.integer else float(v)
    return out


def _parse(d) -> Model:
    if not isinstance(d, dict):
        raise ValueError("the model must be a JSON object")
    if d.get("format") != FORMAT:
        raise ValueError(f"not an APPLD model (format is {d.get('format')!r}, expected {FORMAT!r})")
    if d.get("version") != FORMAT_VERSION:
        raise ValueError(f"unsupported model version {d.get('version')!r} (this is version {FORMAT_VERSION})")
    kind = _require(d, "planner", str)
    spec = planner_spec(kind)
    names = _require(d, "param_names", list)
    if names != [p.name for p in spec]:
        raise ValueError(f"param_names {names} do not match the {kind} planner's {[p.name for p in spec]}")
    default = _params(_require(d, "default_params", dict), spec, "default_params")
    nc = _require(d, "no_context", dict)
    no_context = {
        "params": _params(_require(nc, "params", dict, "no_context"), spec, "no_context.params"),
        "loss": _require(nc, "loss", float, "no_context"),
    }
    contexts = []
    raw = _require(d, "contexts", list)
    if not raw:
        raise ValueError("the model has no contexts")
    for k, c in enumerate(raw):
        where = f"contexts[{k}]"
        segments = _require(c, "segments", list, where)
        if not segments or any(not isinstance(s, list) or len(s) != 2 for s in segments):
            raise ValueError(f"{where}.segments must be a non-empty list of [t0, t1]")
        contexts.append(
            Context(
                _require(c, "name", str, where),
                _params(_require(c, "params", dict, where), spec, f"{where}.params"),
                [(float(a), float(b)) for a, b in segments],
                _require(c, "loss", float, where),
                _require(c, "default_loss", float, where),
                _require(c, "no_context_loss", float, where),
            )
        )
    fspec = FeatureSpec.from_dict(_require(d, "feature_spec", dict))
    if "classifier" not in d:
        raise ValueError("model is missing 'classifier'")
    classifier = None
    if len(contexts) > 1:
        classifier = ContextClassifier.from_dict(_require(d, "classifier", dict))
        if classifier.spec is not None and classifier.spec != fspec:
            raise ValueError("classifier.feature_spec differs from feature_spec")
        if sorted(int(c) for c in classifier.classes_) != list(range(len(contexts))):
            raise ValueError(
                f"classifier classes {list(classifier.classes_)} are not the contexts 0..{len(contexts) - 1}"
            )
    window = _require(d, "window", int)
    if window < 1:
        raise ValueError("window must be >= 1")
    scan = _require(d, "scan", dict)
    for key in ("beams", "angle_min", "angle_increment", "range_min", "range_max"):
        _require(scan, key, float, "scan")
    scan = {
        k: (int(scan[k]) if k == "beams" else float(scan[k]))
        for k in ("beams", "angle_min", "angle_increment", "range_min", "range_max")
    }
    return Model(
        kind,
        names,
        default,
        no_context,
        contexts,
        classifier,
        fspec,
        window,
        scan,
        d.get("report", {}) if isinstance(d.get("report", {}), dict) else {},
    )


def _plain(value):
    """JSON-safe copy of a report (numpy scalars and arrays to Python values)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value
