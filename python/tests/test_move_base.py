"""move_base around the planner in the closed loop: run reasons, per-cycle planner reasons
and the default recovery sequence, as Python sees them through the C ABI."""

import numpy as np
import pytest

from appld.native.planning import LocalPlanner, World
from appld.native.simulator import RunConfig, Simulator


def _room(enclose_goal: bool) -> World:
    occ = np.zeros((80, 80), dtype=np.uint8)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = 100
    if enclose_goal:  # a closed box around (3.0, 2.0): no plan can reach it
        occ[30:50, 50:70] = 100
        occ[33:47, 53:67] = 0
    return World(occ, 0.05, (0.0, 0.0))


def test_unreachable_goal_runs_the_default_recoveries_then_aborts():
    sim = Simulator(_room(True), "jackal")
    config = RunConfig(time_limit=60.0, stuck_window=0.0)
    r = sim.run(LocalPlanner(kind="dwa"), (1.0, 2.0, 0.0), (3.0, 2.0, 0.0), config)
    assert r.outcome == "aborted"
    assert "no valid plan" in r.reason
    # move_base's default list, each triggered by the failed planning (planner_patience 5 s)
    assert [name for _, name, _ in r.recoveries] == [
        "conservative_reset",
        "rotate_recovery",
        "aggressive_reset",
        "rotate_recovery",
    ]
    assert {trigger for _, _, trigger in r.recoveries} == {"planning"}
    assert r.recoveries[0][0] > config.planner_patience
    reasons = r.cycle_reasons
    assert len(reasons) == len(r.cycles)
    assert "move_base: no global plan" in reasons and "rotate_recovery" in reasons
    # the rotations really turned the robot: a full turn each, so it ends near its start yaw
    assert np.abs(r.odom[:, 5]).max() > 0.3


def test_reachable_goal_needs_no_recovery():
    sim = Simulator(_room(False), "jackal")
    r = sim.run(LocalPlanner(kind="dwa"), (1.0, 2.0, 0.0), (3.0, 2.0, 0.0), RunConfig(time_limit=30.0))
    assert r.outcome == "success" and r.reason == "within goal_tolerance of the goal"
    assert r.recoveries == ()
    assert "" in r.cycle_reasons


def test_bad_move_base_settings_are_invalid():
    sim = Simulator(_room(False), "jackal")
    with pytest.raises(Exception, match="patience"):
        sim.run(
            LocalPlanner(kind="dwa"), (1.0, 2.0, 0.0), (3.0, 2.0, 0.0), RunConfig(controller_patience=-1.0)
        )


def test_run_config_defaults_are_the_c_librarys():
    c = RunConfig()
    assert c.global_map == "known" and c.replan_every_scan is False and c.recovery_behavior_enabled is True
    assert c.controller_patience == 15.0 and c.oscillation_timeout == 0.0
    sim = Simulator(_room(False), "jackal")
    r = sim.run(LocalPlanner(kind="dwa"), (1.0, 2.0, 0.0), (3.0, 2.0, 0.0), RunConfig(global_map="sensed"))
    assert r.outcome == "success"
    with pytest.raises(ValueError, match="global_map"):
        RunConfig(global_map="maybe")._c()
