"""The tuned model: planner parameters per context, the context classifier, and how to
switch between them — written as JSON (no pickle; loading never runs code from the file)
and read back by Python here and by the C++ deployment.

File layout (``format`` "appld.model", ``version`` 1)::

    planner          "dwa" | "eband"
    robot            the robot profile (`appld.robot`): footprint, limits, fixed planner values,
                     tuned bounds; optional (a file without one is the planner's built-in robot)
    param_names      the planner's tunable parameters, in spec order
    default_params   {name: value}
    no_context       {"params": {name: value}, "loss": float}     one θ for the whole demo
    contexts         [{"name", "params": {name: value}, "segments": [[t0, t1], ...],
                       "demos": [demonstration index per segment] (optional, default all 0),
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
import os
from dataclasses import dataclass, field

import numpy as np

from appld.learn.classifier import ContextClassifier
from appld.learn.features import FeatureSpec, scan_features
from appld.native.deploy import DeployedModel, mode_filter
from appld.native.planning import LocalPlanner

FORMAT = "appld.model"
FORMAT_VERSION = 1


@dataclass
class Context:
    """One context: its tuned parameters, where it occurred (segments, and for a model
    tuned on several demonstrations the demonstration of each segment), and its BC
    losses."""

    name: str
    params: dict
    segments: list
    loss: float
    default_loss: float
    no_context_loss: float
    demos: list = field(default_factory=list)

    def __post_init__(self):
        if not self.demos:
            self.demos = [0] * len(self.segments)
        if len(self.demos) != len(self.segments):
            raise ValueError(
                f"context {self.name!r} has {len(self.segments)} segments but {len(self.demos)} demos"
            )

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "params": dict(self.params),
            "segments": [[float(a), float(b)] for a, b in self.segments],
            "demos": [int(i) for i in self.demos],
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
    robot: dict | None = None
    """The robot profile's keys (`appld.robot.RobotProfile.to_dict`); None: the planner's
    built-in robot."""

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
        deployed = DeployedModel(self)
        if x.shape[1] == self.feature_spec.bins and x.shape[1] != self.scan["beams"]:
            return deployed.predict_features(x)
        return deployed.predict_scans(x)

    def filtered_contexts(self, scans_or_features) -> np.ndarray:
        """B_φ: the mode of the last `window` predictions, per frame (eq. 3)."""
        return mode_filter(self.predict_context(scans_or_features), self.window)

    def planner_for(self, context: int) -> LocalPlanner:
        """A plain planner with context `context`'s parameters."""
        return LocalPlanner(self.params_for(context), kind=self.planner, robot=self.robot)

    def adaptive_planner(self):
        """The C++ deployment of this model: classify, mode-filter, switch θ, plan."""
        from appld.native.deploy import AdaptivePlanner

        return AdaptivePlanner(self)

    def to_dict(self) -> dict:
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "planner": self.planner,
            **({} if self.robot is None else {"robot": dict(self.robot)}),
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
        """Writes the model file atomically: a temporary file in the same folder, flushed to
        disk, then renamed over `path`; on any failure nothing is left behind."""
        text = json.dumps(self.to_dict(), indent=1, allow_nan=True)
        tmp = f"{os.fspath(path)}.tmp"
        try:
            with open(tmp, "w") as f:
                f.write(text)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            if os.path.isfile(tmp):
                os.remove(tmp)
            raise

    @classmethod
    def from_dict(cls, d) -> Model:
        """A Model from the dict `to_dict` returns, validated by the C library."""
        return _from_deployed(DeployedModel.from_text(json.dumps(d, allow_nan=True)), d)


def load_model(path) -> Model:
    """Reads a model file written by `Model.save`. The C library parses and validates it
    (what the robot will read is what this returns); a missing, truncated or tampered file
    is a ValueError naming the problem."""
    deployed = DeployedModel(path)
    with open(path, encoding="utf-8") as f:
        d = json.load(f)
    return _from_deployed(deployed, d)


def _from_deployed(deployed: DeployedModel, d: dict) -> Model:
    """A Model from the C library's reading of a model file (everything deployment needs)
    and the file's JSON (what only Python uses: segments, losses, the report)."""
    spec = FeatureSpec(*deployed.feature_spec)
    contexts = [
        Context(
            deployed.context_name(k),
            deployed.context_params(k),
            [(float(a), float(b)) for a, b in c["segments"]],
            float(c["loss"]),
            float(c["default_loss"]),
            float(c["no_context_loss"]),
            _demo_indices(c, k),
        )
        for k, c in enumerate(d["contexts"])
    ]
    classifier = None
    if deployed.n_contexts > 1:
        classifier = ContextClassifier._from_export(d["classifier"], spec)
    angle_min, angle_increment, range_min, range_max = deployed.scan_geometry
    report = d.get("report", {})
    return Model(
        deployed.kind,
        [p.name for p in deployed.spec],
        deployed.default_params(),
        {"params": deployed.no_context_params(), "loss": float(d["no_context"]["loss"])},
        contexts,
        classifier,
        spec,
        deployed.window,
        {
            "beams": deployed.beams,
            "angle_min": angle_min,
            "angle_increment": angle_increment,
            "range_min": range_min,
            "range_max": range_max,
        },
        report if isinstance(report, dict) else {},
        json.loads(deployed.robot),
    )


def _demo_indices(context: dict, k: int) -> list:
    """The demonstration index of each of context k's segments (all 0 when absent)."""
    demos = context.get("demos")
    if demos is None:
        return [0] * len(context["segments"])
    if not isinstance(demos, list) or len(demos) != len(context["segments"]):
        raise ValueError(f"contexts[{k}].demos must list one demonstration index per segment")
    for i in demos:
        if isinstance(i, bool) or not isinstance(i, int) or i < 0:
            raise ValueError(f"contexts[{k}].demos must hold integers >= 0, got {i!r}")
    return list(demos)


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
