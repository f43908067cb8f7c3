"""Simulated worlds and demonstrators: where demonstrations come from without a robot.

- worlds (:func:`make_world`): ``jackal_maze``, ``bwi_hallway`` and the BARN worlds, each in
  a module of its own, built on :mod:`appld.sim.spec` and :mod:`appld.sim.geometry`;
- demonstrators: :func:`human` (a human-like teleoperator that is none of the planners)
  and :func:`planted` (a planner with a known θ per region, the known answer).
"""

from appld.sim.demonstrator import DemonstrationFailed, region_spans
from appld.sim.human import HUMAN_STYLES, HumanStyle, human
from appld.sim.planted import PLANTED_DWA_PARAMS, planted
from appld.sim.spec import BWIBOT_RADIUS, JACKAL_HALF_EXTENTS, OCCUPIED, RESOLUTION, Region, WorldSpec
from appld.sim.worlds import WORLD_NAMES, make_world

__all__ = [
    "BWIBOT_RADIUS",
    "HUMAN_STYLES",
    "JACKAL_HALF_EXTENTS",
    "OCCUPIED",
    "PLANTED_DWA_PARAMS",
    "RESOLUTION",
    "WORLD_NAMES",
    "DemonstrationFailed",
    "HumanStyle",
    "Region",
    "WorldSpec",
    "human",
    "make_world",
    "planted",
    "region_spans",
]
