"""The planted demonstrator: the project's own planner driving the closed loop with a
*known* θ per ground-truth region (:data:`PLANTED_DWA_PARAMS` is a deliberately distinct θ
per ``jackal_maze`` region). Replaying that demonstration with its own θ reproduces its
commands, so it is the known answer for testing segmentation and parameter learning.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np

from appld.demonstration import Demonstration
from appld.native.planning import LocalPlanner, param_vector
from appld.native.simulator import RunConfig, Simulator
from appld.sim.demonstrator import DemonstrationFailed, labels_along

PLANTED_DWA_PARAMS = {
    # Curve: fast and glued to the global path (high pdist, lower gdist), little obstacle
    # weight, so the robot does not weave between the sinusoidal walls.
    "curve": {
        "max_vel_x": 1.2,
        "max_vel_theta": 1.57,
        "vx_samples": 6,
        "vtheta_samples": 20,
        "occdist_scale": 0.05,
        "pdist_scale": 1.0,
        "gdist_scale": 0.8,
        "inflation_radius": 0.3,
    },
    # Obstacle field: dense sampling (10 × 32 = 320 rollouts against the default 120), more
    # obstacle weight than the default, the thinnest inflation (0.10 m, two cells, all of it
    # inscribed) so the gaps between posts and the corridor's mouth stay open, moderate
    # speed.  (13 × 41 also completes the maze, but its cycles overrun the 50 ms
    # period under the compute model, which shifts the controller's phase for the rest of
    # the run, and a replay of a later segment, which starts on the unshifted grid, then no
    # longer reproduces it exactly.)
    "obstacle": {
        "max_vel_x": 0.86,
        "max_vel_theta": 1.96,
        "vx_samples": 10,
        "vtheta_samples": 32,
        "occdist_scale": 0.15,
        "pdist_scale": 0.84,
        "gdist_scale": 0.35,
        "inflation_radius": 0.1,
    },
    # Corridor: slow (0.3 m/s) with many angular samples (46) to find the narrow way through.
    # (With max_vel_theta 0.81 and pdist_scale 0.36 the ROS-exact planner cannot turn
    # tightly enough at the bend and shuttles between a short advance and its escape until
    # the run counts as stuck; with 1.2 alone it gets through but backs up near the exit,
    # which CHAMP then sees as a context of its own.)
    "corridor": {
        "max_vel_x": 0.3,
        "max_vel_theta": 1.2,
        "vx_samples": 4,
        "vtheta_samples": 46,
        "occdist_scale": 0.54,
        "pdist_scale": 0.6,
        "gdist_scale": 0.41,
        "inflation_radius": 0.29,
    },
    # Open: fast (1.5 m/s), defaults otherwise.
    "open": {
        "max_vel_x": 1.5,
        "max_vel_theta": 1.57,
        "vx_samples": 6,
        "vtheta_samples": 20,
        "occdist_scale": 0.1,
        "pdist_scale": 0.5,
        "gdist_scale": 1.0,
        "inflation_radius": 0.3,
    },
}
"""A known, deliberately distinct DWA θ per ``jackal_maze`` region (every parameter given,
so the table is the whole answer).  With these the planted run completes the maze (seed-0
world, about 76 s) and every cycle fits in the controller period, so replaying a region's
span with its own θ reproduces the run's commands.  (The DWA defaults get stuck in the
obstacle field of that world.)"""


def planted(
    world_spec, params_by_region=None, planner="dwa", seed: int = 0, config: RunConfig | None = None
) -> Demonstration:
    """The project's planner driving ``world_spec`` with a known θ per region.

    ``params_by_region`` is a mapping region name → θ (a mapping of parameter names, or a
    full vector), or a sequence indexed like ``world_spec.regions``; ``None`` uses the
    planner's defaults everywhere (pass :data:`PLANTED_DWA_PARAMS` explicitly for the
    maze's planted answer).  Regions missing from a mapping use the defaults.  ``planner`` is
    ``"dwa"``, ``"eband"`` or a
    :class:`~appld.native.planning.LocalPlanner`.  ``config`` is the closed loop's
    :class:`~appld.native.simulator.RunConfig` (default: 50 Hz odometry, 10 Hz scans, 20 Hz
    controller, a time limit of 180 s, ``seed``), always with ``replan_every_scan`` on so that
    replay plans the run's own paths.  Raises :class:`DemonstrationFailed` if
    the run does not succeed.
    """
    if not hasattr(world_spec, "regions"):
        raise TypeError(
            f"planted() needs a WorldSpec (appld.sim.make_world), got {type(world_spec).__name__}"
        )
    if isinstance(planner, str):
        planner = LocalPlanner(kind=planner)
    elif not isinstance(planner, LocalPlanner):
        raise TypeError(f"planner must be 'dwa', 'eband' or a LocalPlanner, got {type(planner).__name__}")
    names = world_spec.region_names()
    if params_by_region is None:
        region_params = [None] * len(names)
    elif isinstance(params_by_region, Mapping):
        unknown = set(params_by_region) - set(names)
        if unknown:
            raise ValueError(
                f"params_by_region names unknown regions {sorted(unknown)} "
                f"(regions of {world_spec.name!r}: {', '.join(names)})"
            )
        region_params = [params_by_region.get(n) for n in names]
    elif isinstance(params_by_region, Sequence):
        region_params = list(params_by_region)
        if len(region_params) != len(names):
            raise ValueError(f"params_by_region has {len(region_params)} sets for {len(names)} regions")
    else:
        raise TypeError("params_by_region must be a mapping region name → θ, a sequence, or None")
    region_params = [param_vector(planner.kind, p) for p in region_params]
    if config is None:
        config = RunConfig(time_limit=180.0, seed=int(seed))
    # a planted demonstration is tuned by replay, which traces a path per scan
    config = dataclasses.replace(config, replan_every_scan=True)
    sim = Simulator(world_spec)
    result = sim.run(planner, world_spec.start, world_spec.goal, config, region_params=region_params)
    if not result.success:
        x, y = result.odom[-1, 1:3]
        raise DemonstrationFailed(
            f"planted {planner.kind} run in {world_spec.name!r} ended with "
            f"'{result.outcome}' at t={result.time:.2f} s, ({x:.2f}, {y:.2f})"
        )
    scan_idx = np.clip(np.searchsorted(result.odom[:, 0], result.scan_times - 1e-9), 0, len(result.odom) - 1)
    labels = labels_along(world_spec, result.odom[scan_idx, 1], result.odom[scan_idx, 2])
    return result.to_demonstration(region_labels=labels, region_names=names)
