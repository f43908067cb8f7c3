"""How the hallway's BC-loss ordering (EXPERT against DEFAULT) depends on the simulated
demonstrator's pace: for a few cruising speeds and seeds, the demonstration's mean speed,
the speed each preset's e-band cruises at when replayed on it, and both BC losses.

    .venv/bin/python tools/experiments/hallway_pace.py [--speeds 0.40,0.45,0.75] [--seeds 4]

The README's hallway paragraph quotes this table.
"""

from __future__ import annotations

import argparse

import numpy as np

from appld.learn.replay import replay
from appld.native.planning import planner_preset
from appld.sim import human, make_world
from appld.sim.human import HUMAN_STYLES


def _pace(speed: float) -> dict:
    """The office style with its speed limits scaled to cruise at `speed`."""
    base = HUMAN_STYLES["bwibot"]
    scale = speed / base.max_speed
    return {
        "max_speed": speed,
        "speed_knots": tuple(v * scale for v in base.speed_knots),
        "pinch_speeds": tuple(v * scale for v in base.pinch_speeds),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", default="0.40,0.45,0.75", help="demonstrator cruising speeds, m/s")
    parser.add_argument("--seeds", type=int, default=4, help="demonstrations per speed (seeds 0..N-1)")
    args = parser.parse_args()
    world = make_world("bwi_hallway")
    presets = {name: planner_preset("eband", name) for name in ("default", "expert")}
    print(
        f"{'pace':>5} {'seed':>4} {'demo v':>7} {'DEFAULT v':>9} {'EXPERT v':>8} {'DEFAULT':>8} {'EXPERT':>8}"
    )
    for speed in (float(s) for s in args.speeds.split(",")):
        for seed in range(args.seeds):
            demo = human(world, seed=seed, **_pace(speed))
            row = [f"{speed:5.2f}", f"{seed:4d}", f"{demo.commands[:, 0].mean():7.3f}"]
            losses = []
            for name in ("default", "expert"):
                out = replay(demo, "eband", presets[name])
                row.append(f"{np.mean(out.matched[:, 3]):{9 if name == 'default' else 8}.3f}")
                losses.append(out.loss)
            row += [f"{loss:8.4f}" for loss in losses]
            print(" ".join(row), flush=True)


if __name__ == "__main__":
    main()
