"""The built-in simulated worlds by name (:func:`make_world`); the grid conventions are in
:mod:`appld.sim.spec`.  Every world is deterministic from ``(name, seed)``.

Worlds (see :data:`WORLD_NAMES`), each described in its module:
``jackal_maze`` (:mod:`appld.sim.jackal_maze`), ``bwi_hallway``
(:mod:`appld.sim.bwi_hallway`) and ``barn_<i>``, i = 0..299 (:mod:`appld.sim.barn`; the
data is read at run time from ``barn_path`` or ``$APPLD_BARN``, never shipped).
"""

from __future__ import annotations

import os

from appld.sim.barn import BARN_COUNT, barn_world
from appld.sim.bwi_hallway import bwi_hallway
from appld.sim.jackal_maze import jackal_maze
from appld.sim.spec import WorldSpec

WORLD_NAMES = ("jackal_maze", "bwi_hallway")
"""Names of the built-in worlds; BARN worlds are named ``barn_0`` … ``barn_299`` in addition."""


def make_world(name: str, seed: int = 0, barn_path: str | os.PathLike | None = None) -> WorldSpec:
    """Build the world ``name`` (one of :data:`WORLD_NAMES` or ``barn_<i>``) from ``seed``.

    The same (name, seed) always gives identical arrays; the seed only changes the random
    parts (the maze's obstacle field).  Results are cached and immutable.
    """
    if not isinstance(name, str):
        raise ValueError(f"world name must be a string, got {type(name).__name__}")
    seed = int(seed)
    if name == "jackal_maze":
        return jackal_maze(seed)
    if name == "bwi_hallway":
        return bwi_hallway()
    if name.startswith("barn_") and name[5:].isdigit():
        index = int(name[5:])
        if not 0 <= index < BARN_COUNT:
            raise ValueError(f"BARN world index must be 0..{BARN_COUNT - 1}, got {index}")
        path = barn_path if barn_path is not None else os.environ.get("APPLD_BARN")
        if not path:
            raise ValueError(
                f"world {name!r} needs the BARN data: pass barn_path= or set APPLD_BARN to the barn.npz path"
            )
        return barn_world(index, os.fspath(path))
    known = ", ".join(WORLD_NAMES) + f", barn_0 … barn_{BARN_COUNT - 1} (with APPLD_BARN)"
    raise ValueError(f"unknown world {name!r}; known worlds: {known}")
