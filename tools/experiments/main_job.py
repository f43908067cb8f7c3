"""Produces every table and figure the README shows: the main job (both experiments)
into one folder. Same as `appld demo -o DIR`.

Run: .venv/bin/python tools/experiments/main_job.py [--output out] [--trials 10] [--max-evals 60] [--seed 0]
"""

import argparse

from appld.paper.experiment import run_experiment


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--output", default="out")
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--max-evals", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args()
    run_experiment(
        args.output, trials=args.trials, max_evals=args.max_evals, seed=args.seed, workers=args.workers
    )


if __name__ == "__main__":
    main()
