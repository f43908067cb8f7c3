"""Deployment from Python (paper Algorithm 1, "Deployment"): the C++ adaptive planner.

The robot side of APPLD runs in C++ (``cpp/include/appld/deploy/``): it reads the model
file written by :meth:`appld.Model.save`, and every cycle computes the scan's features,
runs the classifier f_φ's forward pass, filters the prediction over the model's window
(eq. 3) and plans with θ of the filtered context. This module wraps that code, so Python
drives exactly what the robot runs:

- :class:`DeployedModel` — a model file as the C++ side reads it: θ per context, the
  classifier's predictions on scans or features (:meth:`appld.Model.predict_context` goes
  through it);
- :func:`mode_filter` — the C++ mode filter over a sequence of predictions;
- :class:`AdaptivePlanner` — ``classify(ranges) -> (raw, filtered)`` for one scan,
  ``plan(scan, pose, velocity, goal, path=None) -> (v, ω)`` for one robot cycle;
  ``context`` / ``switches`` report the state.
- :func:`run_model` — a closed-loop simulator run with the adaptive planner switching θ
  online; the cycles table's context column is the filtered context.

A model is given as a path to its JSON file or as an :class:`appld.Model` (serialised in
memory, no temporary file). Bad input (a model file with a missing or tampered field, a
scan with another beam count than the model's) is a ValueError naming the problem.
"""

from __future__ import annotations

import json
import os

import numpy as np

from appld.native.binding import array_ptr, check, ffi, lib
from appld.native.planning import LaserScan, _vector, cycle_arguments, plan_result_dict, planner_spec
from appld.native.simulator import RunConfig, RunResult, Simulator


class DeployedModel:
    """A model file loaded by the C++ deployment code (immutable; may back several
    planners)."""

    def __init__(self, model_or_path, *, _text: str | None = None):
        out = ffi.new("appld_model **")
        if _text is None and hasattr(model_or_path, "to_dict"):
            _text = json.dumps(model_or_path.to_dict(), allow_nan=True)
        if _text is not None:
            check(lib().appld_model_parse(_text.encode(), out))
        else:
            if not isinstance(model_or_path, (str, os.PathLike)):
                raise TypeError(f"expected an appld.Model or a path, got {type(model_or_path).__name__}")
            check(lib().appld_model_load(os.fsencode(model_or_path), out))
        self._handle = ffi.gc(out[0], lib().appld_model_destroy)
        kind, n = ffi.new("const char **"), ffi.new("int32_t *")
        check(lib().appld_model_planner_kind(self._handle, kind))
        self.kind = ffi.string(kind[0]).decode()
        check(lib().appld_model_context_count(self._handle, n))
        self.n_contexts = int(n[0])
        check(lib().appld_model_window(self._handle, n))
        self.window = int(n[0])
        check(lib().appld_model_beams(self._handle, n))
        self.beams = int(n[0])
        geometry = [ffi.new("double *") for _ in range(4)]
        check(lib().appld_model_scan_geometry(self._handle, *geometry))
        self.scan_geometry = tuple(
            float(g[0]) for g in geometry
        )  # angle_min, angle_increment, range_min, range_max
        n_text = ffi.new("int64_t *")
        check(lib().appld_model_robot_json(self._handle, ffi.NULL, 0, n_text))
        text = ffi.new("char[]", n_text[0] + 1)
        check(lib().appld_model_robot_json(self._handle, text, n_text[0] + 1, n_text))
        self.robot = ffi.string(text).decode()  # the robot profile's JSON
        self.spec = planner_spec(self.kind, self.robot)

        bins, clip = ffi.new("int32_t *"), ffi.new("double *")
        check(lib().appld_model_feature_spec(self._handle, bins, clip))
        self.feature_spec = (int(bins[0]), float(clip[0]))

    @classmethod
    def from_text(cls, text: str) -> DeployedModel:
        """A model from the text of its file (JSON)."""
        return cls(None, _text=text)

    def _params(self, read, *index) -> dict:
        values = np.empty(len(self.spec))
        check(read(self._handle, *index, array_ptr(values, "params"), values.size))
        return {p.name: (int(v) if p.integer else float(v)) for p, v in zip(self.spec, values)}

    def context_params(self, context: int) -> dict:
        """θ of context index `context`, as the C++ side read it."""
        return self._params(lib().appld_model_context_params, int(context))

    def default_params(self) -> dict:
        return self._params(lib().appld_model_default_params)

    def no_context_params(self) -> dict:
        return self._params(lib().appld_model_no_context_params)

    def context_name(self, context: int) -> str:
        name = ffi.new("const char **")
        check(lib().appld_model_context_name(self._handle, int(context), name))
        return ffi.string(name[0]).decode()

    def predict_scans(self, ranges) -> np.ndarray:
        """The classifier's raw context per scan (n × beams), by the C++ forward pass."""
        return self._predict(lib().appld_model_predict_scans, ranges, "ranges")

    def predict_features(self, features) -> np.ndarray:
        """The same from classifier features (n × bins)."""
        return self._predict(lib().appld_model_predict_features, features, "features")

    def _predict(self, predict, rows, name) -> np.ndarray:
        rows = np.ascontiguousarray(rows, dtype=np.float64)
        if rows.ndim != 2:
            raise ValueError(f"{name} must be n × columns, got shape {rows.shape}")
        out = np.empty(len(rows), dtype=np.int32)
        check(
            predict(
                self._handle, array_ptr(rows, name), len(rows), rows.shape[1], array_ptr(out, "out", np.int32)
            )
        )
        return out.astype(np.int64)


def mode_filter(predictions, window: int) -> np.ndarray:
    """B_φ (eq. 3) over a sequence of context predictions, by the C++ mode filter the
    adaptive planner runs: element i is the mode of predictions[max(0, i − window + 1) .. i]
    (ties keep the active context, else the most recent of the tied ones)."""
    if isinstance(window, bool) or not isinstance(window, (int, np.integer)):
        raise ValueError(f"window must be a positive integer, got {window!r}")
    pred = np.asarray(predictions)
    if pred.ndim != 1:
        raise ValueError(f"predictions must be 1-D, got shape {pred.shape}")
    if pred.size and (not np.issubdtype(pred.dtype, np.integer) or pred.max() > np.iinfo(np.int32).max):
        raise ValueError(f"predictions must be context indices (small integers), got dtype {pred.dtype}")
    pred32 = np.ascontiguousarray(pred, dtype=np.int32)
    out = np.empty(pred.size, dtype=np.int32)
    check(
        lib().appld_mode_filter(
            array_ptr(pred32, "predictions", np.int32),
            pred.size,
            int(window),
            array_ptr(out, "out", np.int32),
        )
    )
    return out.astype(np.int64)


def _deployed(model_or_path) -> DeployedModel:
    return model_or_path if isinstance(model_or_path, DeployedModel) else DeployedModel(model_or_path)


class AdaptivePlanner:
    """The C++ adaptive planner of a model (an :class:`appld.Model`, a path to its file, or
    a :class:`DeployedModel`). Starts with θ of context 0 and ``context`` -1."""

    def __init__(self, model_or_path):
        self.model = _deployed(model_or_path)
        out = ffi.new("appld_adaptive **")
        check(lib().appld_adaptive_create(self.model._handle, out))
        self._handle = ffi.gc(out[0], lib().appld_adaptive_destroy)
        self.kind = self.model.kind
        self.last_result: dict = {}

    @classmethod
    def from_model(cls, model) -> AdaptivePlanner:
        return cls(model)

    @property
    def context(self) -> int:
        """The filtered context (-1 before the first scan)."""
        return self._state()[0]

    @property
    def switches(self) -> int:
        """How many times θ changed since the first scan."""
        return self._state()[1]

    def _state(self):
        ctx, switches = ffi.new("int32_t *"), ffi.new("int64_t *")
        check(lib().appld_adaptive_state(self._handle, ctx, switches))
        return int(ctx[0]), int(switches[0])

    def reset(self) -> None:
        check(lib().appld_adaptive_reset(self._handle))

    def classify(self, ranges) -> tuple[int, int]:
        """One context step on a scan's ranges (the model's beam count): returns the raw
        prediction and the filtered context, and switches θ like a robot cycle does."""
        ranges = np.ascontiguousarray(ranges, dtype=np.float64)
        if ranges.ndim != 1:
            raise ValueError(f"ranges must be one scan (1-D), got shape {ranges.shape}")
        raw, filtered = ffi.new("int32_t *"), ffi.new("int32_t *")
        check(
            lib().appld_adaptive_classify(
                self._handle, array_ptr(ranges, "ranges"), ranges.size, raw, filtered
            )
        )
        return int(raw[0]), int(filtered[0])

    def plan(self, scan, pose, velocity, goal, path=None) -> tuple[float, float]:
        """One robot cycle: the context step on `scan`, then the planner with θ of the
        filtered context, as ``LocalPlanner.plan`` (bare ranges take the model's scan
        geometry). The filtered context is then ``context``."""
        if not isinstance(scan, LaserScan):
            ranges = np.ascontiguousarray(scan, dtype=np.float64)
            if ranges.ndim != 1:
                raise ValueError(f"scan ranges must be 1-D, got shape {ranges.shape}")
            scan = None
        else:
            ranges = np.ascontiguousarray(scan.ranges, dtype=np.float64)
        geometry = (
            self.model.scan_geometry
            if scan is None
            else (scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max)
        )
        if path is not None:
            path = np.ascontiguousarray(path, dtype=np.float64)
        args, _keep = cycle_arguments(ranges, geometry, pose, velocity, goal, path)
        result = ffi.new("appld_plan_result *")
        ctx = ffi.new("int32_t *")
        check(lib().appld_adaptive_plan_scan(self._handle, *args, result, ctx))
        self.last_result = {**plan_result_dict(result), "context": int(ctx[0])}
        return float(result.v), float(result.omega)


def run_model(simulator: Simulator, model_or_path, start, goal, config: RunConfig | None = None) -> RunResult:
    """A closed-loop run of `simulator` from `start` to `goal` with the model's adaptive
    planner switching θ online (``RunResult.cycles[:, 4]`` is the filtered context)."""
    model = _deployed(model_or_path)
    config = RunConfig() if config is None else config
    start, goal = _vector(start, 3, "start"), _vector(goal, 3, "goal")
    out = ffi.new("appld_run **")
    check(
        lib().appld_sim_run_model(
            simulator._handle,
            model._handle,
            array_ptr(start, "start"),
            array_ptr(goal, "goal"),
            config._c(),
            out,
        )
    )
    return simulator._result(out[0], goal)


__all__ = ["AdaptivePlanner", "DeployedModel", "mode_filter", "run_model"]
