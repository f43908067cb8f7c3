"""Nav2's DWB as the "dwb" planner kind, through the C ABI: its parameter space, a cycle in
open space, and replay (BC loss)."""

import math

import numpy as np
import pytest

import appld
from appld.learn.replay import bc_loss


def test_dwb_is_a_kind_with_nav2_names_and_defaults():
    assert "dwb" in appld.planner_kinds()
    spec = appld.planner_spec("dwb")
    assert [p.name for p in spec] == [
        "max_vel_x",
        "max_vel_theta",
        "vx_samples",
        "vtheta_samples",
        "sim_time",
        "BaseObstacle.scale",
        "PathAlign.scale",
        "PathDist.scale",
        "GoalAlign.scale",
        "GoalDist.scale",
        "inflation_radius",
    ]
    assert [p.default for p in spec] == [0.26, 1.0, 20, 20, 1.7, 0.02, 32.0, 32.0, 24.0, 24.0, 0.70]
    assert spec[2].integer and not spec[4].integer
    with pytest.raises(ValueError, match=r"BaseObstacle\.scale"):
        appld.LocalPlanner({"BaseObstacle.scale": 0.0}, kind="dwb")


def test_dwb_open_space_forward():
    world = appld.World(np.zeros((200, 200), dtype=np.uint8), 0.05, (-5.0, -5.0))
    planner = appld.DwbPlanner()
    assert planner.kind == "dwb"
    v, w = planner.plan(world.scan((0, 0, 0)), (0, 0, 0), (0.2, 0.0), (4.0, 0.0, 0.0))
    assert 0.2 < v <= 0.26
    assert abs(w) < 0.1
    # 20 x-samples by 21 theta values (an exact 0 inserted), less standing still.
    assert planner.last_result["work"]["rollouts"] == 20 * 21 - 1


def test_dwb_bc_loss_is_finite_and_depends_on_theta(curve_demo):
    default = bc_loss(curve_demo, "dwb")
    tuned = bc_loss(curve_demo, "dwb", {"max_vel_x": 1.0, "max_vel_theta": 1.57, "PathDist.scale": 10.0})
    assert math.isfinite(default) and math.isfinite(tuned)
    assert default != tuned
