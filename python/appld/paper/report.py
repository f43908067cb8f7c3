"""Plain-text tables in the paper's layout, from a tuned model."""

from __future__ import annotations

# The paper's one-letter column names (Table II for DWA, Table IV for e-band).
SHORT_NAMES = {
    "max_vel_x": "v",
    "max_vel_theta": "w",
    "vx_samples": "s",
    "vtheta_samples": "t",
    "occdist_scale": "o",
    "pdist_scale": "p",
    "gdist_scale": "g",
    "inflation_radius": "i",
    "max_vel_lin": "v",
    "max_vel_th": "w",
    "eband_internal_force_gain": "i",
    "eband_external_force_gain": "e",
    "costmap_weight": "c",
}


def _fmt(value) -> str:
    return str(int(value)) if float(value).is_integer() and abs(value) >= 1 else f"{value:.2f}"


def parameter_table(model, extra_rows=()) -> str:
    """The paper's Table II/IV: DEFAULT, (extra rows such as EXPERT), no context, then
    one row per context."""
    names = model.param_names
    header = ["", *[SHORT_NAMES.get(n, n) for n in names]]
    rows = [["DEFAULT", *[_fmt(model.default_params[n]) for n in names]]]
    for label, params in extra_rows:
        rows.append([label, *[_fmt(params[n]) for n in names]])
    rows.append(["NO CONTEXT", *[_fmt(model.no_context["params"][n]) for n in names]])
    for c in model.contexts:
        rows.append([c.name, *[_fmt(c.params[n]) for n in names]])
    legend = ", ".join(f"{SHORT_NAMES.get(n, n)} = {n}" for n in names)
    return _render(header, rows) + f"\n({legend})"


def loss_table(model, extra_columns=()) -> str:
    """BC loss per context (Table III's BC column): DEFAULT, (extra columns given as
    (label, [loss per context], whole-demo loss)), no context and APPLD."""
    header = [
        "context",
        "segments (s)",
        "DEFAULT",
        *[label for label, _, _ in extra_columns],
        "NO CONTEXT",
        "APPLD",
    ]
    rows = []
    for k, c in enumerate(model.contexts):
        spans = ", ".join(f"{a:.1f}-{b:.1f}" for a, b in c.segments)
        rows.append(
            [
                c.name,
                spans,
                f"{c.default_loss:.4f}",
                *[f"{col[k]:.4f}" for _, col, _ in extra_columns],
                f"{c.no_context_loss:.4f}",
                f"{c.loss:.4f}",
            ]
        )
    whole = model.report.get("whole_demo_loss")
    if whole:
        rows.append(
            [
                "whole demo",
                "",
                f"{whole['default']:.4f}",
                *[f"{w:.4f}" for _, _, w in extra_columns],
                f"{whole['no_context']:.4f}",
                f"{whole['appld']:.4f}",
            ]
        )
    return _render(header, rows)


def preset_rows(model, demo, epsilon=None, weights=None):
    """The planner's named presets other than its defaults (e-band: EXPERT), as extra
    parameter-table rows and loss-table columns measured on `demo`."""
    import numpy as np

    from appld.learn.replay import pieces_bc_loss
    from appld.native.planning import planner_preset

    rows, columns = [], []
    for name in ("expert",):
        try:
            params = planner_preset(model.planner, name, model.robot)
        except ValueError:
            continue
        per_context = [
            pieces_bc_loss(
                demo,
                model.planner,
                [(params, seg) for seg in c.segments],
                epsilon,
                weights,
                robot=model.robot,
            )
            for c in model.contexts
        ]
        counts = [sum(demo.command_count(*seg) for seg in c.segments) for c in model.contexts]
        whole = float(np.dot(per_context, counts) / sum(counts))
        rows.append((name.upper(), params))
        columns.append((name.upper(), per_context, whole))
    return rows, columns


def validation_summary(model) -> str:
    """The closed-loop validation per context (which candidate was kept, its BC loss
    against the search's best, its successes) and the adaptive model on the whole route."""
    v = model.report.get("validation")
    if not v:
        return "(not validated)"
    header = ["context", "tried", "kept", "BC loss", "search best", "success", "validated"]
    rows = []
    for c, ctx in zip(model.contexts, v["contexts"]):
        rows.append(
            [
                c.name,
                str(ctx["candidates_tried"]),
                f"#{ctx['chosen'] + 1}",
                f"{ctx['chosen_loss']:.4f}",
                f"{ctx['best_loss']:.4f}",
                f"{ctx['successes']}/{ctx['trials']}",
                "yes" if ctx["validated"] else "NO",
            ]
        )
    lines = [_render(header, rows)]
    failed = [c.name for c, ctx in zip(model.contexts, v["contexts"]) if not ctx["validated"]]
    if failed:
        lines.append(
            f"no candidate succeeded in every trial in {', '.join(failed)}: kept the most successful one"
        )
    course = v.get("course")
    if course:
        times = [r["time"] for r in course["runs"] if r["outcome"] == "success"]
        mean = f", {sum(times) / len(times):.1f} s on average" if times else ""
        lines.append(
            f"whole route with the adaptive model: {course['successes']}/{course['trials']} succeeded{mean}"
            f" (outcomes: {', '.join(r['outcome'] for r in course['runs'])})"
        )
    spent = v.get("wall_time", 0.0) + (course or {}).get("wall_time", 0.0)
    lines.append(
        f"(world: the demonstration's {v['world']}; robot: {v['robot']}; {spent:.0f} s of closed loop)"
    )
    return "\n".join(lines)


def _render(header, rows) -> str:
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]

    def line(r):
        cells = (str(v).ljust(w) if i == 0 else str(v).rjust(w) for i, (v, w) in enumerate(zip(r, widths)))
        return "  ".join(cells)

    return "\n".join([line(header), "  ".join("-" * w for w in widths), *map(line, rows)])
