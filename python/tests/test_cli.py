"""The `appld` command line, run in-process through `main([...])`."""

import subprocess
import sys

import numpy as np
import pytest

from appld.cli import EXIT_FAILED, EXIT_OK, EXIT_USAGE, main
from appld.demonstration import Demonstration


@pytest.fixture(scope="module")
def bwi_npz(tmp_path_factory):
    path = tmp_path_factory.mktemp("cli") / "bwi.npz"
    assert main(["simulate", "--world", "bwi_hallway", "--demonstrator", "human", "--seed", "3",
                 "-o", str(path)]) == EXIT_OK
    return path


def test_simulate_human_writes_a_demo(bwi_npz, capsys):
    demo = Demonstration.load(bwi_npz)
    assert 14 < demo.duration < 21
    assert list(demo.region_names) == ["hallway"]
    from appld.sim import human
    from appld.sim import make_world
    np.testing.assert_array_equal(demo.commands, human(make_world("bwi_hallway"), seed=3).commands)


def test_simulate_prints_a_summary(tmp_path, capsys):
    out = tmp_path / "demo.npz"
    assert main(["simulate", "--world", "bwi_hallway", "-o", str(out)]) == EXIT_OK
    text = capsys.readouterr().out
    assert "duration" in text and "scans" in text and "50.0 Hz" in text and "hallway" in text
    assert out.is_file()


def test_simulate_planted(tmp_path, capsys):
    out = tmp_path / "planted.npz"
    assert main(["simulate", "--world", "bwi_hallway", "--demonstrator", "planted", "-o", str(out)]) == EXIT_OK
    assert "planted eband" in capsys.readouterr().out
    demo = Demonstration.load(out)
    from appld.learn.replay import bc_loss
    assert bc_loss(demo, "eband", None) == pytest.approx(0.0, abs=1e-12)


def test_simulate_run(tmp_path, capsys):
    params = tmp_path / "p.yaml"
    params.write_text("max_vel_lin: 0.6\nmax_vel_th: 0.8\n")
    assert main(["simulate", "--run", "--world", "bwi_hallway", "--planner", "eband",
                 "--params", str(params), "--time-limit", "60"]) == EXIT_OK
    text = capsys.readouterr().out
    assert "outcome    success" in text and "time" in text


def test_simulate_run_failure_is_exit_1(capsys):
    assert main(["simulate", "--run", "--world", "bwi_hallway", "--time-limit", "2"]) == EXIT_FAILED
    assert "outcome    timeout" in capsys.readouterr().out


def test_import_bag(bwi_npz, tmp_path, capsys):
    from appld.io import write_bag
    bag = tmp_path / "demo.bag"
    write_bag(Demonstration.load(bwi_npz), bag)
    out = tmp_path / "imported.npz"
    assert main(["import-bag", str(bag), "-o", str(out), "--goal", "/move_base_simple/goal",
                 "--map", "/map"]) == EXIT_OK
    text = capsys.readouterr().out
    assert "/move_base_simple/goal" in text and "10.0 Hz" in text and "50.0 Hz" in text
    demo, original = Demonstration.load(out), Demonstration.load(bwi_npz)
    np.testing.assert_allclose(demo.commands, original.commands)
    np.testing.assert_allclose(demo.goal, original.goal)
    assert demo.static_map is not None


@pytest.mark.parametrize("argv, message", [
    (["simulate", "--world", "nowhere"], "unknown world 'nowhere'"),
    (["simulate", "--run", "--world", "bwi_hallway", "--params", "/no/such/p.yaml"], "does not exist"),
    (["import-bag", "/no/such/demo.bag", "-o", "x.npz"], "does not exist"),
    (["simulate", "--world", "bwi_hallway", "-o", "/no/such/dir/demo.npz"], "does not exist"),
    (["simulate", "--run", "--world", "bwi_hallway", "--time-limit", "-1"], "must be positive"),
])
def test_bad_input_is_exit_2(argv, message, capsys):
    assert main(argv) == EXIT_USAGE
    err = capsys.readouterr().err
    assert err.startswith("appld: error: ") and message in err
    assert "Traceback" not in err


def test_unknown_parameter_name(tmp_path, capsys):
    params = tmp_path / "p.yaml"
    params.write_text("max_speed: 1.0\n")
    assert main(["simulate", "--run", "--world", "bwi_hallway", "--params", str(params)]) == EXIT_USAGE
    err = capsys.readouterr().err
    assert "unknown eband parameter 'max_speed'" in err and "max_vel_lin" in err


def test_params_file_must_be_a_mapping(tmp_path, capsys):
    params = tmp_path / "p.yaml"
    params.write_text("- 1\n- 2\n")
    assert main(["simulate", "--run", "--world", "bwi_hallway", "--params", str(params)]) == EXIT_USAGE
    assert "mapping" in capsys.readouterr().err


def test_argparse_errors_return_2(capsys):
    assert main(["simulate", "--demonstrator", "robot"]) == EXIT_USAGE
    assert main([]) == EXIT_USAGE
    assert main(["frobnicate"]) == EXIT_USAGE


def test_python_dash_m(repo_root):
    import os
    env = dict(os.environ, PYTHONPATH=str(repo_root / "python"))
    r = subprocess.run([sys.executable, "-m", "appld", "--help"], capture_output=True, text=True, env=env)
    assert r.returncode == 0 and "simulate" in r.stdout and "import-bag" in r.stdout
    r = subprocess.run([sys.executable, "-m", "appld", "simulate", "--world", "x"], capture_output=True,
                       text=True, env=env)
    assert r.returncode == 2 and "appld: error: unknown world" in r.stderr and "Traceback" not in r.stderr
