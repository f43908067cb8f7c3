"""The main job: the paper's two experiments on the simulator, end to end.

1. jackal_maze (§IV-A): simulate the human-like demonstration, tune the DWA (CHAMP →
   CMA-ES per context → classifier), evaluate DEFAULT / no context / APPLD (online
   switching in the C++ adaptive planner) / the demonstrator in closed loop per region
   and over the whole course, print Tables II and III, write figures and the model.
   `maze_planner="dwb"` runs the same with Nav2's DWB in place of the DWA.
2. bwi_hallway (§IV-B): the same with the e-band planner; print DEFAULT / EXPERT /
   APPLD (Table IV).

Everything lands in one output folder (tables as text/JSON/CSV, figures as PNG, models
as JSON, demonstrations as .npz).
"""

from __future__ import annotations

import dataclasses
import json
import os
import time

from appld.paper.evaluate import evaluate
from appld.paper.report import loss_table, parameter_table, preset_rows, validation_summary
from appld.sim import human, make_world
from appld.tune import tune


def _say(out, text=""):
    print(text, flush=True)
    out.write(text + "\n")


def run_experiment(
    output_dir: str = "appld-output",
    *,
    trials: int = 10,
    max_evals: int = 200,
    seed: int = 0,
    workers: int | None = None,
    figures: bool = True,
    validate=True,
    maze_planner: str = "dwa",
) -> dict:
    """Runs both experiments; returns a summary dict (also written as summary.json).
    `maze_planner` is the planner the maze experiment tunes: "dwa" (the paper's) or "dwb"
    (Nav2's DWB, the variant for ROS 2 users).
    `validate` goes to `appld.tune`; with validation the maze's Table III also drives the
    model as the search left it ("APPLD (not validated)"), so the table shows what the
    closed-loop check changed."""
    if maze_planner not in ("dwa", "dwb"):
        raise ValueError(f"maze_planner must be 'dwa' or 'dwb', got {maze_planner!r}")
    os.makedirs(output_dir, exist_ok=True)
    started = time.perf_counter()
    summary = {}
    with open(os.path.join(output_dir, "tables.txt"), "w") as out:
        # --- Jackal maze, DWA (or DWB) ----------------------------------------------
        spec, demo, model, model_path = _demonstrate_and_tune(
            out, output_dir, "jackal_maze", maze_planner, seed, workers, max_evals, "== ", validate
        )
        _say(
            out,
            f"{len(model.contexts)} contexts; {sum(model.report['evaluations'])} evaluations in "
            f"{model.report['wall_time']:.1f} s",
        )
        _say(out, "\nTable II — parameters")
        _say(out, parameter_table(model))
        _say(out, "\nBC loss per context (replayed on the demonstration)")
        _say(out, loss_table(model))
        clf = model.report.get("classifier") or {}
        if clf:
            _say(
                out,
                f"context classifier: training accuracy {clf['train_accuracy']:.3f}, "
                f"held-out (time-blocked) {clf['heldout_accuracy']:.3f}",
            )
        if model.report.get("validation"):
            _say(out, "\nClosed-loop validation")
            _say(out, validation_summary(model))
        ev = evaluate(
            spec,
            ["DEFAULT", "NO CONTEXT", "APPLD"],
            model=model,
            model_path=model_path,
            demo=demo,
            trials=trials,
            seed=seed,
            workers=workers,
        )
        unvalidated = _search_model(model)
        if unvalidated is not None:
            path = os.path.join(output_dir, "jackal_maze_model_not_validated.json")
            unvalidated.save(path)
            extra = evaluate(
                spec,
                ["APPLD"],
                model=unvalidated,
                model_path=path,
                demo=demo,
                trials=trials,
                seed=seed,
                workers=workers,
            )
            ev = _merge(ev, extra, "APPLD (not validated)")
        ev.write(output_dir, "jackal_maze_table3")
        _say(out, f"\nTable III — closed loop, {trials} trials per cell")
        _say(out, ev.table())
        summary["jackal_maze"] = {
            "model": model_path,
            "evaluation": ev.to_dict(),
            "losses": model.report["whole_demo_loss"],
        }
        if figures:
            summary["jackal_maze"]["figures"] = _figures(
                output_dir, "jackal_maze", spec, demo, model, model_path, seed
            )

        # --- BWI hallway, e-band -----------------------------------------------------
        hall, hdemo, hmodel, hpath = _demonstrate_and_tune(
            out, output_dir, "bwi_hallway", "eband", seed, workers, max_evals, "\n== ", validate
        )
        rows, columns = preset_rows(hmodel, hdemo)
        _say(out, f"{len(hmodel.contexts)} context(s) found by CHAMP")
        _say(out, "\nTable IV — parameters")
        _say(out, parameter_table(hmodel, rows))
        _say(out, "\nBC loss")
        _say(out, loss_table(hmodel, columns))
        if hmodel.report.get("validation"):
            _say(out, "\nClosed-loop validation")
            _say(out, validation_summary(hmodel))
        summary["bwi_hallway"] = {
            "model": hpath,
            "contexts": len(hmodel.contexts),
            "losses": {
                "DEFAULT": hmodel.contexts[0].default_loss,
                **{label: whole for label, _, whole in columns},
                "APPLD": hmodel.contexts[0].loss,
            },
        }
        if figures:
            summary["bwi_hallway"]["figures"] = _figures(
                output_dir, "bwi_hallway", hall, hdemo, hmodel, hpath, seed, runs=False
            )
        summary["wall_time"] = time.perf_counter() - started
        _say(
            out,
            f"\nmain job finished in {summary['wall_time']:.0f} s; outputs in {os.path.abspath(output_dir)}",
        )
    with open(os.path.join(output_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    return summary


def _search_model(model):
    """`model` with each context's θ as the search left it, before validation (None when
    the model was not validated)."""
    v = model.report.get("validation")
    if not v:
        return None
    contexts = [
        dataclasses.replace(c, params=ctx["search_params"], loss=ctx["best_loss"])
        for c, ctx in zip(model.contexts, v["contexts"])
    ]
    return dataclasses.replace(model, contexts=contexts, report={**model.report, "validation": None})


def _merge(ev, extra, label):
    """`ev` with `extra`'s cells of the APPLD policy, relabelled `label`, after each
    region's own cells."""
    cells = []
    for region in dict.fromkeys(c.region for c in ev.cells):
        cells += [c for c in ev.cells if c.region == region]
        cells += [
            dataclasses.replace(c, policy=label)
            for c in extra.cells
            if c.region == region and c.policy == "APPLD"
        ]
    return dataclasses.replace(ev, cells=cells)


def _demonstrate_and_tune(out, output_dir, world, planner, seed, workers, max_evals, lead, validate):
    """The human demonstration in `world` (saved as <world>_demo.npz) and the model tuned on
    it (saved as <world>_model.json)."""
    spec = make_world(world, seed)
    demo = human(spec, seed=seed)
    demo.save(os.path.join(output_dir, f"{world}_demo.npz"))
    label = {"dwa": "DWA", "eband": "e-band", "dwb": "DWB"}[planner]
    _say(out, f"{lead}{world}: human demonstration of {demo.duration:.1f} s; tuning {label} ==")
    model = tune(demo, planner, seed=seed, workers=workers, max_evals=max_evals, validate=validate)
    model_path = os.path.join(output_dir, f"{world}_model.json")
    model.save(model_path)
    return spec, demo, model, model_path


def _figures(output_dir, name, spec, demo, model, model_path, seed, runs=True):
    from appld.paper.plots import plot_convergence, plot_profiles, plot_top_view

    paths = [
        plot_profiles(
            demo,
            model,
            os.path.join(output_dir, f"{name}_profiles.png"),
            title=f"{name}: demonstration, DEFAULT, no context and APPLD",
        ),
        plot_convergence(model, os.path.join(output_dir, f"{name}_convergence.png")),
    ]
    closed = None
    if runs:
        from appld.native.deploy import run_model
        from appld.native.planning import LocalPlanner
        from appld.native.simulator import RunConfig, Simulator

        config = RunConfig(time_limit=180.0, seed=seed)
        closed = {
            "DEFAULT": Simulator(spec).run(
                LocalPlanner(None, kind=model.planner), spec.start, spec.goal, config
            ),
            "NO CONTEXT": Simulator(spec).run(
                LocalPlanner(model.no_context["params"], kind=model.planner), spec.start, spec.goal, config
            ),
            "APPLD": run_model(Simulator(spec), model_path, spec.start, spec.goal, config),
        }
    paths.append(
        plot_top_view(
            spec,
            os.path.join(output_dir, f"{name}_top_view.png"),
            demo=demo,
            runs=closed,
            model=model,
            title=f"{name}: demonstration and closed-loop paths",
        )
    )
    return paths
