"""A tuned model as ROS parameter files: one YAML per context for ``rosparam load`` (or
``dynamic_reconfigure``) on the robot, plus an index a context switcher reads.

Layout of an export directory::

    index.yaml        machine-readable: planner, model path + sha256, mode filter window,
                      the contexts in order (name, file, segments, losses) and which
                      dynamic_reconfigure servers take which parameters
    default.yaml      the planner's default parameters (the "Default" baseline)
    no_context.yaml   one θ tuned on the whole demonstration
    <context>.yaml    θ* of each context, e.g. context_0.yaml, context_1.yaml, ...

Every parameter file is relative to the ``move_base`` node, so that
``rosparam load context_0.yaml /move_base`` sets the parameters the real planners read.

DWA — base_local_planner's ``TrajectoryPlannerROS`` with ``dwa: true``::

    TrajectoryPlannerROS:
      max_vel_x: 0.5
      max_vel_theta: 1.57
      min_vel_theta: -1.57        # = -max_vel_theta (the planner samples [min, max])
      vx_samples: 6
      vtheta_samples: 20
      occdist_scale: 0.1
      path_distance_bias: 0.75    # APPLD's pdist_scale
      pdist_scale: 0.75           # the deprecated name, same value
      goal_distance_bias: 1.0     # APPLD's gdist_scale
      gdist_scale: 1.0            # the deprecated name, same value
      meter_scoring: true         # the biases are per metre (as APPLD's planner scores)
      dwa: true
    local_costmap:
      inflation_radius: 0.3       # legacy flat name (pre-hydro parameter style)
      inflation_layer:
        inflation_radius: 0.3     # the InflationLayer plugin's own namespace
      inflater_layer:
        inflation_radius: 0.3     # the same plugin as jackal_navigation names it
    global_costmap: (the same as local_costmap)

What ``meter_scoring: true`` does on the robot is not certain, and the export cannot fix it.
TrajectoryPlannerROS multiplies the biases by the costmap resolution at start-up (noetic,
melodic), which is what APPLD's planner assumes by default (``DwaBiasScaling::kResolution``:
path and goal distances in metres). But dynamic_reconfigure calls the planner's
``reconfigure()`` at start-up with the parameter server's unscaled values, and that rescales
the biases only when TrajectoryPlanner's own ``meter_scoring_`` member reads true, a member
its constructor never initialises. On a robot where it reads false the biases are used per
cell: 20× heavier against ``occdist_scale`` at 0.05 m cells. Such a robot should be tuned
with ``bias_scaling: none`` (``DwaBiasScaling::kNone``) so that the θ exported is the θ it
runs.

Why both bias names: at start-up base_local_planner reads ``path_distance_bias`` /
``goal_distance_bias`` and falls back to the deprecated ``pdist_scale`` / ``gdist_scale``,
but its dynamic_reconfigure server (BaseLocalPlanner.cfg) still knows only the old names.
Writing both with the same value gives the same planner whether the file is loaded before
move_base starts or pushed through dynamic_reconfigure, on every ROS 1 distribution, and
leaves no stale old-name value next to ours.

Why the inflation radius appears three times per costmap: costmap_2d reads
``inflation_radius`` from the namespace of the InflationLayer *plugin*
(``<costmap>/<plugin name>/inflation_radius``) when the costmap has a ``plugins`` list, and
from the costmap's own namespace (``<costmap>/inflation_radius``, then moved into the layer)
when it is configured in the pre-hydro style without one. Which applies depends on the
robot's costmap configuration, and the plugin's name is the robot's choice: the
costmap_2d tutorials call it ``inflation_layer`` and jackal_navigation's
``costmap_common_params.yaml`` calls it ``inflater_layer``. A name that the robot does not
use is an unused parameter and harmless, so all are written (`inflation_layers` chooses
the plugin names). ``cost_scaling_factor`` is not tuned by APPLD and is left alone.

E-band — eband_local_planner's ``EBandPlannerROS``::

    EBandPlannerROS:
      max_vel_lin: 0.75
      max_vel_th: 1.0
      eband_internal_force_gain: 1.0
      eband_external_force_gain: 2.0
      costmap_weight: 10.0

Values are exactly the model's (YAML's float repr round-trips every double); integer
parameters are written as integers. Only tuned parameters (and the derived ones above)
are written, so loading a context file changes nothing else on the robot.

Writing is atomic per file (a temporary file in the directory, then ``os.replace``) and
``index.yaml`` is replaced last, so a reader of the index never sees a file that is
missing or half written. A directory can be exported into again: files of the previous
export are overwritten (and its files that the new export no longer has are removed);
a file that is in the way but was not written by APPLD is an error.
"""

from __future__ import annotations

import re

from appld.io.export_folder import dump, open_model, prepare_folder, previous_files, read_index, write_export

INDEX_FORMAT = "appld.rosparam"
INDEX_VERSION = 1
HEADER = "# Written by appld export (APPLD rosparam export)."
DEFAULT_INFLATION_LAYERS = ("inflation_layer", "inflater_layer")
COSTMAPS = ("local_costmap", "global_costmap")
NODE = "/move_base"

# The planner's dynamic_reconfigure / parameter namespace under move_base.
PLANNER_NAMESPACE = {"dwa": "TrajectoryPlannerROS", "eband": "EBandPlannerROS"}

# APPLD parameter name → the ROS names it is written under (in file order).
_DWA_NAMES = {
    "max_vel_x": ("max_vel_x",),
    "max_vel_theta": ("max_vel_theta",),
    "vx_samples": ("vx_samples",),
    "vtheta_samples": ("vtheta_samples",),
    "occdist_scale": ("occdist_scale",),
    "pdist_scale": ("path_distance_bias", "pdist_scale"),
    "gdist_scale": ("goal_distance_bias", "gdist_scale"),
}
_EBAND_NAMES = {
    name: (name,)
    for name in (
        "max_vel_lin",
        "max_vel_th",
        "eband_internal_force_gain",
        "eband_external_force_gain",
        "costmap_weight",
    )
}
_RESERVED = {"default", "no_context", "index"}
# What each planner's dynamic_reconfigure server declares (BaseLocalPlanner.cfg,
# EBandPlanner.cfg), among the names written here.
_RECONFIGURABLE = {
    "dwa": {
        "max_vel_x",
        "max_vel_theta",
        "min_vel_theta",
        "vx_samples",
        "vtheta_samples",
        "occdist_scale",
        "pdist_scale",
        "gdist_scale",
        "dwa",
    },
    "eband": set(_EBAND_NAMES),
}


def ros_params(planner: str, params: dict, *, inflation_layers=DEFAULT_INFLATION_LAYERS) -> dict:
    """The nested mapping (relative to ``/move_base``) that sets `params` of `planner` on
    the real ROS planner; `params` must hold exactly the planner's tuned parameters."""
    from appld.native.planning import planner_spec

    spec = planner_spec(planner)
    names = [p.name for p in spec]
    if sorted(params) != sorted(names):
        raise ValueError(f"{planner} parameters must be exactly {names}, got {sorted(params)}")
    values = {p.name: (int(params[p.name]) if p.integer else float(params[p.name])) for p in spec}
    layers = _layer_names(inflation_layers)
    if planner == "dwa":
        table = _DWA_NAMES
        unmapped = set(names) - set(table) - {"inflation_radius"}
    elif planner == "eband":
        table = _EBAND_NAMES
        unmapped = set(names) - set(table)
    else:  # planner_spec knows it, we do not
        raise ValueError(f"no ROS parameter mapping for planner {planner!r}")
    if unmapped:
        raise ValueError(f"no ROS name for {planner} parameters {sorted(unmapped)}")
    ns = {}
    for name, ros_names in table.items():
        for ros in ros_names:
            ns[ros] = values[name]
        if name == "max_vel_theta":
            ns["min_vel_theta"] = -values[name]
    out = {PLANNER_NAMESPACE[planner]: ns}
    if planner == "dwa":
        ns["meter_scoring"] = True
        ns["dwa"] = True
        radius = values["inflation_radius"]
        for costmap in COSTMAPS:
            entry = {"inflation_radius": radius}
            for layer in layers:
                entry[layer] = {"inflation_radius": radius}
            out[costmap] = entry
    return out


def reconfigure_servers(planner: str, *, inflation_layers=DEFAULT_INFLATION_LAYERS) -> list:
    """Which dynamic_reconfigure servers take which of the exported parameters:
    [{"server": "/move_base/TrajectoryPlannerROS", "namespace": ..., "keys": [...]}, ...]
    (``keys`` are names in the context files below ``namespace``). Only parameters the
    server's .cfg declares are listed: base_local_planner's BaseLocalPlanner.cfg has the
    old ``pdist_scale`` / ``gdist_scale`` but not ``path_distance_bias`` /
    ``goal_distance_bias`` or ``meter_scoring`` (those are read at start-up), and the
    legacy flat ``<costmap>/inflation_radius`` has no server either."""
    from appld.native.planning import planner_spec

    params = {p.name: (int(p.default) if p.integer else p.default) for p in planner_spec(planner)}
    tree = ros_params(planner, params, inflation_layers=inflation_layers)
    keys = [k for k in tree[PLANNER_NAMESPACE[planner]] if k in _RECONFIGURABLE[planner]]
    servers = [
        {
            "server": f"{NODE}/{PLANNER_NAMESPACE[planner]}",
            "namespace": PLANNER_NAMESPACE[planner],
            "keys": keys,
        }
    ]
    for costmap in COSTMAPS:
        for layer in _layer_names(inflation_layers) if costmap in tree else ():
            servers.append(
                {
                    "server": f"{NODE}/{costmap}/{layer}",
                    "namespace": f"{costmap}/{layer}",
                    "keys": ["inflation_radius"],
                }
            )
    return servers


def export_rosparam(model, out_dir, *, model_path=None, inflation_layers=DEFAULT_INFLATION_LAYERS) -> dict:
    """Writes `model` (a `Model` or the path of a model file) into directory `out_dir`
    (created if missing) and returns the index that was written to ``index.yaml``.

    With a Model, `model_path` names its file for the index (hashing that file); without
    one the index records no path and the sha256 of the JSON `Model.save` would write.
    """
    model, model_path, digest = open_model(model, model_path)
    if model.planner not in PLANNER_NAMESPACE:
        raise ValueError(f"no ROS parameter mapping for planner {model.planner!r}")
    layers = _layer_names(inflation_layers)
    out_dir = prepare_folder(out_dir)

    # What to write: {file name: (text)}; the index last.
    files = {}
    kind = model.planner
    source = str(model_path) if model_path is not None else "(in-memory model)"

    def param_file(what: str, params: dict) -> str:
        tree = ros_params(kind, params, inflation_layers=layers)
        return (
            f"{HEADER}\n# {what}; planner {kind}, model {source} (sha256 {digest[:16]}…)\n"
            f"# Load with: rosparam load FILE {NODE}\n" + dump(tree)
        )

    files["default.yaml"] = param_file("Default parameters", model.default_params)
    files["no_context.yaml"] = param_file(
        "No-context parameters (one θ for the whole demonstration)", model.no_context["params"]
    )
    contexts = []
    taken = set(_RESERVED)
    for k, c in enumerate(model.contexts):
        stem = _file_stem(c.name, taken)
        taken.add(stem)
        name = f"{stem}.yaml"
        files[name] = param_file(f"Context {k} {c.name!r}", c.params)
        contexts.append(
            {
                "index": k,
                "name": c.name,
                "file": name,
                "segments": [[float(a), float(b)] for a, b in c.segments],
                "loss": float(c.loss),
                "default_loss": float(c.default_loss),
                "no_context_loss": float(c.no_context_loss),
            }
        )
    index = {
        "format": INDEX_FORMAT,
        "version": INDEX_VERSION,
        "planner": kind,
        "planner_namespace": PLANNER_NAMESPACE[kind],
        "node": NODE,
        "load_command": f"rosparam load FILE {NODE}",
        "model": {"path": None if model_path is None else str(model_path), "sha256": digest},
        "window": int(model.window),
        "window_unit": "scans",
        "inflation_layers": list(layers) if kind == "dwa" else [],
        "reconfigure": reconfigure_servers(kind, inflation_layers=layers),
        "default": {"file": "default.yaml"},
        "no_context": {"file": "no_context.yaml", "loss": float(model.no_context["loss"])},
        "contexts": contexts,
    }
    index_text = (
        f"{HEADER}\n# Index of a parameter export; the contexts are the model's "
        f"classes 0..{len(contexts) - 1}, in order.\n" + dump(index)
    )

    previous = previous_files(out_dir, HEADER, INDEX_FORMAT)
    write_export(out_dir, files, index_text, HEADER, previous)
    return index


def load_index(out_dir) -> dict:
    """Reads an export's ``index.yaml``; a missing or foreign index is a ValueError."""
    return read_index(out_dir, INDEX_FORMAT, INDEX_VERSION, "rosparam")


# --------------------------------------------------------------------------------------------


def _layer_names(layers) -> tuple:
    if isinstance(layers, str):
        layers = (layers,)
    layers = tuple(layers)
    for name in layers:
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
            raise ValueError(f"inflation layer name {name!r} is not a valid ROS name")
        if name == "inflation_radius":
            raise ValueError("an inflation layer cannot be named 'inflation_radius'")
    if len(set(layers)) != len(layers):
        raise ValueError(f"duplicate inflation layer names in {list(layers)}")
    return layers


def _file_stem(name: str, taken: set) -> str:
    stem = re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_") or "context"
    if stem.lower() in {t.lower() for t in _RESERVED}:
        stem = f"context_{stem}"
    base, n = stem, 2
    while stem.lower() in {t.lower() for t in taken}:
        stem, n = f"{base}_{n}", n + 1
    return stem


__all__ = [
    "DEFAULT_INFLATION_LAYERS",
    "PLANNER_NAMESPACE",
    "export_rosparam",
    "load_index",
    "reconfigure_servers",
    "ros_params",
]
