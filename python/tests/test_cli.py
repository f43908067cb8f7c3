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
    assert (
        main(
            ["simulate", "--world", "bwi_hallway", "--demonstrator", "human", "--seed", "3", "-o", str(path)]
        )
        == EXIT_OK
    )
    return path


def test_simulate_human_writes_a_demo(bwi_npz, capsys):
    demo = Demonstration.load(bwi_npz)
    assert 27 < demo.duration < 34  # 12 m at the office pace of 0.40 m/s
    assert list(demo.region_names) == ["hallway"]
    from appld.sim import human, make_world

    np.testing.assert_array_equal(demo.commands, human(make_world("bwi_hallway"), seed=3).commands)


def test_simulate_prints_a_summary(tmp_path, capsys):
    out = tmp_path / "demo.npz"
    assert main(["simulate", "--world", "bwi_hallway", "-o", str(out)]) == EXIT_OK
    text = capsys.readouterr().out
    assert "duration" in text and "scans" in text and "50.0 Hz" in text and "hallway" in text
    assert out.is_file()


def test_simulate_planted(tmp_path, capsys):
    out = tmp_path / "planted.npz"
    assert (
        main(["simulate", "--world", "bwi_hallway", "--demonstrator", "planted", "-o", str(out)]) == EXIT_OK
    )
    assert "planted eband" in capsys.readouterr().out
    demo = Demonstration.load(out)
    from appld.learn.replay import bc_loss

    assert bc_loss(demo, "eband", None) == pytest.approx(0.0, abs=1e-12)


def test_simulate_run(tmp_path, capsys):
    params = tmp_path / "p.yaml"
    params.write_text("max_vel_lin: 0.6\nmax_vel_th: 0.8\n")
    assert (
        main(
            [
                "simulate",
                "--run",
                "--world",
                "bwi_hallway",
                "--planner",
                "eband",
                "--params",
                str(params),
                "--time-limit",
                "60",
            ]
        )
        == EXIT_OK
    )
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
    assert (
        main(["import-bag", str(bag), "-o", str(out), "--goal", "/move_base_simple/goal", "--map", "/map"])
        == EXIT_OK
    )
    text = capsys.readouterr().out
    assert "/move_base_simple/goal" in text and "10.0 Hz" in text and "50.0 Hz" in text
    demo, original = Demonstration.load(out), Demonstration.load(bwi_npz)
    np.testing.assert_allclose(demo.commands, original.commands)
    np.testing.assert_allclose(demo.goal, original.goal)
    assert demo.static_map is not None


@pytest.mark.parametrize(
    "argv, message",
    [
        (["simulate", "--world", "nowhere"], "unknown world 'nowhere'"),
        (["simulate", "--run", "--world", "bwi_hallway", "--params", "/no/such/p.yaml"], "does not exist"),
        (["import-bag", "/no/such/demo.bag", "-o", "x.npz"], "does not exist"),
        (["simulate", "--world", "bwi_hallway", "-o", "/no/such/dir/demo.npz"], "does not exist"),
        (["simulate", "--run", "--world", "bwi_hallway", "--time-limit", "-1"], "must be positive"),
    ],
)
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
    r = subprocess.run(
        [sys.executable, "-m", "appld", "simulate", "--world", "x"], capture_output=True, text=True, env=env
    )
    assert r.returncode == 2 and "appld: error: unknown world" in r.stderr and "Traceback" not in r.stderr


@pytest.fixture(scope="module")
def bwi_model(bwi_npz, tmp_path_factory):
    path = tmp_path_factory.mktemp("cli_tune") / "model.json"
    argv = ["tune", str(bwi_npz), "--planner", "eband", "-o", str(path), "--max-evals", "4", "--workers", "2"]
    assert main([*argv, "--validate", "trials=1,candidates=2"]) == EXIT_OK
    return path


def test_tune_writes_a_loadable_model_and_prints_the_tables(bwi_model, capsys):
    import appld

    model = appld.load_model(bwi_model)
    assert model.planner == "eband"
    assert len(model.contexts) >= 1
    v = model.report["validation"]
    assert v["config"]["trials"] == 1 and v["config"]["candidates"] == 2 and v["world"] == "static map"
    assert len(v["contexts"]) == len(model.contexts) and v["course"]["trials"] == 1


def test_tune_validation_flags(bwi_npz, tmp_path, capsys):
    argv = ["tune", str(bwi_npz), "--planner", "eband", "-o", str(tmp_path / "m.json"), "--max-evals", "2"]
    assert main([*argv, "--no-validate", "--validate", "trials=2"]) == EXIT_USAGE
    assert "contradict" in capsys.readouterr().err
    assert main([*argv, "--validate", "trails=2"]) == EXIT_USAGE
    assert "key one of trials" in capsys.readouterr().err
    assert main([*argv, "--no-validate"]) == EXIT_OK
    assert "Closed-loop validation" not in capsys.readouterr().out
    import appld

    assert appld.load_model(tmp_path / "m.json").report["validation"] is None
    assert main([*argv, "--validate", "trials=1,candidates=1,course=off"]) == EXIT_OK
    out = capsys.readouterr().out
    assert "Closed-loop validation" in out and "world: the demonstration's static map" in out


@pytest.mark.slow
def test_evaluate_writes_json_and_csv(bwi_model, bwi_npz, tmp_path, capsys):
    argv = ["evaluate", str(bwi_model), "--world", "bwi_hallway", "--demo", str(bwi_npz), "--trials", "1"]
    assert main([*argv, "-o", str(tmp_path)]) == EXIT_OK
    out = capsys.readouterr().out
    assert "APPLD" in out and "DEFAULT" in out
    assert (tmp_path / "evaluation.json").stat().st_size > 0
    assert (tmp_path / "evaluation.csv").read_text().count("\n") >= 4


def test_plot_writes_figures(bwi_model, bwi_npz, tmp_path, capsys):
    argv = ["plot", str(bwi_npz), str(bwi_model), "-o", str(tmp_path), "--world", "bwi_hallway"]
    assert main(argv) == EXIT_OK
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert pngs, "no figure written"
    assert all((tmp_path / p).read_bytes()[:4] == b"\x89PNG" for p in pngs)


def test_reproduce_and_its_alias_demo_parse_the_same():
    from appld.cli import build_parser

    parser = build_parser()
    a = parser.parse_args(["reproduce", "-o", "x", "--trials", "2"])
    b = parser.parse_args(["demo", "-o", "x", "--trials", "2"])
    assert a.func is b.func
    assert (a.output, a.trials, a.max_evals) == (b.output, b.trials, b.max_evals) == ("x", 2, 200)
    assert a.planner == "dwa" and parser.parse_args(["reproduce", "--planner", "dwb"]).planner == "dwb"


@pytest.mark.slow
def test_reproduce_runs_both_experiments(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["reproduce", "-o", str(out), "--trials", "1", "--max-evals", "2", "--workers", "2"]
    assert main([*argv, "--validate", "trials=1,candidates=1"]) == EXIT_OK
    tables = (out / "tables.txt").read_text()
    assert "Table II" in tables and "Table III" in tables and "bwi_hallway" in tables
    assert tables.count("Closed-loop validation") == 2 and "APPLD (not validated)" in tables
    assert (out / "jackal_maze_model.json").exists() and (out / "bwi_hallway_model.json").exists()


@pytest.mark.slow
def test_reproduce_runs_the_dwb_variant(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["reproduce", "-o", str(out), "--trials", "1", "--max-evals", "2", "--workers", "2"]
    assert main([*argv, "--planner", "dwb", "--no-validate"]) == EXIT_OK
    assert "tuning DWB" in (out / "tables.txt").read_text()
    from appld.model import load_model

    assert load_model(out / "jackal_maze_model.json").planner == "dwb"


def test_map_writes_map_server_files_and_a_figure(bwi_npz, tmp_path, capsys):
    from appld.io.map_server import load_map_server
    from appld.native.occupancy import occupancy_map

    assert main(["map", str(bwi_npz), "-o", str(tmp_path / "maps"), "--resolution", "0.1"]) == EXIT_OK
    out = capsys.readouterr().out
    assert "occupied" in out and "unknown" in out
    loaded = load_map_server(tmp_path / "maps" / "bwi.yaml")
    built = occupancy_map(Demonstration.load(bwi_npz), resolution=0.1)
    np.testing.assert_array_equal(loaded.occupancy, built.occupancy)
    assert loaded.map_resolution == pytest.approx(0.1)
    assert (tmp_path / "maps" / "bwi.pgm").read_bytes()[:2] == b"P5"
    assert (tmp_path / "maps" / "bwi_map.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["map", str(bwi_npz), "-o", str(tmp_path), "--resolution", "-1"]) == EXIT_USAGE
    assert "resolution" in capsys.readouterr().err


def test_tune_takes_several_demonstrations(bwi_npz, tmp_path, capsys):
    import appld

    path = tmp_path / "two.json"
    argv = ["tune", str(bwi_npz), str(bwi_npz), "--planner", "eband", "-o", str(path), "--max-evals", "2"]
    assert main([*argv, "--no-validate"]) == EXIT_OK
    assert "(2 files)" in capsys.readouterr().out
    model = appld.load_model(path)
    # The same hallway twice is one context met in both files.
    assert len(model.contexts) == 1 and model.contexts[0].demos == [0, 1]


def test_tune_checks_its_output_before_the_work(bwi_npz, tmp_path, capsys):
    argv = ["tune", str(bwi_npz), "--planner", "eband", "--max-evals", "2", "--no-validate"]
    assert main([*argv, "-o", str(tmp_path)]) == EXIT_USAGE
    assert "is a directory" in capsys.readouterr().err
    assert main([*argv, "-o", str(tmp_path / "no" / "m.json")]) == EXIT_USAGE
    assert "does not exist" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []  # nothing written, not even a temporary


def test_a_flat_loss_is_refused_unless_forced(tmp_path, capsys):
    # A robot that never moves and is never told to: every θ replays as the same zeros.
    from appld.native.planning import World
    from appld.sim import make_world

    spec = make_world("jackal_maze", 0)
    t = np.arange(0.0, 4.0, 0.1)
    pose = np.array(spec.regions[0].start)
    scan = World(spec.occupancy, spec.resolution, spec.origin).scan(pose)
    demo = Demonstration(
        scan_times=t,
        ranges=np.tile(scan.ranges, (t.size, 1)),
        angle_min=scan.angle_min,
        angle_increment=scan.angle_increment,
        range_min=scan.range_min,
        range_max=scan.range_max,
        odom_times=t,
        poses=np.tile(pose, (t.size, 1)),
        velocities=np.zeros((t.size, 2)),
        cmd_times=t,
        commands=np.zeros((t.size, 2)),
        goal=pose,
        static_map=spec.static_map(),
    )
    path = tmp_path / "still.npz"
    demo.save(path)
    model = tmp_path / "m.json"
    argv = ["tune", str(path), "-o", str(model), "--max-evals", "3", "--no-validate"]
    with pytest.warns(UserWarning, match="did not change"):
        assert main(argv) == EXIT_FAILED
    assert "not writing the model" in capsys.readouterr().err and not model.exists()
    with pytest.warns(UserWarning, match="did not change"):
        assert main([*argv, "--force"]) == EXIT_OK
    assert main(["export", str(model), "--format", "rosparam", "-o", str(tmp_path / "p")]) == EXIT_USAGE
    assert "--force" in capsys.readouterr().err
    assert (
        main(["export", str(model), "--format", "rosparam", "-o", str(tmp_path / "p"), "--force"]) == EXIT_OK
    )
