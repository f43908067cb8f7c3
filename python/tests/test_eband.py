import math

import numpy as np
import pytest

import appld

# Free space at costmap_weight 10: every bubble gets the cap ln(252) / 10.
E_FREE = math.log(252.0) / 10.0
GRID = np.zeros((100, 100), dtype=np.uint8)  # 5 m x 5 m at 0.05 m, centred on the origin
ORIGIN = (-2.5, -2.5)
PATH = np.array([[0.0, 0.0, 0.0], [1.5, 0.0, 0.5]])  # x, y, yaw


def test_eband_planner_is_exported_with_the_cpp_spec():
    planner = appld.EbandPlanner()
    assert planner.kind == "eband"
    assert list(planner.params) == [p.name for p in appld.planner_spec("eband")]
    assert planner.band().shape == (0, 4)


def test_plan_costmap_band_and_near_goal_slow_down():
    planner = appld.EbandPlanner()
    v, omega = planner.plan_costmap(GRID, 0.05, ORIGIN, (0.0, 0.0, 0.0), (0.0, 0.0), PATH)
    assert planner.last_result["valid"], planner.last_result["reason"]
    # setPlan fills the 1.5 m gap with one midpoint, heading halfway; the robot's bubble
    # replaces the first; no force acts in free space. v = 2 * 0.7 * e * max_vel_lin.
    np.testing.assert_allclose(
        planner.band(),
        [[0.0, 0.0, 0.0, E_FREE], [0.75, 0.0, 0.25, E_FREE], [1.5, 0.0, 0.5, E_FREE]],
        atol=1e-12,
    )
    assert v == pytest.approx(1.4 * E_FREE * 0.75, abs=1e-12) and omega == pytest.approx(0.0, abs=1e-12)
    # Next cycle, same plan: the band persists, the robot 0.5 m from its end, inside the
    # 0.75 m slow-down radius: max_vel_lin 0.75 is halved.
    v, _ = planner.plan_costmap(GRID, 0.05, ORIGIN, (1.0, 0.0, 0.0), (0.0, 0.0), PATH)
    np.testing.assert_allclose(planner.band(), [[1.0, 0.0, 0.0, E_FREE], [1.5, 0.0, 0.5, E_FREE]], atol=1e-12)
    assert v == pytest.approx(1.4 * E_FREE * 0.375, abs=1e-12)
    # Below 0.3 the slowed speed is 0.15.
    slow = appld.EbandPlanner({"max_vel_lin": 0.25})
    v, _ = slow.plan_costmap(GRID, 0.05, ORIGIN, (1.0, 0.0, 0.0), (0.0, 0.0), PATH)
    assert v == pytest.approx(1.4 * E_FREE * 0.15, abs=1e-12)

    planner.reset()
    assert planner.band().shape == (0, 4)
    # After a reset the first cycle is reproduced exactly.
    again = planner.plan_costmap(GRID, 0.05, ORIGIN, (0.0, 0.0, 0.0), (0.0, 0.0), PATH)
    assert again == appld.EbandPlanner().plan_costmap(GRID, 0.05, ORIGIN, (0.0, 0.0, 0.0), (0.0, 0.0), PATH)


def test_plan_from_scan():
    world = appld.World(np.zeros((200, 200), dtype=np.uint8), 0.05, (-5.0, -5.0))
    planner = appld.EbandPlanner()
    v, _ = planner.plan(world.scan((0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), (0.0, 0.0), (3.0, 0.0, 0.0))
    assert planner.last_result["valid"] and v > 0.0
    band = planner.band()
    assert band.shape[1] == 4 and len(band) >= 2
    assert band[0, :3].tolist() == [0.0, 0.0, 0.0]
    assert np.all(band[:, 3] > 0.0)


def test_bad_input_names_the_problem():
    planner = appld.EbandPlanner()
    with pytest.raises(ValueError, match="max_vel_lin"):
        appld.EbandPlanner({"max_vel_lin": 5.0})
    with pytest.raises(ValueError, match="unknown eband parameter 'max_vel_x'"):
        appld.EbandPlanner({"max_vel_x": 0.5})
    with pytest.raises(ValueError, match="path"):
        planner.plan_costmap(GRID, 0.05, ORIGIN, (0, 0, 0), (0, 0), np.zeros((2, 5)))
    with pytest.raises(ValueError, match="pose"):
        planner.plan_costmap(GRID, 0.05, ORIGIN, (math.nan, 0, 0), (0, 0), PATH)
    with pytest.raises(ValueError, match="velocity"):
        planner.plan_costmap(GRID, 0.05, ORIGIN, (0, 0, 0), (0,), PATH)
    with pytest.raises(ValueError, match="plan point 1 is not finite"):
        planner.plan_costmap(GRID, 0.05, ORIGIN, (0, 0, 0), (0, 0), [[0.0, 0.0, 0.0], [1.0, 0.0, math.inf]])
    # A planner that failed a cycle is still usable.
    planner.plan_costmap(GRID, 0.05, ORIGIN, (0.0, 0.0, 0.0), (0.0, 0.0), PATH)
    assert planner.last_result["valid"]
