import dataclasses
from pathlib import Path

import numpy as np
import pytest
from conftest import CURVE_THETA

import appld
from appld.native.simulator import RunConfig, Simulator
from appld.paper import plots
from appld.sim import make_world

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def setup():
    """A 10 s closed-loop DWA demo in the maze's curve and a small two-context model."""
    spec = make_world("jackal_maze", 0)
    curve = spec.regions[0]
    run = Simulator(spec).run(
        appld.DwaPlanner(CURVE_THETA), curve.start, curve.goal, RunConfig(time_limit=10.0)
    )
    demo = run.to_demonstration()
    t0, t1 = demo.scan_times[0], demo.cmd_times[-1] + 0.01
    mid = 0.5 * (t0 + t1)
    model = appld.tune(
        demo,
        "dwa",
        max_evals=4,
        no_context_evals=2,
        segmenter=lambda d: [(t0, mid), (mid, t1)],
        merge_threshold=None,
        validate=False,
    )
    return spec, run, demo, model


def check_png(path, min_kb=20):
    data = Path(path).read_bytes()
    assert data[:8] == PNG
    assert len(data) > min_kb * 1024, len(data)


def test_profiles_figure(setup, tmp_path):
    _spec, _run, demo, model = setup
    out = plots.plot_profiles(demo, model, tmp_path / "new" / "dir" / "profiles.png", title="test")
    assert out == str(tmp_path / "new" / "dir" / "profiles.png")
    check_png(out)


def test_profiles_data_is_what_the_bc_loss_compares(setup):
    _spec, _run, demo, model = setup
    data = plots.profiles(demo, model)
    assert set(data) == {"DEFAULT", "NO CONTEXT", "APPLD"}
    for matched, loss in data.values():
        assert matched.shape[1] == 5 and len(matched) > 0
        assert np.all(np.diff(matched[:, 0]) >= 0)
        assert np.isfinite(loss)
    # the stitched APPLD replay matches the model's per-context losses
    counts = [
        np.count_nonzero((demo.cmd_times >= a) & (demo.cmd_times < b))
        for c in model.contexts
        for a, b in c.segments
    ]
    expected = np.average([c.loss for c in model.contexts], weights=counts)
    assert data["APPLD"][1] == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert data["DEFAULT"][1] == pytest.approx(appld.bc_loss(demo, "dwa", model.default_params), rel=1e-9)
    assert len(data["APPLD"][0]) == sum(counts)


def test_top_view_with_runs_coloured_by_context(setup, tmp_path):
    spec, run, demo, model = setup
    cycles = np.array(run.cycles, copy=True)
    half = len(cycles) // 2
    cycles[:, 4] = np.where(np.arange(len(cycles)) < half, 0, 1)
    with_contexts = dataclasses.replace(run, cycles=cycles)
    failed = dataclasses.replace(run, outcome="collision")
    labels = plots.run_contexts(with_contexts)
    assert labels.shape == (len(run.odom),) and set(np.unique(labels)) == {0, 1}
    switch = cycles[half, 0]
    assert np.all(labels[run.odom[:, 0] >= switch] == 1)
    assert np.all(labels[run.odom[:, 0] < switch] == 0)
    assert plots.run_contexts(run) is None  # a plain planner run carries no contexts (-1)
    out = plots.plot_top_view(
        spec,
        tmp_path / "top.png",
        demo=demo,
        model=model,
        runs={"APPLD": with_contexts, "DEFAULT": [run, failed]},
    )
    check_png(out)
    check_png(plots.plot_top_view(spec, tmp_path / "bare.png"))
    with pytest.raises(ValueError, match="runs"):
        plots.plot_top_view(spec, tmp_path / "bad.png", runs=[run])
    with pytest.raises(ValueError, match="RunResult"):
        plots.plot_top_view(spec, tmp_path / "bad.png", runs={"x": demo})


def test_loss_bars(setup, tmp_path):
    _spec, _run, _demo, model = setup
    check_png(plots.plot_loss_bars(model, tmp_path / "a" / "bars.png"), min_kb=10)


def test_convergence(setup, tmp_path):
    _spec, _run, _demo, model = setup
    curves = model.report["convergence"]
    assert len(curves) == len(model.contexts) + 1  # the contexts, then no context
    check_png(plots.plot_convergence(model, tmp_path / "convergence.png"), min_kb=10)
    bare = dataclasses.replace(model, report={})
    with pytest.raises(ValueError, match="no convergence record"):
        plots.plot_convergence(bare, tmp_path / "none.png")
    assert not (tmp_path / "none.png").exists()


def test_demo_outside_the_models_segments_is_an_error(setup, tmp_path):
    _spec, _run, demo, model = setup
    shifted = dataclasses.replace(
        model,
        contexts=[
            dataclasses.replace(c, segments=[(a + 1000.0, b + 1000.0) for a, b in c.segments])
            for c in model.contexts
        ],
    )
    with pytest.raises(ValueError, match="was the model tuned on this demonstration"):
        plots.plot_profiles(demo, shifted, tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()


def test_figures_are_closed_in_loops(setup, tmp_path):
    import gc

    import matplotlib.figure

    spec, _run, demo, model = setup
    gc.collect()
    before = sum(isinstance(o, matplotlib.figure.Figure) for o in gc.get_objects())
    for k in range(3):
        plots.plot_loss_bars(model, tmp_path / f"{k}.png")
        plots.plot_top_view(spec, tmp_path / f"t{k}.png", demo=demo)
    gc.collect()
    after = sum(isinstance(o, matplotlib.figure.Figure) for o in gc.get_objects())
    assert after <= before


def test_profiles_on_an_absolute_clock(setup, tmp_path):
    """Bag demonstrations carry ROS time; the figure still renders (times shifted)."""
    _spec, run, _demo, model = setup
    shift = 1.7e9
    moved = dataclasses.replace(
        run,
        odom=run.odom + np.eye(6)[0] * shift,
        commands=run.commands + np.eye(3)[0] * shift,
        scan_times=run.scan_times + shift,
        cycles=run.cycles + np.array([shift, shift, 0, 0, 0, 0]),
    )
    demo2 = moved.to_demonstration()
    model2 = dataclasses.replace(
        model,
        contexts=[
            dataclasses.replace(c, segments=[(a + shift, b + shift) for a, b in c.segments])
            for c in model.contexts
        ],
    )
    check_png(plots.plot_profiles(demo2, model2, tmp_path / "abs.png"))
