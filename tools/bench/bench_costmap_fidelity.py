"""How faithful the local costmap's obstacle cells are: the fraction of cells a scan marks
(costmap_2d's rule: the cell containing each return within obstacle_range) that are free in
the world, without range noise and with the Jackal's 0.01 m, and the rasterised obstacle area
against the cylinders' true area, for BARN worlds at poses along each world's route. With
noise about half the returns off a face that lies on a cell boundary land in the cell in front,
as they would in Gazebo; without noise none should.

    python tools/bench/bench_costmap_fidelity.py --barn-path ../shared/data/barn/barn.npz
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from appld.native.planning import LidarConfig, World
from appld.sim.worlds import make_world

OBSTACLE_RANGE = 2.5  # the local costmap's obstacle_range (CostmapConfig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--barn-path", required=True)
    ap.add_argument("--worlds", default="0,60,120,180,240")
    ap.add_argument("--poses", type=int, default=40, help="poses per world along the route")
    args = ap.parse_args()
    jackal = LidarConfig()
    for noise in (0.0, jackal.noise_std):
        lidar = LidarConfig(jackal.fov, jackal.beams, jackal.range_min, jackal.range_max, noise)
        measure(args, lidar)


def measure(args, lidar) -> None:
    marked = free = 0
    cells = discs = 0.0
    for index in (int(i) for i in args.worlds.split(",")):
        spec = make_world(f"barn_{index}", barn_path=args.barn_path)
        world = World(spec.occupancy, spec.resolution, spec.origin)
        occ = spec.occupancy != 0
        res, (ox, oy) = spec.resolution, spec.origin
        inside = occ[1:-1, 1:-1].sum()
        cells += inside
        discs += len(spec.meta["cylinders"]) * math.pi * spec.meta["cylinder_radius"] ** 2 / res**2
        route = spec.route
        for k in np.linspace(0, len(route) - 2, args.poses).astype(int):
            x, y = route[k]
            yaw = math.atan2(*(route[k + 1] - route[k])[::-1])
            r = np.asarray(world.scan((x, y, yaw), lidar, seed=k).ranges)
            a = yaw + lidar.angle_min + np.arange(r.size) * lidar.angle_increment
            ok = np.isfinite(r) & (r <= OBSTACLE_RANGE)
            cx = np.floor((x + r[ok] * np.cos(a[ok]) - ox) / res).astype(int)
            cy = np.floor((y + r[ok] * np.sin(a[ok]) - oy) / res).astype(int)
            hit = np.unique(np.stack([cy, cx], axis=1), axis=0)
            inb = (
                (hit[:, 0] >= 0) & (hit[:, 0] < occ.shape[0]) & (hit[:, 1] >= 0) & (hit[:, 1] < occ.shape[1])
            )
            hit = hit[inb]
            marked += len(hit)
            free += int((~occ[hit[:, 0], hit[:, 1]]).sum())
    print(
        f"noise {lidar.noise_std} m: marked obstacle cells {marked}, free in the world: {free} "
        f"({100.0 * free / marked:.1f} %)"
    )
    print(f"rasterised obstacle cells / true cylinder area: {cells / discs:.2f}")


if __name__ == "__main__":
    main()
