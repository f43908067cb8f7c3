"""`appld export --format rosparam`: one YAML per context under the ROS names the real
planners read, an index, atomic and non-destructive writing."""

import hashlib
import math

import pytest
import yaml

import appld
from appld.cli import EXIT_OK, EXIT_USAGE, main
from appld.io.rosparam import export_rosparam, load_index, reconfigure_servers, ros_params
from appld.learn.features import FeatureSpec
from appld.model import Context, Model

SCAN = {"beams": 720, "angle_min": -2.356, "angle_increment": 0.00655, "range_min": 0.1, "range_max": 30.0}

# The names base_local_planner's TrajectoryPlannerROS reads for APPLD's DWA parameters.
DWA_ROS = {
    "max_vel_x",
    "max_vel_theta",
    "min_vel_theta",
    "vx_samples",
    "vtheta_samples",
    "occdist_scale",
    "path_distance_bias",
    "pdist_scale",
    "goal_distance_bias",
    "gdist_scale",
    "meter_scoring",
    "dwa",
}
EBAND_ROS = {
    "max_vel_lin",
    "max_vel_th",
    "eband_internal_force_gain",
    "eband_external_force_gain",
    "costmap_weight",
}


def defaults(kind):
    return {p.name: (int(p.default) if p.integer else p.default) for p in appld.planner_spec(kind)}


def dwa_model(names=("context 0", "context 1", "default")):
    """A DWA model built directly, with awkward values (long reprs, bounds, ints)."""
    base = defaults("dwa")
    thetas = [
        dict(base, max_vel_x=1.2345678901234567, vx_samples=11, pdist_scale=0.1 + 0.2, inflation_radius=0.41),
        dict(base, max_vel_theta=0.314, vtheta_samples=60, occdist_scale=0.0, gdist_scale=1e-05),
        dict(base, max_vel_x=2.0, inflation_radius=0.1, vx_samples=3),
    ]
    contexts = [
        Context(n, th, [(4.0 * k, 4.0 * k + 4.0)], 0.1 * k, 0.5, 0.3)
        for k, (n, th) in enumerate(zip(names, thetas))
    ]
    nc = dict(base, max_vel_x=0.7777777777777777)
    return Model(
        "dwa",
        [p.name for p in appld.planner_spec("dwa")],
        base,
        {"params": nc, "loss": 0.25},
        contexts,
        None,
        FeatureSpec(),
        7,
        dict(SCAN),
    )


def expected_dwa(theta):
    return {
        "max_vel_x": theta["max_vel_x"],
        "max_vel_theta": theta["max_vel_theta"],
        "min_vel_theta": -theta["max_vel_theta"],
        "vx_samples": theta["vx_samples"],
        "vtheta_samples": theta["vtheta_samples"],
        "occdist_scale": theta["occdist_scale"],
        "path_distance_bias": theta["pdist_scale"],
        "pdist_scale": theta["pdist_scale"],
        "goal_distance_bias": theta["gdist_scale"],
        "gdist_scale": theta["gdist_scale"],
        "meter_scoring": True,
        "dwa": True,
    }


def load(path):
    return yaml.safe_load(path.read_text())


@pytest.fixture(scope="module")
def eband_model(tmp_path_factory):
    """An e-band model tuned on 4 s of the BWI hallway, two contexts (halves)."""
    from appld.sim import human, make_world

    demo = human(make_world("bwi_hallway"))
    short = demo.slice(demo.scan_times[0], demo.scan_times[0] + 4.0)
    t0, t1 = short.scan_times[0], short.cmd_times[-1] + 0.01
    mid = 0.5 * (t0 + t1)
    model = appld.tune(
        short,
        "eband",
        max_evals=4,
        no_context_evals=2,
        workers=2,
        segmenter=lambda d: [(t0, mid), (mid, t1)],
        merge_threshold=None,
        validate=False,
    )
    path = tmp_path_factory.mktemp("eband") / "eband.json"
    model.save(path)
    return model, path


def test_dwa_files_hold_the_ros_names_and_exact_values(tmp_path):
    model = dwa_model()
    index = export_rosparam(model, tmp_path / "out")
    out = tmp_path / "out"
    files = [c["file"] for c in index["contexts"]]
    assert files == ["context_0.yaml", "context_1.yaml", "context_default.yaml"]  # 'default' is reserved
    assert sorted(p.name for p in out.iterdir()) == sorted(
        files + ["default.yaml", "no_context.yaml", "index.yaml"]
    )
    cases = [(f, c.params) for f, c in zip(files, model.contexts)]
    cases += [("default.yaml", model.default_params), ("no_context.yaml", model.no_context["params"])]
    for name, theta in cases:
        data = load(out / name)
        assert set(data) == {"TrajectoryPlannerROS", "local_costmap", "global_costmap"}
        tp = data["TrajectoryPlannerROS"]
        assert set(tp) == DWA_ROS
        assert tp == expected_dwa(theta)  # exact: == on floats, no rounding
        for key in ("vx_samples", "vtheta_samples"):
            assert type(tp[key]) is int
        for key in DWA_ROS - {"vx_samples", "vtheta_samples", "meter_scoring", "dwa"}:
            assert type(tp[key]) is float
        assert tp["meter_scoring"] is True and tp["dwa"] is True
        for costmap in ("local_costmap", "global_costmap"):
            assert data[costmap] == {
                "inflation_radius": theta["inflation_radius"],
                "inflation_layer": {"inflation_radius": theta["inflation_radius"]},
                "inflater_layer": {"inflation_radius": theta["inflation_radius"]},
            }
        assert (out / name).read_text().startswith("# Written by appld export")
    assert load(out / "context_0.yaml")["TrajectoryPlannerROS"]["max_vel_x"] == 1.2345678901234567
    assert load(out / "context_1.yaml")["TrajectoryPlannerROS"]["gdist_scale"] == 1e-05


def test_index_lists_every_context(tmp_path):
    model = dwa_model()
    export_rosparam(model, tmp_path)
    index = load_index(tmp_path)
    assert index == load(tmp_path / "index.yaml")
    assert index["planner"] == "dwa" and index["planner_namespace"] == "TrajectoryPlannerROS"
    assert index["window"] == 7 and index["node"] == "/move_base"
    assert [c["name"] for c in index["contexts"]] == [c.name for c in model.contexts]
    assert [c["index"] for c in index["contexts"]] == [0, 1, 2]
    for entry, c in zip(index["contexts"], model.contexts):
        assert (tmp_path / entry["file"]).is_file()
        assert entry["segments"] == [list(s) for s in c.segments]
        assert (entry["loss"], entry["default_loss"], entry["no_context_loss"]) == (
            c.loss,
            c.default_loss,
            c.no_context_loss,
        )
    assert index["default"]["file"] == "default.yaml"
    assert index["no_context"] == {"file": "no_context.yaml", "loss": 0.25}
    assert index["model"]["path"] is None and len(index["model"]["sha256"]) == 64
    servers = {s["server"]: s["keys"] for s in index["reconfigure"]}
    assert "/move_base/local_costmap/inflation_layer" in servers
    assert set(servers["/move_base/TrajectoryPlannerROS"]) <= DWA_ROS
    assert "pdist_scale" in servers["/move_base/TrajectoryPlannerROS"]  # BaseLocalPlanner.cfg's names
    assert "path_distance_bias" not in servers["/move_base/TrajectoryPlannerROS"]


def test_eband_model_from_file(eband_model, tmp_path):
    model, path = eband_model
    index = export_rosparam(path, tmp_path)
    assert index["model"] == {
        "path": str(path.resolve()),
        "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
    }
    assert index["planner"] == "eband" and index["window"] == model.window
    assert [c["file"] for c in index["contexts"]] == ["context_0.yaml", "context_1.yaml"]
    for entry, c in zip(index["contexts"], model.contexts):
        data = load(tmp_path / entry["file"])
        assert list(data) == ["EBandPlannerROS"]  # no costmap keys: e-band tunes none
        assert set(data["EBandPlannerROS"]) == EBAND_ROS
        assert data["EBandPlannerROS"] == c.params
    assert load(tmp_path / "default.yaml") == {"EBandPlannerROS": model.default_params}
    assert load(tmp_path / "no_context.yaml") == {"EBandPlannerROS": model.no_context["params"]}
    assert [s["server"] for s in reconfigure_servers("eband")] == ["/move_base/EBandPlannerROS"]


def test_reexport_overwrites_own_files_and_refuses_foreign_ones(tmp_path):
    out = tmp_path / "out"
    export_rosparam(dwa_model(), out)
    (out / "notes.txt").write_text("mine")
    small = dwa_model(names=("a",))
    small.contexts = small.contexts[:1]
    index = export_rosparam(small, out)  # overwrites; removes the stale context files
    assert [c["file"] for c in index["contexts"]] == ["a.yaml"]
    assert sorted(p.name for p in out.iterdir()) == [
        "a.yaml",
        "default.yaml",
        "index.yaml",
        "no_context.yaml",
        "notes.txt",
    ]
    assert not list(out.glob(".*.tmp"))
    (out / "default.yaml").write_text("TrajectoryPlannerROS: {max_vel_x: 1.0}\n")  # hand-written
    with pytest.raises(ValueError, match="not written by appld"):
        export_rosparam(small, out)
    assert (out / "default.yaml").read_text() == "TrajectoryPlannerROS: {max_vel_x: 1.0}\n"
    assert load(out / "a.yaml")["TrajectoryPlannerROS"]["max_vel_x"] == 1.2345678901234567  # untouched
    other = tmp_path / "other"
    other.mkdir()
    (other / "index.yaml").write_text("something: else\n")
    with pytest.raises(ValueError, match="refusing to overwrite"):
        export_rosparam(small, other)
    assert sorted(p.name for p in other.iterdir()) == ["index.yaml"]
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="not a directory"):
        export_rosparam(small, tmp_path / "file")


def test_ros_params_checks_names_and_layers():
    with pytest.raises(ValueError, match="exactly"):
        ros_params("dwa", {"max_vel_x": 1.0})
    with pytest.raises(ValueError, match="unknown planner"):
        ros_params("teb", {})
    with pytest.raises(ValueError, match="valid ROS name"):
        ros_params("dwa", defaults("dwa"), inflation_layers=("bad/name",))
    tree = ros_params("dwa", defaults("dwa"), inflation_layers=("inflation",))
    assert tree["local_costmap"] == {"inflation_radius": 0.3, "inflation": {"inflation_radius": 0.3}}
    assert math.copysign(1.0, tree["TrajectoryPlannerROS"]["min_vel_theta"]) == -1.0


def test_cli_export(eband_model, tmp_path, capsys):
    _, path = eband_model
    out = tmp_path / "exp"
    assert main(["export", str(path), "--format", "rosparam", "-o", str(out)]) == EXIT_OK
    text = capsys.readouterr().out
    assert "index.yaml" in text and "rosparam load" in text
    assert len(load_index(out)["contexts"]) == 2
    assert main(["export", str(path), "-o", str(out)]) == EXIT_OK  # again: overwrites
    capsys.readouterr()

    model = dwa_model(names=("only",))
    model.contexts = model.contexts[:1]
    dwa_path = tmp_path / "dwa.json"
    model.save(dwa_path)
    assert (
        main(["export", str(dwa_path), "-o", str(tmp_path / "dwa"), "--inflation-layer", "inflater_layer"])
        == EXIT_OK
    )
    data = load(tmp_path / "dwa" / "only.yaml")
    assert data["global_costmap"] == {"inflation_radius": 0.41, "inflater_layer": {"inflation_radius": 0.41}}


def test_cli_export_bad_input(eband_model, tmp_path, capsys):
    _, path = eband_model
    assert main(["export", str(tmp_path / "missing.json"), "-o", str(tmp_path / "x")]) == EXIT_USAGE
    assert "does not exist" in capsys.readouterr().err
    assert main(["export", str(path), "--format", "csv", "-o", str(tmp_path / "x")]) == EXIT_USAGE
    assert "unknown export format" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
    (tmp_path / "bad.json").write_text("{")
    assert main(["export", str(tmp_path / "bad.json"), "-o", str(tmp_path / "x")]) == EXIT_USAGE
    assert "not valid JSON" in capsys.readouterr().err
    assert main(["export", str(path)]) == EXIT_USAGE  # -o is required
    assert "-o" in capsys.readouterr().err
