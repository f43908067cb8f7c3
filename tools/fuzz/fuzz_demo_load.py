"""Fuzz target: mutated ``.npz`` bytes → ``Demonstration.load`` from a temporary file.
Bad input must be a ValueError; ``load`` never unpickles, so no input may run code."""

import os
import sys
import tempfile

import atheris
import numpy as np

with atheris.instrument_imports(include=["appld"]):
    from appld import Demonstration, StaticMap

sys.path.insert(0, os.path.dirname(__file__))
from harness import main
from seeds import short_demo

_FILE = os.path.join(tempfile.mkdtemp(prefix="appld-fuzz-demo-"), "demo.npz")


def seeds():
    demo = short_demo(beams=8)
    n = len(demo.scan_times)
    variants = [
        demo,
        Demonstration(
            **{k: getattr(demo, k) for k in _FIELDS},
            static_map=StaticMap(np.eye(6, dtype=np.int8) * 100, 0.5, (-1.0, -1.0)),
            region_labels=np.arange(n) % 2,
            region_names=["open", "narrow"],
            meta={"note": "seed"},
        ),
        demo.slice(0.0, 0.5),
    ]
    for d in variants:
        d.save(_FILE)
        with open(_FILE, "rb") as f:
            yield f.read()


_FIELDS = (
    "scan_times",
    "ranges",
    "angle_min",
    "angle_increment",
    "range_min",
    "range_max",
    "odom_times",
    "poses",
    "velocities",
    "cmd_times",
    "commands",
    "goal",
)


def target(data: bytes) -> None:
    with open(_FILE, "wb") as f:
        f.write(data)
    Demonstration.load(_FILE)


if __name__ == "__main__":
    main(target, seeds, (ValueError,))
