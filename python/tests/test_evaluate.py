import json
from pathlib import Path

import pytest

from appld.paper.evaluate import evaluate
from appld.sim import human, make_world

pytestmark = pytest.mark.slow  # whole tunes and closed-loop runs


@pytest.fixture(scope="module")
def hallway():
    spec = make_world("bwi_hallway")
    return spec, human(spec, seed=0)


def test_table_rows_and_failure_penalty(hallway, tmp_path):
    spec, demo = hallway
    slow = ("CRAWL", {"max_vel_lin": 0.1})  # 12 m at 0.1 m/s cannot finish in 60 s
    ev = evaluate(spec, ["DEFAULT", slow], demo=demo, trials=2, course=False, workers=2)
    regions = {c.region for c in ev.cells}
    assert regions == {"hallway"} or len(regions) == 1
    policies = [c.policy for c in ev.cells]
    assert policies == ["Demonstration", "DEFAULT", "CRAWL"]
    crawl = ev.cells[2]
    assert crawl.outcomes == ["timeout", "timeout"]
    assert crawl.times == [60.0, 60.0]
    default = ev.cells[1]
    assert default.failures == 0 and all(10.0 < t < 40.0 for t in default.times)
    assert ev.cells[0].times == [pytest.approx(demo.duration, abs=0.2)]
    table = ev.table()
    assert "*60.00±0.00" in table
    assert "2/2" in table and "0/2" in table
    jpath, cpath = ev.write(tmp_path)
    data = json.loads(Path(jpath).read_text())
    assert [c["policy"] for c in data["cells"]] == policies
    assert Path(cpath).read_text().count("\n") == 4  # header + 3 rows


def test_bad_input(hallway):
    spec, _demo = hallway
    with pytest.raises(ValueError, match="trials"):
        evaluate(spec, ["DEFAULT"], trials=0)
    with pytest.raises(ValueError, match="unknown policy"):
        evaluate(spec, ["BEST"], trials=1)
    with pytest.raises(ValueError, match="needs a model"):
        evaluate(spec, ["APPLD"], trials=1)
