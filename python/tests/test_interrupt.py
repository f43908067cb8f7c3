"""Ctrl-C or SIGTERM during `appld tune`: no model file (not even a partial one), a
message saying where the tune stopped, and the shell's exit status for the signal."""

import os
import pathlib
import re
import signal
import subprocess
import sys
import time

import pytest

import appld


@pytest.mark.parametrize(("sig", "status"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_an_interrupted_tune_writes_no_model_and_says_where_it_stopped(curve_demo, tmp_path, sig, status):
    demo, model = tmp_path / "demo.npz", tmp_path / "model.json"
    curve_demo.save(demo)
    # The child imports the appld this test runs (the installed package in CI, a source
    # tree with APPLD_LIBRARY here and there), not necessarily the checkout's.
    env = {**os.environ, "PYTHONPATH": str(pathlib.Path(appld.__file__).resolve().parents[1])}
    # The CLI's own main(), in a process that prints "searching" when the first search
    # opens its progress bar: the signal then lands mid-search, not during the imports
    # (whose KeyboardInterrupt no handler of the package can catch). The budget is one the
    # tune cannot spend before the signal.
    # A process started in the background by a non-interactive shell inherits SIGINT as
    # ignored, and Python then installs no KeyboardInterrupt handler; the child restores
    # the interactive default, which is what Ctrl-C in a terminal meets.
    child = (
        "import signal, sys\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "from appld import cli\n"
        "from appld.learn import optimize\n"
        "real = optimize.progress_bar\n"
        "def announcing(*a, **k):\n"
        "    print('searching', flush=True)\n"
        "    return real(*a, **k)\n"
        "optimize.progress_bar = announcing\n"
        "sys.exit(cli.main(sys.argv[1:]))\n"
    )
    args = ["tune", str(demo), "-o", str(model), "--no-validate", "--max-evals", "100000", "--workers", "1"]
    tune = subprocess.Popen(
        [sys.executable, "-c", child, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    # Lines before it (the robot profile) are the CLI's own output.
    assert "searching\n" in iter(tune.stdout.readline, ""), tune.communicate()
    time.sleep(2.0)  # a few evaluations
    tune.send_signal(sig)
    _out, err = tune.communicate(timeout=120)
    assert tune.returncode == status, err
    found = re.search(
        rf"tune interrupted \({sig.name}\) in (.+), after (\d+) evaluations; no model written to", err
    )
    assert found, err
    assert found.group(1) in ("no context",) or re.fullmatch(r"context \d+/\d+", found.group(1)), err
    assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demo.npz"]
