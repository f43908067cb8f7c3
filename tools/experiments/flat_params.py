"""Which of a tuned model's continuous parameters matter where it was tuned: per context,
the change of its BC loss (over the context's segments of the demonstration) when one
parameter at a time is set to its lower bound, its midpoint and its upper bound, the
others kept. A row of zeros is a parameter the demonstration does not constrain there
(the compass polish moves such parameters to a bound; see `appld.learn.optimize`).

    .venv/bin/python tools/experiments/flat_params.py OUT/jackal_maze_model.json OUT/jackal_maze_demo.npz

The README's Table II paragraph quotes this table.
"""

from __future__ import annotations

import argparse

from appld.demonstration import Demonstration
from appld.learn.replay import pieces_bc_loss
from appld.model import load_model
from appld.native.planning import planner_spec


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model", help="a tuned model (.json)")
    ap.add_argument("demo", help="the demonstration it was tuned on (.npz)")
    args = ap.parse_args()
    model = load_model(args.model)
    demo = Demonstration.load(args.demo)
    spec = [p for p in planner_spec(model.planner, model.robot) if not p.integer]
    for c in model.contexts:
        segments = [tuple(s) for s in c.segments]

        def loss(params, segments=segments):
            return pieces_bc_loss(demo, model.planner, [(params, s) for s in segments], robot=model.robot)

        base = loss(c.params)
        print(f"{c.name}: BC loss {base:.5f}; change at lower bound / midpoint / upper bound")
        for p in spec:
            values = (p.lower, 0.5 * (p.lower + p.upper), p.upper)
            changes = [loss(dict(c.params, **{p.name: v})) - base for v in values]
            print(f"  {p.name:<18} {c.params[p.name]:7.3f}  " + "  ".join(f"{d:+.5f}" for d in changes))


if __name__ == "__main__":
    main()
