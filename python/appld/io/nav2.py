"""A tuned DWB model as ROS 2 / Nav2 parameter files: one YAML per context for the
``controller_server`` and the local costmap, an index a context switcher reads, and
``controllers.yaml``, every context as its own controller plugin.

Layout of an export directory::

    index.yaml        machine-readable: planner, model path + sha256, mode filter window,
                      the contexts in order (name, file, controller_id, segments, losses),
                      which keys Nav2 takes as dynamic parameters and which it reads only
                      when the controller is configured
    default.yaml      Nav2's defaults (the "Default" baseline)
    no_context.yaml   one θ tuned on the whole demonstration
    <context>.yaml    θ* of each context, e.g. context_0.yaml
    controllers.yaml  all of them at once: controller_plugins [FollowPath_<context>, ...]

A context file, for ``ros2 run nav2_controller controller_server --ros-args
--params-file FILE`` (or as an overlay after the robot's own parameter file)::

    controller_server:
      ros__parameters:
        FollowPath:
          plugin: dwb_core::DWBLocalPlanner
          max_vel_x: 0.26
          max_speed_xy: 0.26        # = max_vel_x (isValidSpeed caps |v| by it)
          max_vel_theta: 1.0
          vx_samples: 20
          vtheta_samples: 20
          sim_time: 1.7
          BaseObstacle.scale: 0.02
          PathAlign.scale: 32.0
          PathDist.scale: 32.0
          GoalAlign.scale: 24.0
          GoalDist.scale: 24.0
    local_costmap:
      local_costmap:
        ros__parameters:
          inflation_layer:
            inflation_radius: 0.7

Only the tuned keys (and max_speed_xy, derived) are written; the critics list and every
other DWB setting stay the robot's. The inflation layer's name is the robot's choice
(``inflation_layer`` in nav2_bringup).

Switching at run time. DWB's KinematicsHandler declares parameter callbacks, so
``max_vel_x``, ``max_speed_xy`` and ``max_vel_theta`` can be set on the running
controller_server (``ros2 param set`` / the SetParameters service), and so can the
InflationLayer's ``inflation_radius`` on the local costmap node. The sample counts,
``sim_time`` and the critics' scales are read once, when the plugin is configured; to switch
those, load every context as its own controller (``controllers.yaml``) and select one per
goal with the FollowPath action's ``controller_id`` (the behaviour tree's FollowPath node,
or its ControllerSelector listening on a topic). `switch_actions` computes, from an
index, what a node has to do to go from one context to another.
"""

from __future__ import annotations

import re
from pathlib import Path

from appld.io.export_folder import dump, open_model, prepare_folder, previous_files, read_index, write_export
from appld.io.rosparam import _RESERVED, _file_stem

INDEX_FORMAT = "appld.nav2"
INDEX_VERSION = 1
CONTROLLERS_FILE = "controllers.yaml"
HEADER = "# Written by appld export (APPLD Nav2 export)."
PLUGIN = "dwb_core::DWBLocalPlanner"
CONTROLLER = "FollowPath"
INFLATION_LAYER = "inflation_layer"
# Keys of the FollowPath block (besides `plugin`) in file order; max_speed_xy is derived.
_FOLLOW_PATH_KEYS = (
    "max_vel_x",
    "max_speed_xy",
    "max_vel_theta",
    "vx_samples",
    "vtheta_samples",
    "sim_time",
    "BaseObstacle.scale",
    "PathAlign.scale",
    "PathDist.scale",
    "GoalAlign.scale",
    "GoalDist.scale",
)
# What Nav2 accepts while running (KinematicsHandler's and InflationLayer's callbacks).
DYNAMIC_CONTROLLER_KEYS = ("max_vel_x", "max_speed_xy", "max_vel_theta")
DYNAMIC_COSTMAP_KEYS = ("inflation_radius",)


def nav2_params(params: dict, *, controller: str = CONTROLLER, layer: str = INFLATION_LAYER) -> dict:
    """The nested parameter-file mapping that sets DWB parameters `params` (exactly the
    "dwb" spec's names) on Nav2's controller_server and local costmap."""
    values = _checked(params)
    follow = {"plugin": PLUGIN}
    for key in _FOLLOW_PATH_KEYS:
        follow[key] = values["max_vel_x" if key == "max_speed_xy" else key]
    return {
        "controller_server": {"ros__parameters": {controller: follow}},
        "local_costmap": {
            "local_costmap": {"ros__parameters": {layer: {"inflation_radius": values["inflation_radius"]}}}
        },
    }


def params_from_nav2(tree: dict, *, controller: str = CONTROLLER, layer: str = INFLATION_LAYER) -> dict:
    """The DWB θ a parameter file written by `nav2_params` sets (the inverse); a missing
    key, another plugin or a max_speed_xy that differs from max_vel_x is a ValueError."""
    try:
        follow = tree["controller_server"]["ros__parameters"][controller]
        radius = tree["local_costmap"]["local_costmap"]["ros__parameters"][layer]["inflation_radius"]
    except (KeyError, TypeError) as e:
        raise ValueError(f"not an APPLD Nav2 parameter file: missing {e}") from None
    if follow.get("plugin") != PLUGIN:
        raise ValueError(f"{controller}.plugin is {follow.get('plugin')!r}, not {PLUGIN!r}")
    missing = [k for k in _FOLLOW_PATH_KEYS if k not in follow]
    if missing:
        raise ValueError(f"{controller} lacks {missing}")
    if follow["max_speed_xy"] != follow["max_vel_x"]:
        raise ValueError("max_speed_xy differs from max_vel_x: APPLD's DWB ties them")
    params = {k: follow[k] for k in _FOLLOW_PATH_KEYS if k != "max_speed_xy"}
    params["inflation_radius"] = radius
    return _checked(params)


def switch_actions(index: dict, from_context: str | None, to_context: str) -> dict:
    """What a node does to go from context `from_context` (None: nothing applied yet) to
    `to_context` (names as in `index`'s contexts, or "default" / "no_context"), without
    ROS: ``{"controller_id": ..., "controller_server": {key: value}, "local_costmap":
    {key: value}}``. controller_id is that context's plugin in controllers.yaml; the two
    mappings are the dynamic parameters whose values change (all of them when
    `from_context` is None), fully qualified as ``ros2 param set`` names them."""
    entries = {e["name"]: e for e in _entries(index)}
    for name in (from_context, to_context):
        if name is not None and name not in entries:
            raise ValueError(f"unknown context {name!r} (known: {', '.join(entries)})")
    new = entries[to_context]["params"]
    old = entries[from_context]["params"] if from_context is not None else None
    controller = index["controller"]
    layer = index["inflation_layer"]
    out = {
        "controller_id": entries[to_context]["controller_id"],
        "controller_server": {},
        "local_costmap": {},
    }
    for key in DYNAMIC_CONTROLLER_KEYS:
        source = "max_vel_x" if key == "max_speed_xy" else key
        if old is None or old[source] != new[source]:
            out["controller_server"][f"{controller}.{key}"] = new[source]
    for key in DYNAMIC_COSTMAP_KEYS:
        if old is None or old[key] != new[key]:
            out["local_costmap"][f"{layer}.{key}"] = new[key]
    return out


def export_nav2(
    model, out_dir, *, model_path=None, controller: str = CONTROLLER, layer: str = INFLATION_LAYER
) -> dict:
    """Writes DWB `model` (a `Model` or a model file path) into `out_dir` (created if
    missing) and returns the index written to ``index.yaml`` (see the module's doc)."""
    model, model_path, digest = open_model(model, model_path)
    if model.planner != "dwb":
        raise ValueError(f"the Nav2 export is for DWB models; this one is {model.planner!r}")
    for name, what in ((controller, "controller"), (layer, "inflation layer")):
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
            raise ValueError(f"{what} name {name!r} is not a valid ROS name")
    out_dir = prepare_folder(out_dir)
    source = str(model_path) if model_path is not None else "(in-memory model)"

    def header(what: str) -> str:
        return f"{HEADER}\n# {what}; model {source} (sha256 {digest[:16]}…)\n"

    runs = [("default", "Default parameters", model.default_params, None)]
    runs.append(("no_context", "No-context parameters", model.no_context["params"], None))
    taken = set(_RESERVED) | {Path(CONTROLLERS_FILE).stem}
    for k, c in enumerate(model.contexts):
        stem = _file_stem(c.name, taken)
        taken.add(stem)
        runs.append((stem, f"Context {k} {c.name!r}", c.params, (k, c)))

    files, contexts, plugins = {}, [], {}
    for stem, what, params, ctx in runs:
        files[f"{stem}.yaml"] = header(what) + dump(nav2_params(params, controller=controller, layer=layer))
        plugin_name = f"{controller}_{stem}"
        plugins[plugin_name] = nav2_params(params, controller=controller, layer=layer)["controller_server"][
            "ros__parameters"
        ][controller]
        entry = {
            "name": stem,
            "file": f"{stem}.yaml",
            "controller_id": plugin_name,
            "params": _checked(params),
        }
        if ctx is not None:
            k, c = ctx
            entry.update(
                index=k,
                name=c.name,
                segments=[[float(a), float(b)] for a, b in c.segments],
                loss=float(c.loss),
                default_loss=float(c.default_loss),
                no_context_loss=float(c.no_context_loss),
            )
            contexts.append(entry)
        elif stem == "default":
            default_entry = entry
        else:
            no_context_entry = dict(entry, loss=float(model.no_context["loss"]))
    files[CONTROLLERS_FILE] = header(
        "Every context as its own controller plugin (select by controller_id)"
    ) + dump({"controller_server": {"ros__parameters": {"controller_plugins": list(plugins), **plugins}}})
    index = {
        "format": INDEX_FORMAT,
        "version": INDEX_VERSION,
        "planner": "dwb",
        "plugin": PLUGIN,
        "controller": controller,
        "inflation_layer": layer,
        "model": {"path": None if model_path is None else str(model_path), "sha256": digest},
        "window": int(model.window),
        "window_unit": "scans",
        "dynamic": {
            "controller_server": [f"{controller}.{k}" for k in DYNAMIC_CONTROLLER_KEYS],
            "local_costmap": [f"{layer}.{k}" for k in DYNAMIC_COSTMAP_KEYS],
        },
        "static": [f"{controller}.{k}" for k in _FOLLOW_PATH_KEYS if k not in DYNAMIC_CONTROLLER_KEYS],
        "controllers_file": CONTROLLERS_FILE,
        "default": default_entry,
        "no_context": no_context_entry,
        "contexts": contexts,
    }
    previous = previous_files(out_dir, HEADER, INDEX_FORMAT, always=[CONTROLLERS_FILE])
    write_export(out_dir, files, header("Index of a Nav2 export") + dump(index), HEADER, previous)
    return index


def load_index(out_dir) -> dict:
    """Reads a Nav2 export's ``index.yaml``; a missing or foreign index is a ValueError."""
    return read_index(out_dir, INDEX_FORMAT, INDEX_VERSION, "Nav2")


def _entries(index: dict) -> list:
    return [index["default"], index["no_context"], *index["contexts"]]


def _checked(params: dict) -> dict:
    """`params` as exactly the "dwb" spec's names, integers as int, bounds checked."""
    from appld.native.planning import LocalPlanner, param_vector, planner_spec

    spec = planner_spec("dwb")
    names = [p.name for p in spec]
    if sorted(params) != sorted(names):
        raise ValueError(f"dwb parameters must be exactly {names}, got {sorted(params)}")
    vector = param_vector("dwb", params)
    LocalPlanner(vector, kind="dwb")  # the library's bounds check, with its message
    return {p.name: (int(v) if p.integer else float(v)) for p, v in zip(spec, vector)}


__all__ = ["export_nav2", "load_index", "nav2_params", "params_from_nav2", "switch_actions"]
