"""Figures: the paper's Fig. 3 (laser heat map with the context boundaries over the
velocity profiles of DEFAULT, APPLD (no context), APPLD and the demonstration), a top view
of a world with the demonstration and closed-loop runs, an occupancy map with the robot's
path, and the per-context BC losses.

Every function writes a PNG, creates the parent directory, closes its figure and returns
the path.  Figures are built on `matplotlib.figure.Figure` directly (no pyplot, no global
state, nothing to leak in loops, no display needed).
"""

from __future__ import annotations

import os

import numpy as np

from appld.demonstration import OCCUPIED, UNKNOWN
from appld.extras import require
from appld.learn.replay import replay

DPI = 150
RANGE_CLIP = 10.0  # m; the heat map's colour scale tops out here (no return = top colour)

# the paper's colours (Fig. 3)
DEMO_COLOUR, DEFAULT_COLOUR, NO_CONTEXT_COLOUR, APPLD_COLOUR = "black", "tab:red", "tab:orange", "tab:green"
CONTEXT_COLOURS = (
    "tab:blue",
    "tab:purple",
    "tab:cyan",
    "tab:pink",
    "tab:olive",
    "tab:brown",
    "tab:gray",
    "gold",
    "navy",
    "teal",
)
OUTCOME_COLOURS = {"collision": "red", "stuck": "magenta", "timeout": "darkviolet"}


def _figure(**kwargs):
    figure = require("matplotlib.figure", "plots", "drawing figures")
    return figure.Figure(**kwargs)


def _save(fig, path) -> str:
    path = os.fspath(path)
    parent = os.path.dirname(path)
    if parent:
        os.makedirs(parent, exist_ok=True)
    try:
        fig.savefig(path, dpi=DPI, format="png", bbox_inches="tight")
    finally:
        fig.clear()
    return path


def _context_colour(k: int) -> str:
    return CONTEXT_COLOURS[k % len(CONTEXT_COLOURS)]


def _with_gaps(t, *ys, factor: float = 5.0):
    """Inserts NaN rows where consecutive times are more than `factor` × the median step
    apart, so stitched pieces are not joined by straight lines."""
    t = np.asarray(t, float)
    if len(t) < 3:
        return (t, *ys)
    dt = np.diff(t)
    gap = np.flatnonzero(dt > factor * max(np.median(dt), 1e-9))
    if not len(gap):
        return (t, *ys)
    t = np.insert(t, gap + 1, np.nan)
    return (t, *(np.insert(np.asarray(y, float), gap + 1, np.nan) for y in ys))


# --------------------------------------------------------------------------------------------
# Fig. 3: heat map and velocity profiles
# --------------------------------------------------------------------------------------------


def _clipped_segments(demo, model):
    """(context index, t0, t1) of every model segment that holds demonstrated commands."""
    out = []
    for k, c in enumerate(model.contexts):
        for a, b in c.segments:
            if demo.command_count(a, b):
                out.append((k, float(a), float(b)))
    if not out:
        spans = ", ".join(f"{a:.1f}-{b:.1f}" for c in model.contexts for a, b in c.segments)
        raise ValueError(
            f"the model's segments ({spans} s) hold none of the demonstration's commands "
            f"({demo.cmd_times[0]:.1f}-{demo.cmd_times[-1]:.1f} s); was the model tuned on "
            f"this demonstration?"
        )
    return sorted(out, key=lambda s: s[1])


def profiles(demo, model):
    """The replays behind `plot_profiles`: {"DEFAULT", "NO CONTEXT", "APPLD"} →
    (matched rows: command time, demonstrated v, ω, matched v, ω; BC loss). APPLD replays
    every context's parameters on its own segments and stitches them (time-sorted)."""
    report = model.report or {}
    kwargs = {
        "epsilon": report.get("epsilon"),
        "weights": report.get("weights"),
    }
    segments = _clipped_segments(demo, model)
    out = {}
    for label, params in (("DEFAULT", model.default_params), ("NO CONTEXT", model.no_context["params"])):
        r = replay(demo, model.planner, params, **kwargs)
        out[label] = (r.matched, r.loss)
    pieces, losses, counts = [], [], []
    for k, a, b in segments:
        r = replay(demo, model.planner, model.contexts[k].params, segment=(a, b), **kwargs)
        pieces.append(r.matched)
        losses.append(r.loss)
        counts.append(len(r.matched))
    matched = np.vstack(pieces)
    matched = matched[np.argsort(matched[:, 0], kind="stable")]
    out["APPLD"] = (matched, float(np.average(losses, weights=counts)) if sum(counts) else float("nan"))
    return out


def _uniform_heat(demo, clip):
    """Ranges resampled onto a uniform time grid (nearest previous scan), inf and values
    above `clip` shown as `clip`; returns (image beams × columns, t0, t1)."""
    t = demo.scan_times
    ranges = np.where(np.isfinite(demo.ranges), demo.ranges, clip)
    ranges = np.minimum(ranges, clip)
    if len(t) == 1:
        return ranges.T, t[0] - 0.05, t[0] + 0.05
    step = float(np.median(np.diff(t)))
    t1 = t[-1] + step
    columns = int(min(max(round((t1 - t[0]) / step), 1), 4000))
    grid = t[0] + (np.arange(columns) + 0.5) * (t1 - t[0]) / columns
    index = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 1)
    return ranges[index].T, t[0], t1


def plot_profiles(demo, model, path, *, title=None, range_clip: float = RANGE_CLIP) -> str:
    """The paper's Fig. 3 for `demo` and the `model` tuned on it.

    Top: the laser ranges over time (beam angle × time, clipped at `range_clip` m, no
    return = top colour) with the model's context boundaries and names. Below, on the
    same time axis, the linear and angular velocity of the demonstration (black) and of
    DEFAULT (red), APPLD (no context) (orange) and APPLD (green) replayed on the
    demonstration's inputs — the matched commands at the demonstrated command times, i.e.
    what the BC loss compares (whole-demonstration BC loss in the legend).

    Raises ValueError when none of the model's segments overlap the demonstration.
    """
    data = profiles(demo, model)
    segments = _clipped_segments(demo, model)

    fig = _figure(figsize=(12, 8.2))
    gs = fig.add_gridspec(3, 1, height_ratios=(1.35, 1, 1), hspace=0.08)
    ax_heat = fig.add_subplot(gs[0])
    ax_v = fig.add_subplot(gs[1], sharex=ax_heat)
    ax_w = fig.add_subplot(gs[2], sharex=ax_heat)

    # heat map
    image, t0, t1 = _uniform_heat(demo, range_clip)
    # absolute clocks (ROS time from a bag) are shown relative to the first scan
    t_ref = float(demo.scan_times[0]) if abs(demo.scan_times[0]) > 1e4 else 0.0
    t0, t1 = t0 - t_ref, t1 - t_ref
    segments = [(k, a - t_ref, b - t_ref) for k, a, b in segments]
    a0 = np.degrees(demo.angle_min)
    a1 = np.degrees(demo.angle_min + demo.angle_increment * demo.ranges.shape[1])
    im = ax_heat.imshow(
        image,
        aspect="auto",
        origin="lower",
        extent=(t0, t1, a0, a1),
        cmap="viridis",
        vmin=0.0,
        vmax=range_clip,
        interpolation="nearest",
    )
    cax = ax_heat.inset_axes([1.01, 0.0, 0.015, 1.0])
    bar = fig.colorbar(im, cax=cax)
    bar.set_label(f"range (m), clipped at {range_clip:g}; no return = top")
    ax_heat.set_ylabel("beam angle (°)")
    ax_heat.set_yticks(np.arange(np.ceil(a0 / 45) * 45, a1 + 1e-9, 45))

    # context boundaries and names
    bounds = sorted({s[1] for s in segments[1:]} | {s[2] for s in segments[:-1]})
    for ax, colour in ((ax_heat, "white"), (ax_v, "0.45"), (ax_w, "0.45")):
        for b in bounds:
            ax.axvline(b, color=colour, linestyle="--", linewidth=1.2, zorder=3)
    for k, a, b in segments:
        lo, hi = max(a, t0), min(b, t1)
        ax_heat.text(
            0.5 * (lo + hi),
            a1 - 0.04 * (a1 - a0),
            model.contexts[k].name,
            ha="center",
            va="top",
            fontsize=10,
            color="black",
            zorder=4,
            clip_on=True,
            bbox=dict(
                boxstyle="round,pad=0.25",
                facecolor="white",
                alpha=0.85,
                edgecolor=_context_colour(k),
                linewidth=2,
            ),
        )
        for ax in (ax_v, ax_w):
            ax.axvspan(lo, hi, color=_context_colour(k), alpha=0.07, linewidth=0, zorder=0)

    # velocity profiles: a command holds until the next one (the base keeps executing it),
    # so commands are drawn as steps
    t_demo = demo.cmd_times - t_ref
    ax_v.step(
        t_demo,
        demo.commands[:, 0],
        where="post",
        color=DEMO_COLOUR,
        linewidth=1.6,
        label="demonstration",
        zorder=5,
    )
    ax_w.step(t_demo, demo.commands[:, 1], where="post", color=DEMO_COLOUR, linewidth=1.6, zorder=5)
    for label, colour, name in (
        ("DEFAULT", DEFAULT_COLOUR, "DEFAULT"),
        ("NO CONTEXT", NO_CONTEXT_COLOUR, "APPLD (no context)"),
        ("APPLD", APPLD_COLOUR, "APPLD"),
    ):
        matched, loss = data[label]
        t, v, w = _with_gaps(matched[:, 0] - t_ref, matched[:, 3], matched[:, 4])
        ax_v.step(
            t,
            v,
            where="post",
            color=colour,
            linewidth=1.1,
            alpha=0.9,
            label=f"{name} (BC {loss:.3f})",
            zorder=4,
        )
        ax_w.step(t, w, where="post", color=colour, linewidth=1.1, alpha=0.9, zorder=4)
    ax_v.set_ylabel("v (m/s)")
    ax_w.set_ylabel("ω (rad/s)")
    ax_w.set_xlabel("time (s)" if t_ref == 0.0 else f"time (s) since the first scan at t = {t_ref:.3f}")
    for ax in (ax_v, ax_w):
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="0.6", linewidth=0.6, zorder=1)
    for ax in (ax_heat, ax_v):
        ax.tick_params(labelbottom=False)
    ax_heat.set_xlim(t0, t1)
    fig.legend(
        *ax_v.get_legend_handles_labels(),
        loc="lower center",
        ncol=4,
        fontsize=9.5,
        frameon=False,
        bbox_to_anchor=(0.5, 0.0),
    )
    fig.subplots_adjust(bottom=0.1)
    fig.suptitle(title or f"{model.planner.upper()}: laser scans, contexts and velocity profiles", y=0.93)
    return _save(fig, path)


# --------------------------------------------------------------------------------------------
# Top view
# --------------------------------------------------------------------------------------------


def _runs(runs):
    """[(label, [RunResult, ...])] from a dict label → RunResult or list of them."""
    if runs is None:
        return []
    if not isinstance(runs, dict):
        raise ValueError("runs must be a dict label → RunResult or list of RunResults")
    out = []
    for label, value in runs.items():
        items = list(value) if isinstance(value, (list, tuple)) else [value]
        for r in items:
            if not hasattr(r, "odom") or not hasattr(r, "cycles"):
                raise ValueError(f"runs[{label!r}] must be RunResults, got {type(r).__name__}")
        out.append((str(label), items))
    return out


def run_contexts(run) -> np.ndarray | None:
    """The active context at each odometry row of a closed-loop run (the most recent
    planner cycle's context; the first cycle's before any cycle has run), or None when the
    run's cycles carry no context (column 4 < 0 or absent)."""
    cycles = np.asarray(run.cycles)
    if cycles.ndim != 2 or cycles.shape[1] < 5 or not len(cycles) or not np.any(cycles[:, 4] >= 0):
        return None
    i = np.clip(np.searchsorted(cycles[:, 0], run.odom[:, 0], side="right") - 1, 0, len(cycles) - 1)
    return cycles[i, 4].astype(np.int64)


def _coloured_path(ax, xy, labels, linestyle, linewidth=2.0):
    """Draws the path in pieces of constant context (so dash patterns stay intact)."""
    change = np.flatnonzero(np.diff(labels) != 0) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(xy) - 1]])
    for a, b in zip(starts, ends):
        k = int(labels[a])
        piece = xy[a : b + 1]
        ax.plot(
            piece[:, 0],
            piece[:, 1],
            color=_context_colour(k) if k >= 0 else "0.5",
            linewidth=linewidth,
            linestyle=linestyle,
            solid_capstyle="round",
            zorder=4,
        )


def _run_colour(label: str, j: int) -> str:
    """The paper's colours for the usual labels, else a palette colour."""
    low = label.lower().replace("_", " ")
    if "default" in low:
        return DEFAULT_COLOUR
    if "no context" in low or "no-context" in low:
        return NO_CONTEXT_COLOUR
    if "appld" in low:
        return APPLD_COLOUR
    return ("tab:blue", "tab:purple", "tab:brown", "tab:olive", "tab:cyan", "tab:pink")[j % 6]


def plot_top_view(world_spec, path, *, demo=None, runs=None, model=None, title=None) -> str:
    """The world from above: occupancy (grey), regions outlined and labelled, the
    demonstration's path (black; with `model`, its context boundaries marked on it),
    and closed-loop `runs` (dict label → RunResult or list of them). A run whose cycles
    carry contexts (column 4 ≥ 0) is coloured by the context active at each pose; failed
    runs end in an × coloured by outcome."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon, Rectangle

    runs = _runs(runs)
    x0, x1, y0, y1 = world_spec.extent
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    width = 13.0
    fig = _figure(figsize=(width, min(max(width * aspect + 1.6, 4.0), 14.0)))
    ax = fig.add_subplot(1, 1, 1)

    occ = np.asarray(world_spec.occupancy)
    shade = np.zeros(occ.shape)
    shade[(occ > 0) & (occ <= OCCUPIED)] = 0.65
    shade[occ == UNKNOWN] = 0.25
    ax.imshow(
        shade,
        origin="lower",
        extent=world_spec.extent,
        cmap="Greys",
        vmin=0.0,
        vmax=1.0,
        interpolation="nearest",
        zorder=0,
    )

    for reg in world_spec.regions:
        if reg.polygon is not None:
            patch = Polygon(reg.polygon, closed=True, fill=False)
        else:
            bx0, by0, bx1, by1 = reg.box
            patch = Rectangle((bx0, by0), bx1 - bx0, by1 - by0, fill=False)
        patch.set(edgecolor="steelblue", linestyle=":", linewidth=1.3, zorder=1)
        ax.add_patch(patch)
        bx0, by0, bx1, by1 = reg.box
        ax.text(
            bx0 + 0.15,
            by1 - 0.15,
            reg.name,
            ha="left",
            va="top",
            fontsize=10,
            color="steelblue",
            fontweight="bold",
            zorder=6,
            bbox=dict(boxstyle="round,pad=0.15", facecolor="white", alpha=0.7, edgecolor="none"),
        )

    handles = []
    if demo is not None:
        xy = np.asarray(demo.poses)[:, :2]
        ax.plot(xy[:, 0], xy[:, 1], color=DEMO_COLOUR, linewidth=3.4, zorder=3, solid_capstyle="round")
        handles.append(Line2D([], [], color=DEMO_COLOUR, linewidth=3.4, label="demonstration"))
        if model is not None:
            for k, c in enumerate(model.contexts):
                for a, _ in c.segments:
                    i = int(np.clip(np.searchsorted(demo.odom_times, a), 0, len(xy) - 1))
                    if a < demo.odom_times[0] - 1e-9 or a > demo.odom_times[-1]:
                        continue
                    ax.plot(
                        *xy[i],
                        marker="o",
                        markersize=8,
                        color=_context_colour(k),
                        markeredgecolor="black",
                        zorder=7,
                    )
                    ax.annotate(
                        c.name,
                        xy[i],
                        xytext=(6, 6),
                        textcoords="offset points",
                        fontsize=8.5,
                        zorder=8,
                        bbox=dict(
                            boxstyle="round,pad=0.15",
                            facecolor=_context_colour(k),
                            alpha=0.6,
                            edgecolor="none",
                        ),
                    )
            handles.append(
                Line2D(
                    [],
                    [],
                    linestyle="none",
                    marker="o",
                    color="white",
                    markeredgecolor="black",
                    label="context start (demonstration)",
                )
            )

    styles = ["-", "--", "-.", ":"]
    contexts_seen, outcomes_seen = set(), set()
    n_context_runs = 0
    for j, (label, items) in enumerate(runs):
        if any(run_contexts(r) is not None for r in items):
            style = styles[n_context_runs % len(styles)]
            n_context_runs += 1
        else:
            style = "-"
        colour = _run_colour(label, j)
        coloured = False
        for r in items:
            xy = np.asarray(r.odom)[:, 1:3]
            if len(xy) < 2:
                continue
            labels = run_contexts(r)
            if labels is not None:
                _coloured_path(ax, xy, labels, style)
                contexts_seen.update(int(k) for k in np.unique(labels) if k >= 0)
                coloured = True
            else:
                ax.plot(xy[:, 0], xy[:, 1], color=colour, linewidth=1.8, linestyle="-", alpha=0.95, zorder=4)
            if r.outcome != "success":
                ax.plot(
                    *xy[-1],
                    marker="X",
                    markersize=14,
                    markeredgewidth=1.2,
                    markeredgecolor="black",
                    color=OUTCOME_COLOURS.get(r.outcome, "red"),
                    zorder=9,
                )
                outcomes_seen.add(r.outcome)
        n_ok = sum(r.outcome == "success" for r in items)
        text = f"{label} ({n_ok}/{len(items)} success)"
        handles.append(
            Line2D(
                [],
                [],
                color="0.3" if coloured else colour,
                linestyle=style,
                linewidth=2.0,
                label=text + (", coloured by context" if coloured else ""),
            )
        )
    for k in sorted(contexts_seen):
        name = model.contexts[k].name if model is not None and k < len(model.contexts) else f"context {k}"
        handles.append(Line2D([], [], color=_context_colour(k), linewidth=3, label=name))
    for o in sorted(outcomes_seen):
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="X",
                markersize=10,
                markeredgewidth=1.0,
                markeredgecolor="black",
                color=OUTCOME_COLOURS.get(o, "red"),
                label=f"run ended: {o}",
            )
        )

    sx, sy = world_spec.start[:2]
    gx, gy = world_spec.goal[:2]
    ax.plot(sx, sy, marker="o", markersize=9, color="tab:blue", markeredgecolor="black", zorder=9)
    ax.plot(gx, gy, marker="*", markersize=16, color="gold", markeredgecolor="black", zorder=9)
    handles += [
        Line2D(
            [], [], linestyle="none", marker="o", color="tab:blue", markeredgecolor="black", label="start"
        ),
        Line2D(
            [],
            [],
            linestyle="none",
            marker="*",
            markersize=12,
            color="gold",
            markeredgecolor="black",
            label="goal",
        ),
    ]

    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    ax.set_title(title or f"{world_spec.name}: top view")
    return _save(fig, path)


# --------------------------------------------------------------------------------------------
# Occupancy maps
# --------------------------------------------------------------------------------------------

OCCUPANCY_SHADES = {0: 1.0, OCCUPIED: 0.0, UNKNOWN: 0.6}
"""Grey levels of a trinary map's cells: free white, occupied black, unknown grey."""


def plot_occupancy(occupancy, path, *, poses=None, title=None) -> str:
    """A trinary occupancy map (a `StaticMap`, or an `OccupancyGrid` of
    :mod:`appld.native.occupancy`) from above: free white, occupied black, unknown (and
    any undecided value) grey, with the robot's path drawn when `poses` (N × 2 or more:
    x, y, ...) is given."""
    from matplotlib.lines import Line2D

    if hasattr(occupancy, "to_static_map"):
        occupancy = occupancy.to_static_map()
    cells = np.asarray(occupancy.occupancy)
    shade = np.full(cells.shape, OCCUPANCY_SHADES[UNKNOWN])
    for value, grey in OCCUPANCY_SHADES.items():
        shade[cells == value] = grey
    res = occupancy.map_resolution
    x0, y0 = (float(v) for v in occupancy.map_origin)
    extent = (x0, x0 + cells.shape[1] * res, y0, y0 + cells.shape[0] * res)
    aspect = cells.shape[0] / cells.shape[1]
    width = 10.0
    fig = _figure(figsize=(width, min(max(width * aspect, 3.0), 14.0)))
    ax = fig.add_subplot(1, 1, 1)
    ax.imshow(shade, origin="lower", extent=extent, cmap="gray", vmin=0.0, vmax=1.0, interpolation="nearest")
    handles = [
        Line2D([], [], linestyle="none", marker="s", color=c, markeredgecolor="black", label=name)
        for name, c in (("free", "white"), ("occupied", "black"), ("unknown", str(OCCUPANCY_SHADES[UNKNOWN])))
    ]
    if poses is not None:
        xy = np.asarray(poses, float)
        if xy.ndim != 2 or xy.shape[1] < 2:
            raise ValueError(f"poses must be N x 2 or more (x, y, ...), got shape {xy.shape}")
        ax.plot(xy[:, 0], xy[:, 1], color="tab:blue", linewidth=2.0, zorder=3)
        handles.append(Line2D([], [], color="tab:blue", linewidth=2.0, label="robot path"))
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    ax.set_title(title or "occupancy map")
    return _save(fig, path)


# --------------------------------------------------------------------------------------------
# BC losses
# --------------------------------------------------------------------------------------------


def plot_loss_bars(model, path, *, title=None) -> str:
    """Per-context BC loss of DEFAULT, APPLD (no context) and APPLD as grouped bars (plus
    the whole demonstration when the model's report has it); log scale."""
    names = [c.name for c in model.contexts]
    rows = [(c.default_loss, c.no_context_loss, c.loss) for c in model.contexts]
    whole = (model.report or {}).get("whole_demo_loss")
    if whole:
        names.append("whole demo")
        rows.append((whole["default"], whole["no_context"], whole["appld"]))
    rows = np.asarray(rows, float)
    fig = _figure(figsize=(max(5.0, 1.5 * len(names) + 2.0), 4.2))
    ax = fig.add_subplot(1, 1, 1)
    x = np.arange(len(names))
    w = 0.27
    positive = rows[np.isfinite(rows) & (rows > 0)]
    floor = positive.min() / 3 if len(positive) else 1e-6
    for j, (label, colour) in enumerate(
        (("DEFAULT", DEFAULT_COLOUR), ("APPLD (no context)", NO_CONTEXT_COLOUR), ("APPLD", APPLD_COLOUR))
    ):
        values = np.maximum(rows[:, j], floor)
        bars = ax.bar(x + (j - 1) * w, values, w, color=colour, label=label)
        for b, v in zip(bars, rows[:, j]):
            ax.annotate(
                f"{v:.3g}",
                (b.get_x() + b.get_width() / 2, b.get_height()),
                xytext=(0, 2),
                textcoords="offset points",
                ha="center",
                va="bottom",
                fontsize=7,
            )
    ax.set_yscale("log")
    ax.set_xticks(x, names)
    ax.set_ylabel("BC loss")
    ax.grid(True, axis="y", alpha=0.3, which="both")
    ax.legend(fontsize=9, frameon=False, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(title or f"{model.planner.upper()}: BC loss per context")
    return _save(fig, path)


# --------------------------------------------------------------------------------------------
# Convergence
# --------------------------------------------------------------------------------------------


def plot_convergence(model, path, *, title=None) -> str:
    """Each search's best BC loss against its distinct evaluations (the model report's
    "convergence": one curve per context, then the no-context search), with the defaults'
    loss of each context as a dotted line in the same colour; log scale."""
    curves = (model.report or {}).get("convergence")
    if not curves:
        raise ValueError("the model's report has no convergence record (tuned before it was kept)")
    names = [c.name for c in model.contexts]
    if len(curves) > len(names):
        names.append("no context")
    fig = _figure(figsize=(7.0, 4.2))
    ax = fig.add_subplot(1, 1, 1)
    for k, (name, curve) in enumerate(zip(names, curves)):
        points = np.asarray(curve, float).reshape(-1, 2)
        colour = NO_CONTEXT_COLOUR if k >= len(model.contexts) else _context_colour(k)
        values = np.maximum(points[:, 1], 1e-6)
        ax.step(points[:, 0], values, where="post", color=colour, label=f"{name}: {points[-1, 1]:.4g}")
        if k < len(model.contexts):
            ax.axhline(max(model.contexts[k].default_loss, 1e-6), color=colour, linestyle=":", linewidth=1)
    ax.set_yscale("log")
    ax.set_xlabel("distinct evaluations")
    ax.set_ylabel("best BC loss so far")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=8, frameon=False, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(title or f"{model.planner.upper()}: CMA-ES convergence (dotted: DEFAULT)")
    return _save(fig, path)
