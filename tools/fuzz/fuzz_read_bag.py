"""Fuzz target: mutated or truncated ROS 1 bag bytes → ``appld.io.read_bag`` from a
temporary file. The seed is a bag ``write_bag`` made of a short simulated demonstration.
Bad input must be a ValueError."""

import os
import sys
import tempfile

import atheris

with atheris.instrument_imports(include=["appld", "rosbags"]):
    import rosbags.rosbag1  # noqa: F401  (instrumented: its parser is what the mutations reach)

    from appld.io import read_bag
    from appld.io.bags import write_bag

sys.path.insert(0, os.path.dirname(__file__))
from harness import main
from seeds import short_demo

_DIR = tempfile.mkdtemp(prefix="appld-fuzz-bag-")
_FILE = os.path.join(_DIR, "demo.bag")


def seeds():
    # Short bags: opening one costs rosbags ~60 ms of message-definition parsing whatever
    # its length, and every message read adds to that, so a few messages keep a run fast.
    demo = short_demo(beams=8)
    for i, d in enumerate((demo.slice(0.0, 0.25), demo.slice(0.0, 0.6))):
        path = os.path.join(_DIR, f"seed-{i}.bag")
        write_bag(d, path, laser_pose=(0.1, 0.0, 0.0))
        with open(path, "rb") as f:
            data = f.read()
        os.unlink(path)
        yield data
        yield data[: len(data) // 2]


def target(data: bytes) -> None:
    with open(_FILE, "wb") as f:
        f.write(data)
    read_bag(_FILE, progress=False)


if __name__ == "__main__":
    main(target, seeds, (ValueError,))
