"""Robot profiles: the robot's outline, padding, base limits, LiDAR, the planner values
that stay fixed and the bounds of the tuned ones.

The profile itself is defined in C++ (``robot_profile.hpp``): its JSON keys are the ROS
parameter names, a key left out takes the value ROS itself would run with, and the C
library checks every value. This module finds those keys in the files a ROS user already
has and hands them over::

    robot = RobotProfile.from_ros_params(["base_local_planner_params.yaml",
                                          "costmap_common_params.yaml"])
    model = appld.tune(demo, "dwa", robot=robot)

Read from the files: the ``TrajectoryPlannerROS`` and ``EBandPlannerROS`` namespaces and
Nav2's ``FollowPath`` (wherever they sit, e.g. under ``move_base`` or
``controller_server: ros__parameters``), and the costmap's ``footprint`` or
``robot_radius``, ``footprint_padding``, ``inflation_radius`` and ``cost_scaling_factor``
(at the top, under ``local_costmap`` (Nav2: ``local_costmap: local_costmap:
ros__parameters``), or in an inflation layer's namespace), and move_base's
``controller_frequency``. A profile file of APPLD's own is a YAML (or JSON)
mapping of the same keys plus ``name``, ``base`` (the base's own limits: ``max_vel_x``,
``max_vel_theta``, ``acc_lim_x``, ``acc_lim_theta``), ``laser`` (the simulated LiDAR)
and ``bounds`` (``{parameter: [lower, upper]}`` for the search); see the README.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping

import yaml

from appld.native.binding import check, ffi, lib
from appld.native.planning import ParamSpec, planner_spec

BUILTIN_ROBOTS = ("jackal", "bwibot")
"""The paper's robots: the Jackal (DWA) and the BWIBot (e-band)."""

ROBOT_FOR_PLANNER = {"dwa": "jackal", "eband": "bwibot", "dwb": "jackal"}
"""The built-in robot a planner kind runs on when none is given (the C library's rule)."""

_COSTMAP_KEYS = ("footprint", "robot_radius", "footprint_padding", "inflation_radius", "cost_scaling_factor")
_PLANNER_NAMESPACES = ("TrajectoryPlannerROS", "EBandPlannerROS", "FollowPath")
_PROFILE_KEYS = ("name", "base", "laser", "bounds")


def _normalise(text: str, kind: str | None = None) -> str:
    n = ffi.new("int64_t *")
    robot = text.encode()
    k = kind.encode() if kind else ffi.NULL
    check(lib().appld_robot_profile_json(robot, k, ffi.NULL, 0, n))
    out = ffi.new("char[]", n[0] + 1)
    check(lib().appld_robot_profile_json(robot, k, out, n[0] + 1, n))
    return ffi.string(out).decode()


class RobotProfile:
    """A robot as the C library reads it: build one with :meth:`builtin`, :meth:`load`,
    :meth:`from_ros_params` or from a mapping of the profile's keys. Every value is
    explicit after construction (`to_dict`), and a bad value is a ValueError naming
    the key."""

    def __init__(self, data: Mapping):
        if not isinstance(data, Mapping):
            raise TypeError(f"a robot profile is a mapping of its keys, got {type(data).__name__}")
        self._json = _normalise(json.dumps(dict(data), allow_nan=False))
        self._data = json.loads(self._json)

    @classmethod
    def builtin(cls, name: str) -> RobotProfile:
        """A built-in robot: "jackal" or "bwibot"."""
        if name not in BUILTIN_ROBOTS:
            raise ValueError(f"unknown robot {name!r} (built in: {', '.join(BUILTIN_ROBOTS)})")
        return cls(json.loads(_normalise(name)))

    @classmethod
    def for_planner(cls, kind: str) -> RobotProfile:
        """The robot planner `kind` runs on when none is given."""
        return cls(json.loads(_normalise("", kind)))

    @classmethod
    def load(cls, path) -> RobotProfile:
        """A profile file of APPLD's own (YAML or JSON), or one ROS parameter file."""
        return cls.from_ros_params([path])

    @classmethod
    def from_ros_params(cls, paths, name: str | None = None) -> RobotProfile:
        """The profile of the robot these ROS parameter files configure (later files
        override earlier ones, as ``rosparam load`` would). Keys the files leave out take
        ROS's defaults; see the module docstring for where keys are looked for."""
        if isinstance(paths, (str, os.PathLike)):
            paths = [paths]
        paths = list(paths)
        if not paths:
            raise ValueError("no ROS parameter file given")
        merged: dict = {}
        for path in paths:
            for key, value in _profile_keys(_read_yaml(path), os.fspath(path)).items():
                if key in _PLANNER_NAMESPACES or key in ("base", "laser", "bounds"):
                    merged.setdefault(key, {}).update(value)
                else:
                    merged[key] = value
        if "footprint" in merged and "robot_radius" in merged:
            # costmap_2d uses the footprint when it is set and the radius only otherwise.
            del merged["robot_radius"]
        if name is not None:
            merged["name"] = name
        merged.setdefault("name", os.path.splitext(os.path.basename(os.fspath(paths[0])))[0])
        return cls(merged)

    @property
    def name(self) -> str:
        return self._data["name"]

    @property
    def footprint(self) -> list:
        """The body outline as [x, y] points (unpadded; the planners pad it)."""
        return [list(p) for p in self._data["footprint"]]

    @property
    def footprint_padding(self) -> float:
        return float(self._data["footprint_padding"])

    @property
    def limits(self) -> dict:
        """The base's own limits (max_vel_x, max_vel_theta, acc_lim_x, acc_lim_theta)."""
        return dict(self._data["base"])

    @property
    def ignored(self) -> list:
        """Keys of the ROS namespaces that APPLD does not model (they had no effect)."""
        return list(self._data["ignored"])

    def spec(self, kind: str) -> list[ParamSpec]:
        """The tuned space of planner `kind` on this robot."""
        return planner_spec(kind, self)

    def to_dict(self) -> dict:
        return json.loads(self._json)

    def to_json(self) -> str:
        return self._json

    def __eq__(self, other) -> bool:
        return isinstance(other, RobotProfile) and other._json == self._json

    def __hash__(self) -> int:
        return hash(self._json)

    def __repr__(self) -> str:
        return f"RobotProfile({self.name!r})"


def robot_profile(robot, kind: str) -> RobotProfile:
    """`robot` as a profile: None for planner `kind`'s built-in robot, a built-in's name,
    the path of a profile or ROS parameter file, a mapping of the profile's keys, or a
    RobotProfile."""
    if robot is None:
        return RobotProfile.for_planner(kind)
    if isinstance(robot, RobotProfile):
        return robot
    if isinstance(robot, Mapping):
        return RobotProfile(robot)
    if isinstance(robot, str) and robot in BUILTIN_ROBOTS:
        return RobotProfile.builtin(robot)
    if isinstance(robot, (str, os.PathLike)):
        if not os.path.exists(robot):
            raise ValueError(
                f"robot {os.fspath(robot)!r} is neither a built-in robot ({', '.join(BUILTIN_ROBOTS)}) "
                "nor an existing profile file"
            )
        return RobotProfile.load(robot)
    raise TypeError(f"robot must be a name, a file, a mapping or a RobotProfile, got {type(robot).__name__}")


def _read_yaml(path) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise ValueError(f"cannot read ROS parameter file {os.fspath(path)!r}: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise ValueError(f"{os.fspath(path)} is not valid YAML: {e}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ValueError(
            f"{os.fspath(path)} must hold a mapping of ROS parameters, got {type(data).__name__}"
        )
    return data


def _profile_keys(doc: dict, source: str) -> dict:
    """The profile's keys found in one parameter file."""
    out: dict = {}
    for key in _PROFILE_KEYS + ("controller_frequency",):
        if key in doc:
            out[key] = doc[key]
    for ns in _PLANNER_NAMESPACES:
        found = _find_namespace(doc, ns)
        if found is not None:
            if not isinstance(found, dict):
                raise ValueError(f"{source}: {ns} must be a mapping of parameters")
            out[ns] = dict(found)
    move_base = doc.get("move_base")
    if isinstance(move_base, dict) and "controller_frequency" in move_base:
        out.setdefault("controller_frequency", move_base["controller_frequency"])
    # costmap_2d's keys: at the top (costmap_common_params.yaml is loaded into both
    # costmaps' namespaces), or under local_costmap, which the local planner plans on
    # (Nav2: local_costmap: local_costmap: ros__parameters:).
    scopes, node = [doc], doc.get("local_costmap")
    while isinstance(node, dict):
        scopes.append(node)
        node = node.get("local_costmap", node.get("ros__parameters"))
    for scope in scopes:
        if not isinstance(scope, dict):
            continue
        for key in _COSTMAP_KEYS:
            if key in scope:
                out[key] = scope[key]
        for layer in scope.values():
            if isinstance(layer, dict) and "inflation_radius" in layer:
                for key in ("inflation_radius", "cost_scaling_factor"):
                    if key in layer:
                        out[key] = layer[key]
    if isinstance(out.get("footprint"), str):
        # costmap_2d also takes the footprint as a string "[[x, y], ...]".
        try:
            out["footprint"] = yaml.safe_load(out["footprint"])
        except yaml.YAMLError:
            raise ValueError(
                f"{source}: footprint {out['footprint']!r} is not a list of [x, y] points"
            ) from None
    return out


def _find_namespace(doc: dict, ns: str, depth: int = 0):
    if ns in doc:
        return doc[ns]
    if depth >= 2:
        return None
    for value in doc.values():
        if isinstance(value, dict):
            found = _find_namespace(value, ns, depth + 1)
            if found is not None:
                return found
    return None
