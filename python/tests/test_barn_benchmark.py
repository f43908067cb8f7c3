"""The BARN benchmark command: world selection, run.py's judging and score, the files."""

import json
import os
import types

import numpy as np
import pytest

from appld.cli import EXIT_OK, main
from appld.paper import barn

BARN_PATH = "/work/shared/data/barn/barn.npz"


def _run(outcome, end, odom_xy_times):
    """A stand-in RunResult: odometry rows (t, x, y) moving as given."""
    odom = np.zeros((len(odom_xy_times), 6))
    odom[:, :3] = odom_xy_times
    return types.SimpleNamespace(outcome=outcome, time=end, odom=odom)


def test_worlds():
    assert barn.parse_worlds("test") == list(range(0, 300, 6)) and len(barn.parse_worlds("test")) == 50
    assert barn.parse_worlds("all") == list(range(300))
    assert barn.parse_worlds("0,6,12") == [0, 6, 12]
    for bad in ("300", "x", "", "-1"):
        with pytest.raises(ValueError):
            barn.parse_worlds(bad)


def test_score_is_the_challenges():
    # L = 12 m: T_opt 6 s; a 20 s run scores 6 / 20; faster than 2 T_opt is clipped to 12 s,
    # slower than 8 T_opt to 48 s; failures score 0
    assert barn.barn_score(True, 20.0, 12.0) == pytest.approx(0.3)
    assert barn.barn_score(True, 5.0, 12.0) == pytest.approx(0.5)
    assert barn.barn_score(True, 90.0, 12.0) == pytest.approx(0.125)
    assert barn.barn_score(False, 20.0, 12.0) == 0.0


def test_judge_starts_the_clock_at_the_first_tenth_of_a_metre():
    # standing 3 s, then 0.1 m/s along y: the clock starts at t = 4 s
    rows = [(t, 0.0, max(0.0, 0.1 * (t - 3.0))) for t in np.arange(0.0, 30.0, 0.5)]
    status, t, score = barn.judge(_run("success", 24.0, rows), 12.0)
    assert status == "success" and t == pytest.approx(20.0) and score == pytest.approx(0.3)
    assert barn.judge(_run("collision", 10.0, rows), 12.0)[:2] == ("collision", pytest.approx(6.0))
    # over 100 s on the challenge's clock: a timeout even if the goal came later
    assert barn.judge(_run("success", 104.5, rows), 12.0)[0] == "timeout"
    # move_base gave up, or the loop's own limit ended it: the robot stands until 100 s
    assert barn.judge(_run("aborted", 30.0, rows), 12.0) == ("timeout", 100.0, 0.0)
    # never moved 0.1 m
    still = [(t, 0.0, 0.0) for t in np.arange(0.0, 110.0, 0.5)]
    assert barn.judge(_run("timeout", 110.0, still), 12.0) == ("timeout", 100.0, 0.0)


def test_summary_groups_and_table():
    runs = [
        barn.BarnRun(0, 0, "success", 20.0, 0.3, "", 0),
        barn.BarnRun(6, 0, "timeout", 100.0, 0.0, "", 0),
        barn.BarnRun(102, 0, "collision", 5.0, 0.0, "", 0),
        barn.BarnRun(204, 0, "success", 30.0, 0.2, "", 1),
    ]
    s = barn.summarize(runs, planner="dwa")
    assert s["runs"] == 4 and s["success_rate"] == 0.5 and s["collision_rate"] == 0.25
    assert s["timeout_rate"] == 0.25 and s["mean_success_time"] == 25.0 and s["score"] == pytest.approx(0.125)
    assert s["groups"]["0-96"]["runs"] == 2 and s["groups"]["0-96"]["success_rate"] == 0.5
    assert s["groups"]["102-198"]["collision_rate"] == 1.0 and s["planner"] == "dwa"
    assert "204-294" in barn.table(s)


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists(BARN_PATH), reason="BARN data not available")
def test_benchmark_command_writes_summary_and_worlds(tmp_path, capsys):
    out = tmp_path / "barn"
    argv = ["benchmark", "barn", "--barn-path", BARN_PATH, "--worlds", "204", "--trials", "2", "-o", str(out)]
    assert main([*argv, "--workers", "2"]) == EXIT_OK
    assert "204-294" in capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    for key in ("runs", "success_rate", "collision_rate", "timeout_rate", "mean_success_time", "score"):
        assert key in summary
    assert summary["runs"] == 2
    rows = (out / "worlds.csv").read_text().splitlines()
    assert rows[0].startswith("world,seed,status") and len(rows) == 3
    # deterministic on any number of workers
    assert main([*argv[:-1], str(tmp_path / "one"), "--workers", "1"]) == EXIT_OK
    assert (tmp_path / "one" / "worlds.csv").read_text() == (out / "worlds.csv").read_text()


def test_benchmark_bad_input(tmp_path):
    assert main(["benchmark", "barn", "--barn-path", str(tmp_path / "none.npz"), "-o", str(tmp_path)]) == 2
    assert main(["benchmark", "barn", "--barn-path", BARN_PATH, "--worlds", "301", "-o", str(tmp_path)]) == 2
