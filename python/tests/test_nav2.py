"""`appld export --format nav2`: DWB models as ROS 2 parameter files for Nav2's
controller_server and local costmap, with exactly Nav2's key layout, round-tripping to
the same θ, plus the index and the run-time switching logic."""

import pytest
import yaml

import appld
from appld.cli import EXIT_OK, EXIT_USAGE, main
from appld.io.nav2 import export_nav2, load_index, nav2_params, params_from_nav2, switch_actions
from appld.learn.features import FeatureSpec
from appld.model import Context, Model

SCAN = {"beams": 720, "angle_min": -2.356, "angle_increment": 0.00655, "range_min": 0.1, "range_max": 30.0}
FOLLOW_PATH_KEYS = [
    "plugin",
    "max_vel_x",
    "max_speed_xy",
    "max_vel_theta",
    "vx_samples",
    "vtheta_samples",
    "sim_time",
    "BaseObstacle.scale",
    "PathAlign.scale",
    "PathDist.scale",
    "GoalAlign.scale",
    "GoalDist.scale",
]


def defaults(kind="dwb"):
    return {p.name: (int(p.default) if p.integer else p.default) for p in appld.planner_spec(kind)}


def dwb_model(kind="dwb"):
    """A model built directly, with awkward values (long reprs, bounds, ints)."""
    base = defaults(kind)
    if kind == "dwb":
        thetas = [
            dict(base, max_vel_x=1.2345678901234567, vx_samples=11, sim_time=0.1 + 0.2 + 2.0),
            dict(base, **{"PathDist.scale": 0.0, "BaseObstacle.scale": 0.001, "inflation_radius": 0.41}),
        ]
    else:
        thetas = [dict(base), dict(base)]
    contexts = [
        Context(n, th, [(4.0 * k, 4.0 * k + 4.0)], 0.1 * k, 0.5, 0.3)
        for k, (n, th) in enumerate(zip(("open", "narrow gap"), thetas))
    ]
    return Model(
        kind,
        [p.name for p in appld.planner_spec(kind)],
        base,
        {"params": dict(base, max_vel_theta=2.5), "loss": 0.25},
        contexts,
        None,
        FeatureSpec(),
        7,
        dict(SCAN),
    )


def load(path):
    return yaml.safe_load(path.read_text())


def test_files_have_nav2s_layout_and_round_trip(tmp_path):
    model = dwb_model()
    index = export_nav2(model, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["index.yaml", "default.yaml", "no_context.yaml", "open.yaml", "narrow_gap.yaml", "controllers.yaml"]
    )
    for entry, theta in [
        (index["default"], model.default_params),
        (index["no_context"], model.no_context["params"]),
        *zip(index["contexts"], [c.params for c in model.contexts]),
    ]:
        data = load(tmp_path / entry["file"])
        assert list(data) == ["controller_server", "local_costmap"]
        assert list(data["controller_server"]) == ["ros__parameters"]
        assert list(data["controller_server"]["ros__parameters"]) == ["FollowPath"]
        follow = data["controller_server"]["ros__parameters"]["FollowPath"]
        assert list(follow) == FOLLOW_PATH_KEYS
        assert follow["plugin"] == "dwb_core::DWBLocalPlanner"
        assert follow["max_speed_xy"] == follow["max_vel_x"] == theta["max_vel_x"]
        assert isinstance(follow["vx_samples"], int)
        assert data["local_costmap"] == {
            "local_costmap": {
                "ros__parameters": {"inflation_layer": {"inflation_radius": theta["inflation_radius"]}}
            }
        }
        assert params_from_nav2(data) == theta  # exact: YAML keeps every double
    assert index["contexts"][0]["controller_id"] == "FollowPath_open"


def test_controllers_file_lists_every_context_as_a_plugin(tmp_path):
    model = dwb_model()
    export_nav2(model, tmp_path)
    data = load(tmp_path / "controllers.yaml")["controller_server"]["ros__parameters"]
    names = ["FollowPath_default", "FollowPath_no_context", "FollowPath_open", "FollowPath_narrow_gap"]
    assert data["controller_plugins"] == names
    assert list(data) == ["controller_plugins", *names]
    tree = {"controller_server": {"ros__parameters": {"FollowPath": data["FollowPath_open"]}}}
    tree["local_costmap"] = nav2_params(model.contexts[0].params)["local_costmap"]
    assert params_from_nav2(tree) == model.contexts[0].params


def test_index_and_switching(tmp_path):
    model = dwb_model()
    export_nav2(model, tmp_path)
    index = load_index(tmp_path)
    assert index["dynamic"] == {
        "controller_server": ["FollowPath.max_vel_x", "FollowPath.max_speed_xy", "FollowPath.max_vel_theta"],
        "local_costmap": ["inflation_layer.inflation_radius"],
    }
    assert "FollowPath.vx_samples" in index["static"] and "FollowPath.PathDist.scale" in index["static"]
    assert [c["name"] for c in index["contexts"]] == ["open", "narrow gap"]
    # From "open" to "narrow gap": max_vel_x falls back to 0.26, the radius changes.
    step = switch_actions(index, "open", "narrow gap")
    assert step == {
        "controller_id": "FollowPath_narrow_gap",
        "controller_server": {"FollowPath.max_vel_x": 0.26, "FollowPath.max_speed_xy": 0.26},
        "local_costmap": {"inflation_layer.inflation_radius": 0.41},
    }
    first = switch_actions(index, None, "default")
    assert first["controller_server"] == {
        "FollowPath.max_vel_x": 0.26,
        "FollowPath.max_speed_xy": 0.26,
        "FollowPath.max_vel_theta": 1.0,
    }
    with pytest.raises(ValueError, match="unknown context 'wide'"):
        switch_actions(index, None, "wide")


def test_bad_input_is_named(tmp_path):
    with pytest.raises(ValueError, match="for DWB models"):
        export_nav2(dwb_model("dwa"), tmp_path / "dwa")
    with pytest.raises(ValueError, match="exactly"):
        nav2_params({"max_vel_x": 0.3})
    with pytest.raises(ValueError, match="max_vel_x"):
        nav2_params(dict(defaults(), max_vel_x=9.0))
    tree = nav2_params(defaults())
    tree["controller_server"]["ros__parameters"]["FollowPath"]["plugin"] = (
        "nav2_mppi_controller::MPPIController"
    )
    with pytest.raises(ValueError, match="plugin"):
        params_from_nav2(tree)
    tree = nav2_params(defaults())
    tree["controller_server"]["ros__parameters"]["FollowPath"]["max_speed_xy"] = 0.5
    with pytest.raises(ValueError, match="max_speed_xy"):
        params_from_nav2(tree)
    with pytest.raises(ValueError, match="missing"):
        params_from_nav2({"controller_server": {}})
    (tmp_path / "foreign").mkdir()
    (tmp_path / "foreign" / "open.yaml").write_text("mine: 1\n")
    with pytest.raises(ValueError, match="not written by appld"):
        export_nav2(dwb_model(), tmp_path / "foreign")


def test_cli_export_nav2(tmp_path, capsys):
    path = tmp_path / "dwb.json"
    model = dwb_model()
    model.contexts = model.contexts[:1]  # one context needs no classifier
    model.save(path)
    out = tmp_path / "nav2"
    assert main(["export", str(path), "--format", "nav2", "-o", str(out)]) == EXIT_OK
    text = capsys.readouterr().out
    assert "controllers.yaml" in text and "--params-file" in text
    assert load_index(out)["model"]["path"] == str(path.resolve())
    # A DWB model has no ROS 1 mapping, and a DWA model no Nav2 one: both named.
    assert main(["export", str(path), "--format", "rosparam", "-o", str(tmp_path / "ros1")]) == EXIT_USAGE
    assert "dwb" in capsys.readouterr().err
    dwa_path = tmp_path / "dwa.json"
    model = dwb_model("dwa")
    model.contexts = model.contexts[:1]
    model.save(dwa_path)
    assert main(["export", str(dwa_path), "--format", "nav2", "-o", str(tmp_path / "x")]) == EXIT_USAGE
    assert "for DWB models" in capsys.readouterr().err
