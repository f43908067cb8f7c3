"""What every fuzz target shares: writing its own seed corpus, and the rule that an input
may fail only with an allowed exception (the project's own errors) while anything else is a
crash that atheris reports (and saves as a crash-* file).

A target script is run as ``python fuzz_X.py --write-seeds DIR`` to create its corpus, or
with libFuzzer's arguments (``-max_total_time=30 -seed=1 DIR``) to fuzz; given a file
instead of a directory it replays that one input, which is how a crash is reproduced.
"""

from __future__ import annotations

import contextlib
import pathlib
import sys
import warnings

import atheris


def main(target, seeds, allowed: tuple[type[BaseException], ...]) -> None:
    """Runs `target(data: bytes)` under atheris; `seeds()` yields the seed inputs (bytes)."""
    if len(sys.argv) == 3 and sys.argv[1] == "--write-seeds":
        out = pathlib.Path(sys.argv[2])
        out.mkdir(parents=True, exist_ok=True)
        for i, data in enumerate(seeds()):
            (out / f"seed-{i:03d}").write_bytes(data)
        return
    # Warnings are how the library reports suspicious-but-usable data: allowed, and
    # silenced so that they do not flood the fuzzer's output.
    warnings.simplefilter("ignore")

    def one_input(data: bytes) -> None:
        with contextlib.suppress(allowed):
            target(data)

    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()
