"""APPLD: adaptive planner parameter learning from demonstration.

One teleoperated demonstration in; planner parameters per context and a classifier that
switches between them out. The planners, costmaps, simulator and replay live in the C++
library libappld_planner; this package orchestrates segmentation, CMA-ES and context
prediction around it.
"""

from importlib import metadata as _metadata

from appld.demonstration import Demonstration, StaticMap
from appld.learn.replay import ReplayOutput, bc_loss, replay
from appld.model import Context, Model, load_model
from appld.native.planning import (
    DwaPlanner,
    EbandPlanner,
    LaserScan,
    LidarConfig,
    LocalPlanner,
    ParamSpec,
    World,
    planner_kinds,
    planner_spec,
)
from appld.robot import RobotProfile
from appld.tune import tune

try:
    __version__ = _metadata.version("appld")
except _metadata.PackageNotFoundError:  # a source checkout on PYTHONPATH, not installed
    __version__ = "0+unknown"

__all__ = [
    "Context",
    "Demonstration",
    "DwaPlanner",
    "EbandPlanner",
    "LaserScan",
    "LidarConfig",
    "LocalPlanner",
    "Model",
    "ParamSpec",
    "ReplayOutput",
    "RobotProfile",
    "StaticMap",
    "World",
    "__version__",
    "bc_loss",
    "load_model",
    "planner_kinds",
    "planner_spec",
    "replay",
    "tune",
]
