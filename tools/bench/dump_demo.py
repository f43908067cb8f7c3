"""Writes a Demonstration (.npz) as the raw little-endian dump `build/bench_replay_dwa`
reads (its header comment gives the layout), so that the C++ replay benchmark can run on
a recorded or simulated demonstration without Python in the timed loop.

    .venv/bin/python tools/bench/dump_demo.py OUT/jackal_maze_demo.npz /tmp/demo.bin
    build/bench_replay_dwa /tmp/demo.bin
"""

from __future__ import annotations

import argparse
import struct

import numpy as np

from appld.demonstration import Demonstration


def dump(demo: Demonstration, path) -> None:
    with open(path, "wb") as f:
        f.write(struct.pack("<q", demo.ranges.shape[1]))
        f.write(struct.pack("<4d", demo.angle_min, demo.angle_increment, demo.range_min, demo.range_max))
        for a in (
            demo.scan_times,
            demo.ranges,
            demo.odom_times,
            demo.poses,
            demo.velocities,
            demo.cmd_times,
            demo.commands,
            demo.goal,
        ):
            a = np.ascontiguousarray(a, dtype="<f8").ravel()
            f.write(struct.pack("<q", a.size))
            f.write(a.tobytes())
        m = demo.static_map
        if m is None:
            f.write(struct.pack("<qq", 0, 0))
            return
        cells = np.ascontiguousarray(m.occupancy, dtype=np.uint8)  # as the C API takes it
        f.write(struct.pack("<qq", cells.shape[1], cells.shape[0]))
        f.write(struct.pack("<3d", m.map_resolution, m.map_origin[0], m.map_origin[1]))
        f.write(cells.tobytes())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("demo", help="a Demonstration (.npz)")
    ap.add_argument("out", help="the dump to write")
    args = ap.parse_args()
    dump(Demonstration.load(args.demo), args.out)


if __name__ == "__main__":
    main()
