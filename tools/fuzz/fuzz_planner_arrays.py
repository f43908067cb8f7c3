"""Fuzz target: bytes decoded into shapes and values (NaN, ±inf, zero, huge) for
``World``, ``World.scan``, ``LocalPlanner.plan_costmap`` and ``LocalPlanner.plan``. Bad
input must be a ValueError or the library's NativeError, and the C library must not crash."""

import os
import sys

import atheris
import numpy as np

with atheris.instrument_imports(include=["appld"]):
    from appld.native.binding import NativeError
    from appld.native.planning import LaserScan, LidarConfig, LocalPlanner, World

sys.path.insert(0, os.path.dirname(__file__))
from harness import main

_SPECIAL = (0.0, -0.0, 0.05, 1.0, -1.0, 1e-300, 1e300, -1e300, np.nan, np.inf, -np.inf, 5e-324)


def _float(fdp):
    if fdp.ConsumeBool():
        return _SPECIAL[fdp.ConsumeIntInRange(0, len(_SPECIAL) - 1)]
    return fdp.ConsumeRegularFloat() if fdp.ConsumeBool() else fdp.ConsumeFloatInRange(-5.0, 5.0)


def _vector(fdp, n):
    """Usually n elements (so the call gets past the shape check), sometimes 0..4."""
    size = n if fdp.ConsumeProbability() < 0.9 else fdp.ConsumeIntInRange(0, 4)
    return [_float(fdp) for _ in range(size)]


def _grid(fdp):
    h, w = fdp.ConsumeIntInRange(0, 32), fdp.ConsumeIntInRange(0, 32)
    cells = np.frombuffer(fdp.ConsumeBytes(h * w).ljust(h * w, b"\0"), np.uint8)
    return (cells.reshape(h, w) > 200).astype(np.uint8)


def _path(fdp):
    n, cols = fdp.ConsumeIntInRange(0, 12), fdp.ConsumeIntInRange(1, 4)
    return np.array([[_float(fdp) for _ in range(cols)] for _ in range(n)]).reshape(n, cols)


def seeds():
    rng = np.random.default_rng(0)
    yield b"\0" * 64
    yield b"\xff" * 64
    for size in (16, 64, 256, 1024, 4096):
        yield rng.bytes(size)


def target(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    kind = "eband" if fdp.ConsumeBool() else "dwa"
    planner = LocalPlanner(kind=kind)
    grid = _grid(fdp)
    resolution = _float(fdp)
    origin = _vector(fdp, 2)
    pose, velocity = _vector(fdp, 3), _vector(fdp, 2)
    action = fdp.ConsumeIntInRange(0, 2)
    if action == 0:
        world = World(grid, resolution, origin)
        lidar = LidarConfig(
            fov=_float(fdp),
            beams=fdp.ConsumeIntInRange(-2, 64),
            range_min=_float(fdp),
            range_max=_float(fdp),
            noise_std=_float(fdp),
        )
        world.scan(pose, lidar, seed=fdp.ConsumeInt(8))
    elif action == 1:
        planner.plan_costmap(grid, resolution, origin, pose, velocity, _path(fdp))
    else:
        ranges = np.array([_float(fdp) for _ in range(fdp.ConsumeIntInRange(0, 64))])
        scan = LaserScan(ranges, _float(fdp), _float(fdp), _float(fdp), _float(fdp))
        goal = _vector(fdp, 3)
        path = _path(fdp) if fdp.ConsumeBool() else None
        planner.plan(scan, pose, velocity, goal, path)


if __name__ == "__main__":
    main(target, seeds, (ValueError, NativeError))
