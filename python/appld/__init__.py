"""APPLD: adaptive planner parameter learning from demonstration.

One teleoperated demonstration in; planner parameters per context and a classifier that
switches between them out. The planners, costmaps, simulator and replay live in the C++
library libappld_planner; this package orchestrates segmentation, CMA-ES and context
prediction around it.
"""

from appld.demonstration import Demonstration, StaticMap
from appld.model import Context, Model, load_model
from appld.planning import (DwaPlanner, LaserScan, LidarConfig, LocalPlanner, ParamSpec, World,
                            planner_kinds, planner_spec)
from appld.replay import ReplayOutput, bc_loss, replay
from appld.tune import tune

__version__ = "0.1.0"

__all__ = ["Demonstration", "StaticMap", "Context", "Model", "load_model", "DwaPlanner", "LaserScan",
           "LidarConfig", "LocalPlanner", "ParamSpec", "World", "planner_kinds", "planner_spec",
           "ReplayOutput", "bc_loss", "replay", "tune"]
