"""The C++ consumer example (built against the installed package by CTest's
consumer_builds_against_installed_package) loads a tuned model and drives a robot loop."""

import subprocess

import pytest

import appld
from appld.native.simulator import RunConfig, Simulator
from appld.sim import make_world


def test_consumer_loads_a_model_and_produces_commands(repo_root, tmp_path):
    binary = repo_root / "build" / "consumer_test" / "build" / "appld_consumer"
    if not binary.exists():
        pytest.skip("run CTest first: it builds the consumer against the installed package")
    spec = make_world("jackal_maze", 0)
    curve = spec.regions[0]
    demo = (
        Simulator(spec)
        .run(appld.DwaPlanner({"max_vel_x": 1.0}), curve.start, curve.goal, RunConfig(time_limit=8.0))
        .to_demonstration()
    )
    t0, t1 = demo.scan_times[0], demo.cmd_times[-1] + 0.01
    model = appld.tune(
        demo,
        "dwa",
        max_evals=3,
        no_context_evals=2,
        segmenter=lambda d: [(t0, (t0 + t1) / 2), ((t0 + t1) / 2, t1)],
        merge_threshold=None,
        validate=False,
    )
    path = tmp_path / "model.json"
    model.save(path)
    out = subprocess.run([str(binary), str(path)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "planner dwa, 2 contexts" in out.stdout
    cycles = [line for line in out.stdout.splitlines() if line.startswith("cycle")]
    assert len(cycles) >= 3 and all("cmd v=" in line for line in cycles)
    bad = subprocess.run([str(binary), str(tmp_path / "missing.json")], capture_output=True, text=True)
    assert bad.returncode != 0 and "error" in bad.stderr
