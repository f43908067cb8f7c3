"""Robot profiles: read from a ROS user's own files, carried into the planner, the
simulator, the search bounds, the model file and deployment."""

import json

import numpy as np
import pytest

import appld
from appld.native.planning import LocalPlanner, planner_spec
from appld.native.simulator import RunConfig, Simulator
from appld.robot import RobotProfile, robot_profile

BASE_LOCAL_PLANNER = """
TrajectoryPlannerROS:
  max_vel_x: 0.26
  min_vel_x: 0.05
  max_vel_theta: 1.8
  min_in_place_vel_theta: 0.6
  acc_lim_x: 2.0
  acc_lim_theta: 3.0
  sim_time: 1.5
  vx_samples: 8
  vtheta_samples: 20
  path_distance_bias: 0.6
  goal_distance_bias: 0.8
  occdist_scale: 0.02
  meter_scoring: true
  dwa: true
  holonomic_robot: false
  publish_cost_grid_pc: true
controller_frequency: 10.0
"""

COSTMAP_COMMON = """
robot_radius: 0.17
footprint_padding: 0.02
obstacle_range: 2.5
inflation_layer:
  inflation_radius: 0.25
  cost_scaling_factor: 5.0
"""


@pytest.fixture()
def ros_files(tmp_path):
    a, b = tmp_path / "base_local_planner_params.yaml", tmp_path / "costmap_common_params.yaml"
    a.write_text(BASE_LOCAL_PLANNER)
    b.write_text(COSTMAP_COMMON)
    return [a, b]


@pytest.fixture()
def small(ros_files):
    return RobotProfile.from_ros_params(ros_files, name="small")


def test_ros_files_become_a_profile(small):
    d = small.to_dict()
    assert d["name"] == "small"
    assert len(d["footprint"]) == 16  # costmap_2d's polygon of robot_radius
    assert np.hypot(*np.array(d["footprint"]).T).max() == pytest.approx(0.17)
    assert d["footprint_padding"] == 0.02 and d["inflation_radius"] == 0.25
    assert d["cost_scaling_factor"] == 5.0 and d["controller_frequency"] == 10.0
    t = d["TrajectoryPlannerROS"]
    assert t["min_vel_x"] == 0.05 and t["sim_time"] == 1.5 and d["bias_scaling"] == "resolution"
    assert t["escape_vel"] == -0.1  # unset: BaseLocalPlanner.cfg's default
    assert small.limits == {"max_vel_x": 0.26, "max_vel_theta": 1.8, "acc_lim_x": 2.0, "acc_lim_theta": 3.0}
    assert small.ignored == ["TrajectoryPlannerROS.publish_cost_grid_pc"]


def test_the_robots_limits_bound_the_search(small):
    spec = {p.name: p for p in planner_spec("dwa", small)}
    assert spec["max_vel_x"].default == 0.26 and spec["max_vel_x"].upper == 0.26
    assert spec["max_vel_theta"].upper == 1.8
    assert spec["vx_samples"].default == 8
    assert spec["inflation_radius"].default == 0.25
    jackal = {p.name: p for p in planner_spec("dwa")}
    assert jackal["max_vel_x"].upper == 2.0


def test_user_bounds_widen_the_search(ros_files, tmp_path):
    extra = tmp_path / "appld_robot.yaml"
    extra.write_text("bounds:\n  max_vel_x: [0.1, 0.4]\n")
    robot = RobotProfile.from_ros_params([*ros_files, extra])
    assert {p.name: p for p in robot.spec("dwa")}["max_vel_x"].upper == 0.4


def test_footprint_given_as_a_string_and_under_local_costmap(tmp_path):
    f = tmp_path / "local_costmap_params.yaml"
    f.write_text(
        'local_costmap:\n  footprint: "[[0.2, 0.15], [0.2, -0.15], [-0.2, -0.15], [-0.2, 0.15]]"\n'
        "  footprint_padding: 0.05\n"
        "TrajectoryPlannerROS: {dwa: true, holonomic_robot: false}\n"
    )
    robot = RobotProfile.from_ros_params([f])
    assert robot.footprint == [[0.2, 0.15], [0.2, -0.15], [-0.2, -0.15], [-0.2, 0.15]]
    planner = LocalPlanner(kind="dwa", robot=robot)
    assert np.abs(planner.footprint).max(axis=0) == pytest.approx([0.25, 0.2])


def test_nav2_parameter_file(tmp_path):
    f = tmp_path / "nav2_params.yaml"
    f.write_text(
        "controller_server:\n  ros__parameters:\n    FollowPath:\n"
        '      plugin: "dwb_core::DWBLocalPlanner"\n      max_vel_x: 0.3\n      acc_lim_x: 1.5\n'
        "      PathDist.scale: 20.0\n"
        "local_costmap:\n  local_costmap:\n    ros__parameters:\n      robot_radius: 0.22\n"
        "      inflation_layer:\n        inflation_radius: 0.4\n"
    )
    robot = RobotProfile.from_ros_params([f])
    spec = {p.name: p for p in planner_spec("dwb", robot)}
    assert spec["max_vel_x"].default == 0.3 and spec["max_vel_x"].upper == 0.3
    assert spec["PathDist.scale"].default == 20.0 and spec["inflation_radius"].default == 0.4
    assert robot.to_dict()["FollowPath"]["acc_lim_x"] == 1.5
    assert np.hypot(*np.array(robot.footprint).T).max() == pytest.approx(0.22)
    assert robot.ignored == ["FollowPath.plugin"]


def test_trajectory_rollout_defaults_are_refused_for_the_dwa(tmp_path):
    f = tmp_path / "costmap.yaml"
    f.write_text("robot_radius: 0.2\n")
    robot = RobotProfile.from_ros_params([f])
    with pytest.raises(ValueError, match=r"TrajectoryPlannerROS\.dwa is false"):
        planner_spec("dwa", robot)
    assert planner_spec("eband", robot)  # the e-band does not read TrajectoryPlannerROS


@pytest.mark.parametrize(
    "text, message",
    [
        ("robot_radius: -0.2\n", "robot_radius must be positive"),
        ("footprint: [[0, 0], [1, 0]]\n", "footprint"),
        ("TrajectoryPlannerROS: {sim_time: long}\n", "TrajectoryPlannerROS.sim_time must be a number"),
        ("bounds: {max_vel_x: [1.0, 0.5]}\n", "lower < upper"),
        ("- a list\n", "must hold a mapping"),
        ("a: [unclosed\n", "not valid YAML"),
        ("base: {max_speed: 1}\n", "unknown key 'max_speed'"),
    ],
)
def test_bad_profiles_name_the_problem(tmp_path, text, message):
    f = tmp_path / "robot.yaml"
    f.write_text(text)
    with pytest.raises(ValueError, match=message):
        RobotProfile.load(f)


def test_robot_arguments(tmp_path):
    assert robot_profile(None, "eband").name == "bwibot"
    assert robot_profile("jackal", "eband").name == "jackal"
    with pytest.raises(ValueError, match="neither a built-in robot"):
        robot_profile("roomba", "dwa")
    with pytest.raises(ValueError, match="cannot read"):
        RobotProfile.from_ros_params([tmp_path])
    assert RobotProfile(RobotProfile.builtin("bwibot").to_dict()) == RobotProfile.builtin("bwibot")


def test_eband_space_of_the_bwibot_stops_at_its_base():
    spec = {p.name: p for p in planner_spec("eband")}
    assert spec["max_vel_lin"].upper == 1.0 and spec["max_vel_th"].upper == 2.0


@pytest.mark.slow
def test_small_circular_robot_tunes_exports_and_deploys_with_its_own_footprint(small, maze, tmp_path):
    theta = {"max_vel_x": 0.25, "max_vel_theta": 1.5, "vx_samples": 6, "vtheta_samples": 15}
    curve = maze.regions[0]
    sim = Simulator(maze, small)
    assert sim.body_radius == pytest.approx(0.17)
    run = sim.run(
        LocalPlanner(theta, kind="dwa", robot=small), curve.start, curve.goal, RunConfig(time_limit=12.0)
    )
    assert run.outcome in ("success", "timeout")
    demo = run.to_demonstration()

    def halves(d):
        t0, t1 = d.scan_times[0], d.cmd_times[-1] + 0.01
        return [(t0, t0 + (t1 - t0) / 2), (t0 + (t1 - t0) / 2, t1)]

    model = appld.tune(
        demo,
        "dwa",
        robot=small,
        max_evals=6,
        segmenter=halves,
        merge_threshold=None,
        workers=2,
        validate=appld.learn.validate.ValidationConfig(trials=1, candidates=1, course=True),
        progress=False,
    )
    assert model.robot["name"] == "small"
    for c in model.contexts:
        assert c.params["max_vel_x"] <= 0.26  # never tuned past the robot's own limit
    path = tmp_path / "small.json"
    model.save(path)
    loaded = appld.load_model(path)
    assert loaded.robot == model.robot
    planner = loaded.planner_for(0)
    assert np.hypot(*planner.footprint.T).max() == pytest.approx(
        np.hypot(*LocalPlanner(kind="dwa", robot=small).footprint.T).max()
    )
    assert np.hypot(*planner.footprint.T).max() < 0.21  # not the Jackal's 0.41 m

    from appld.native.deploy import DeployedModel, run_model

    deployed = DeployedModel(path)
    assert json.loads(deployed.robot)["footprint"] == model.robot["footprint"]
    drive = run_model(Simulator(maze, small), path, curve.start, curve.goal, RunConfig(time_limit=20.0))
    assert drive.outcome != "collision"

    from appld.cli import main

    assert main(["export", str(path), "-o", str(tmp_path / "export")]) == 0
    exported = list((tmp_path / "export").glob("*.yaml"))
    assert exported


def test_cli_tune_reads_the_robots_ros_files(curve_demo, ros_files, tmp_path, capsys):
    from appld.cli import EXIT_OK, EXIT_USAGE, main

    demo = tmp_path / "curve.npz"
    curve_demo.save(demo)
    out = tmp_path / "m.json"
    argv = ["tune", str(demo), "-o", str(out), "--max-evals", "2", "--no-validate", "--workers", "1"]
    assert main([*argv, "--ros-params", *map(str, ros_files)]) == EXIT_OK
    printed = capsys.readouterr().out
    assert "robot 'base_local_planner_params'" in printed
    assert "not modelled, ignored: TrajectoryPlannerROS.publish_cost_grid_pc" in printed
    model = appld.load_model(out)
    assert model.robot["footprint_padding"] == 0.02
    assert all(c.params["max_vel_x"] <= 0.26 for c in model.contexts)
    assert main([*argv, "--robot", "roomba"]) == EXIT_USAGE
    assert "neither a built-in robot" in capsys.readouterr().err
    assert main([*argv, "--robot", "jackal", "--ros-params", str(ros_files[0])]) == EXIT_USAGE
