"""Runs the atheris fuzz targets for a while each and prints, per target, the executions,
the crashes and the coverage atheris reached (``cov:`` edges at the end, and how many of
them the run added to its seed corpus's). Exits non-zero when any target crashed; the
crashing inputs are kept (their paths are printed) to become regression tests.

    python tools/fuzz/run.py --seconds 30 --target all
"""

from __future__ import annotations

import argparse
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
TARGETS = sorted(p.stem.removeprefix("fuzz_") for p in HERE.glob("fuzz_*.py"))


def _cov(line: str) -> int | None:
    found = re.search(r"cov: (\d+)", line)
    return int(found.group(1)) if found else None


def run(target: str, seconds: int, seed: int, work: pathlib.Path, runs: int | None = None) -> dict:
    script = str(HERE / f"fuzz_{target}.py")
    corpus, artifacts = work / target / "corpus", work / target / "crashes"
    artifacts.mkdir(parents=True, exist_ok=True)
    # The targets' scratch files (tempfile's) go here: libFuzzer ends the process with
    # exit(), which skips Python's clean-up, so they are removed from outside.
    scratch = work / target / "scratch"
    scratch.mkdir(exist_ok=True)
    env = dict(os.environ, TMPDIR=str(scratch))
    subprocess.run([sys.executable, script, "--write-seeds", str(corpus)], check=True, env=env)
    log = subprocess.run(
        [
            sys.executable,
            script,
            f"-max_total_time={seconds}",
            *([f"-runs={runs}"] if runs else []),
            f"-seed={seed}",
            "-timeout=20",
            "-rss_limit_mb=4096",
            f"-artifact_prefix={artifacts}/",
            str(corpus),
        ],
        capture_output=True,
        text=True,
        env=env,
    )
    shutil.rmtree(scratch, ignore_errors=True)
    lines = log.stderr.splitlines()
    seeded = next((_cov(line) for line in lines if "INITED" in line), None)
    final = [c for c in map(_cov, lines) if c is not None]
    done = [int(m.group(1)) for m in (re.search(r"Done (\d+) runs", line) for line in lines) if m]
    # Without the closing "Done" line (a crash), the last status line's "#N" is the count.
    counts = [int(m.group(1)) for m in (re.match(r"#(\d+)\s", line) for line in lines) if m]
    crashes = sorted(str(p) for p in artifacts.iterdir())
    if log.returncode != 0 and not crashes:
        crashes = [f"exit status {log.returncode} without a saved input"]
    if crashes:
        sys.stderr.write("\n".join(lines[-60:]) + "\n")
    return {
        "target": target,
        "executions": done[-1] if done else (counts[-1] if counts else 0),
        "crashes": crashes,
        "cov": final[-1] if final else 0,
        "new_cov": (final[-1] - seeded) if final and seeded is not None else 0,
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seconds", type=int, default=30, help="fuzzing time per target")
    parser.add_argument("--target", default="all", choices=["all", *TARGETS])
    parser.add_argument("--seed", type=int, default=1, help="libFuzzer's random seed")
    parser.add_argument(
        "--runs", type=int, help="stop a target after this many executions (or --seconds, if sooner)"
    )
    parser.add_argument(
        "--workdir", type=pathlib.Path, help="corpora and crashes (default: a temporary folder)"
    )
    args = parser.parse_args(argv)
    work = args.workdir or pathlib.Path(tempfile.mkdtemp(prefix="appld-fuzz-"))
    results = [
        run(t, args.seconds, args.seed, work, args.runs)
        for t in (TARGETS if args.target == "all" else [args.target])
    ]
    print(f"{'target':<16} {'executions':>11} {'crashes':>8} {'cov':>6} {'new cov':>8}")
    for r in results:
        print(
            f"{r['target']:<16} {r['executions']:>11} {len(r['crashes']):>8} {r['cov']:>6} {r['new_cov']:>8}"
        )
        for c in r["crashes"]:
            print(f"  crash: {c}")
    print(f"corpora and crashes: {work}")
    return 1 if any(r["crashes"] for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
