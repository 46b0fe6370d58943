"""Figures of a bearing-only sweep: the runs of each arm (a config value, e.g. an optimizer or theta0) over seeds.

Drawn by ``python -m harness.plot SWEEP_DIR`` (:func:`harness.report.draw.plot_sweep` decides the arms) from each
run's ``trace.csv`` and ``fronts.csv``; every figure is a PNG and a PDF:

- ``sweep_errors``: localization error and bias error against time (paper Fig. 12);
- ``sweep_trajectories``: trajectories, one panel per arm plus one with every arm (Fig. 10a, 11a);
- ``sweep_separation``: separation angle against time (Fig. 11b);
- ``sweep_range_cond``: range and cond(O) against time (Fig. 10b, 10d);
- ``sweep_fronts``: obtained and reference fronts at t = 10 s and 50 s over the runs (Fig. 13).

The framework adds ``sweep_boxplots`` (per-run metrics per arm, :func:`harness.report.figures.draw_boxplots`).

Time series show the mean over an arm's runs (line) and the 25-75 % quantile band. A run without a trace or
fronts table (a failed run, an episode shorter than 10 s) is left out of that figure only; a figure with no data
is not written.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pandas as pd

from harness.results.arms import Arm
from harness.results.records import run_table
from harness.report.figures import DEFAULT_FORMATS, colors as default_colors, new_figure, save, suptitle, title as sweep_title

from .figures import scene

TRACE_COLUMNS = ("t", "x_u", "y_u", "pos_err", "bias_err_deg", "separation_angle", "range", "cond")
#: trajectories drawn per arm (the lowest seeds)
TRAJECTORIES_PER_ARM = 5
#: front-point markers, one per arm (in turn)
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "*")
#: fronts.csv holds t = 10 s and 50 s; more times than this are cut (the first ones are kept)
MAX_FRONT_TIMES = 4
BAND = (0.25, 0.75)
BAND_TEXT = "line: mean over runs\nband: 25-75 % quantiles"


# --- data -----------------------------------------------------------------------------------------------


class Run:
    """One ok run of an arm: its record and, read once, its trace and fronts table (``None`` if absent)."""

    def __init__(self, record: dict):
        self.record = record
        self.seed = record.get("seed")
        self.trace = run_table(record, "trace", TRACE_COLUMNS)
        self.fronts = run_table(record, "fronts", ("t", "kind", "f1", "f2", "f2_deg"))

    def xy(self) -> tuple[np.ndarray, np.ndarray]:
        """The track's x and y (m), at the steps that have both (an archived run keeps every 5th)."""
        rows = self.trace[["x_u", "y_u"]].apply(pd.to_numeric, errors="coerce").dropna()
        return rows["x_u"].to_numpy(float), rows["y_u"].to_numpy(float)

    def has(self, *columns: str) -> bool:
        return self.trace is not None and all(c in self.trace.columns for c in columns)


def _numeric(series: pd.Series) -> pd.Series:
    return pd.to_numeric(series, errors="coerce").replace([np.inf, -np.inf], np.nan)


def time_band(traces: list[pd.DataFrame], column: str, log: bool = False) -> pd.DataFrame:
    """Per time: the mean over the traces (the geometric mean when ``log``), the quantile band and ``n``."""
    data = pd.concat(
        [pd.DataFrame({"t": trace["t"].round(6), "value": _numeric(trace[column])}) for trace in traces],
        ignore_index=True,
    ).dropna()
    if log:
        data = data[data["value"] > 0]
    grouped = data.groupby("t")["value"]
    centre = np.exp(np.log(data["value"]).groupby(data["t"]).mean()) if log else grouped.mean()
    return pd.DataFrame(
        {"mean": centre, "lo": grouped.quantile(BAND[0]), "hi": grouped.quantile(BAND[1]), "n": grouped.count()}
    ).reset_index()


def _numeric_arms(settings: dict, arms) -> bool:
    """Whether the arms are the values of one numeric key (then they get a sequential colour map)."""
    keys = settings.get("keys") or []
    if len(keys) != 1 or len(arms) < 3:
        return False
    try:
        [float(value) for arm in arms for value in arm.values]
    except (TypeError, ValueError):
        return False
    return True


def _arm_colors(arms, settings) -> list:
    if _numeric_arms(settings, arms):
        from matplotlib import colormaps

        cmap = colormaps["viridis"]
        return [cmap(0.9 * i / (len(arms) - 1)) for i in range(len(arms))]
    return default_colors(len(arms))


def _count(arms) -> int:
    return sum(len(runs) for _, runs in arms)


def _save(fig, out_dir: Path, name: str, settings: dict) -> list[Path]:
    return save(fig, out_dir, name, settings.get("formats", DEFAULT_FORMATS))


# --- time series (Fig. 12, 11b, 10b/d) ------------------------------------------------------------------


def _legend(fig, ax) -> None:
    """The arms' legend outside the panels, on the right."""
    fig.legend(*ax.get_legend_handles_labels(), loc="outside right upper", fontsize=8, title=BAND_TEXT,
               title_fontsize=8)


def _band_panel(ax, arms, colors, column: str, log: bool = False) -> bool:
    drawn = False
    for (label, runs), color in zip(arms, colors):
        traces = [run.trace for run in runs if run.has("t", column)]
        if not traces:
            continue
        band = time_band(traces, column, log)
        if band.empty:
            continue
        ax.fill_between(band["t"], band["lo"], band["hi"], color=color, alpha=0.2, lw=0)
        ax.plot(band["t"], band["mean"], color=color, lw=0.9 if log else 1.3, label=f"{label} (n={len(traces)})")
        drawn = True
    if log and drawn:
        ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.set_xlabel("t (s)")
    return drawn


def draw_errors(arms, colors, out_dir: Path, settings: dict) -> list[Path]:
    """Fig. 12: (a) localization error, (b) bias error, mean and band per arm."""
    fig = new_figure(figsize=(12.5, 4.2), layout="constrained")
    a, b = fig.subplots(1, 2)
    drawn_a = _band_panel(a, arms, colors, "pos_err")
    drawn_b = _band_panel(b, arms, colors, "bias_err_deg")
    if not (drawn_a or drawn_b):
        return []
    a.set(ylabel="|p_hat - p_T| (m)", title="(a) localization error")
    b.axhline(0, color="0.5", lw=0.8)
    b.set(ylabel="b_hat - b (deg)", title="(b) bias estimation error")
    _legend(fig, a)
    suptitle(fig, sweep_title(settings, "Estimation errors (Fig. 12)", _count(arms)))
    return _save(fig, out_dir, "sweep_errors", settings)


def draw_separation(arms, colors, out_dir: Path, settings: dict) -> list[Path]:
    """Fig. 11b: the true separation angle lambda, mean and band per arm."""
    fig = new_figure(figsize=(9, 4.2), layout="constrained")
    ax = fig.subplots()
    if not _band_panel(ax, arms, colors, "separation_angle"):
        return []
    for level in (90, -90):
        ax.axhline(level, color="0.5", lw=0.8, ls="--")
    ax.set(ylabel="lambda (deg)", title="separation angle lambda = alpha - theta (true)", ylim=(-185, 185),
           yticks=[-180, -90, 0, 90, 180])
    _legend(fig, ax)
    suptitle(fig, sweep_title(settings, "Separation angle (Fig. 11b)", _count(arms)))
    return _save(fig, out_dir, "sweep_separation", settings)


def draw_range_cond(arms, colors, out_dir: Path, settings: dict, r_safe: float, r_switch: float) -> list[Path]:
    """Fig. 10b and 10d: range and cond(O) per arm (cond: geometric mean, singular steps left out)."""
    fig = new_figure(figsize=(12.5, 4.2), layout="constrained")
    a, b = fig.subplots(1, 2)
    drawn_a = _band_panel(a, arms, colors, "range")
    drawn_b = _band_panel(b, arms, colors, "cond", log=True)
    if not (drawn_a or drawn_b):
        return []
    a.axhline(r_safe, color="k", lw=0.8, label="R_safe")
    a.axhline(r_switch, color="0.5", lw=0.8, ls="--", label="R_switch")
    a.set(ylabel="R (m)", title="(a) range to the target")
    b.set(ylabel="cond(O)", title="(b) condition number (geometric mean; band 25-75 %)")
    _legend(fig, a)
    suptitle(fig, sweep_title(settings, "Range and observability (Fig. 10b, 10d)", _count(arms)))
    return _save(fig, out_dir, "sweep_range_cond", settings)


# --- trajectories (Fig. 10a, 11a) -----------------------------------------------------------------------


def _scene(ax, target, r_safe, r_switch):
    angle = np.linspace(0, 2 * np.pi, 361)
    for radius, style in ((r_safe, "-"), (r_switch, "--")):
        ax.plot(target[0] + radius * np.cos(angle), target[1] + radius * np.sin(angle), style, color="0.6", lw=0.8)
    ax.plot(*target, "k*", ms=10, zorder=5)
    ax.set_aspect("equal", adjustable="box")
    ax.grid(alpha=0.3)


def draw_trajectories(arms, colors, out_dir: Path, settings: dict, target, r_safe, r_switch) -> list[Path]:
    """One panel per arm with up to :data:`TRAJECTORIES_PER_ARM` seeds, and (with several arms) a first panel
    with each arm's first seed; the target, the R_safe (solid) and R_switch (dashed) circles."""
    per_arm = [[run for run in runs if run.has("x_u", "y_u")] for _, runs in arms]
    if not any(per_arm):
        return []
    panels = ([("all arms (first seed of each)", None)] if len(arms) > 1 else []) + [
        (label, i) for i, (label, _) in enumerate(arms) if per_arm[i]
    ]
    ncols = min(4, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    fig = new_figure(figsize=(3.9 * ncols, 4.2 * nrows + 0.9), layout="constrained")
    axes = fig.subplots(nrows, ncols, sharex=True, sharey=True, squeeze=False)
    for ax, (title, index) in zip(axes.ravel(), panels):
        _scene(ax, target, r_safe, r_switch)
        if index is None:
            for (label, _), runs, color in zip(arms, per_arm, colors):
                if runs:
                    ax.plot(*runs[0].xy(), color=color, lw=1.1, label=label)
            ax.legend(fontsize=7, loc="best")
        else:
            shown = per_arm[index][:TRAJECTORIES_PER_ARM]
            for j, run in enumerate(shown):
                ax.plot(*run.xy(), color=colors[index], lw=0.9,
                        alpha=1.0 if j == 0 else 0.45)
            seeds = ", ".join(str(run.seed) for run in shown)
            more = f" of {len(per_arm[index])} runs" if len(per_arm[index]) > len(shown) else ""
            title = f"{title}\nseeds {seeds}{more}"
        starts = [runs[0] for runs in per_arm if runs] if index is None else per_arm[index][:TRAJECTORIES_PER_ARM]
        ax.plot([r.xy()[0][0] for r in starts], [r.xy()[1][0] for r in starts], "ko", ms=4,
                ls="none")
        ax.set_title(title, fontsize=9)
    xs = np.concatenate([run.xy()[0] for runs in per_arm for run in runs[:TRAJECTORIES_PER_ARM]]
                        + [[target[0] - r_switch, target[0] + r_switch]])
    ys = np.concatenate([run.xy()[1] for runs in per_arm for run in runs[:TRAJECTORIES_PER_ARM]]
                        + [[target[1] - r_switch, target[1] + r_switch]])
    centre = (np.nanmin(xs) + np.nanmax(xs)) / 2, (np.nanmin(ys) + np.nanmax(ys)) / 2
    half = 0.53 * max(np.nanmax(xs) - np.nanmin(xs), np.nanmax(ys) - np.nanmin(ys))
    axes[0, 0].set(xlim=(centre[0] - half, centre[0] + half), ylim=(centre[1] - half, centre[1] + half))
    for ax in axes.ravel()[len(panels):]:
        ax.set_visible(False)
    for i, ax in enumerate(axes.ravel()[:len(panels)]):
        if i + ncols >= len(panels):  # nothing drawn below this panel: it carries the x axis
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("x (m)")
    for ax in axes[:, 0]:
        ax.set_ylabel("y (m)")
    what = "Trajectories (Fig. 10a, 11a); star: target; circles: R_safe (solid), R_switch (dashed); dot: start"
    suptitle(fig, sweep_title(settings, what, _count(arms)))
    return _save(fig, out_dir, "sweep_trajectories", settings)


# --- fronts (Fig. 13) -----------------------------------------------------------------------------------


def _front_parts(fronts: pd.DataFrame, t: float):
    """(obtained, reference) rows of one time, with ``f2_deg``; either may be empty."""
    rows = fronts[np.isclose(_numeric(fronts["t"]), t)]
    if "f2_deg" not in rows.columns:
        rows = rows.assign(f2_deg=np.rad2deg(_numeric(rows["f2"])))
    rows = rows.assign(f1=_numeric(rows["f1"]), f2_deg=_numeric(rows["f2_deg"])).dropna(subset=["f1", "f2_deg"])
    return rows[rows["kind"] == "obtained"], rows[rows["kind"] == "reference"].sort_values("f1")


def draw_fronts(arms, colors, out_dir: Path, settings: dict) -> list[Path]:
    """Fig. 13: per time (10 s, 50 s) every arm's obtained fronts over its runs (points) and each run's own
    reference front (grey lines); top row as the paper (raw f1, f2), bottom row relative to the ideal point of
    each run's reference front, so that runs in different states can be compared."""
    usable = [[run for run in runs if run.fronts is not None and {"t", "kind", "f1"} <= set(run.fronts.columns)
               and ({"f2_deg"} & set(run.fronts.columns) or {"f2"} & set(run.fronts.columns))] for _, runs in arms]
    times = sorted({float(t) for runs in usable for run in runs for t in _numeric(run.fronts["t"]).dropna().unique()})
    times = times[:MAX_FRONT_TIMES]
    if not times:
        return []
    fig = new_figure(figsize=(max(6.0 * len(times), 7.5), 9.0), layout="constrained")
    axes = fig.subplots(2, len(times), squeeze=False)
    gap = np.full((1, 2), np.nan)
    for column, t in enumerate(times):
        raw, rel = axes[0, column], axes[1, column]
        references: dict[str, list[np.ndarray]] = {"raw": [], "rel": []}
        for (label, _), runs, color, marker in zip(arms, usable, colors, itertools.cycle(MARKERS)):
            points, relative, count = [], [], 0
            for run in runs:
                obtained, reference = _front_parts(run.fronts, t)
                ideal = np.array([reference["f1"].min(), reference["f2_deg"].min()]) if len(reference) else None
                if ideal is not None:
                    curve = reference[["f1", "f2_deg"]].to_numpy()
                    references["raw"] += [curve, gap]
                    references["rel"] += [curve - ideal, gap]
                if len(obtained):
                    count += 1
                    points.append(obtained[["f1", "f2_deg"]].to_numpy())
                    if ideal is not None:
                        relative.append(points[-1] - ideal)
            for ax, data in ((raw, points), (rel, relative)):
                if data:
                    xy = np.vstack(data)
                    ax.scatter(xy[:, 0], xy[:, 1], s=9, color=color, marker=marker, alpha=0.6, lw=0, rasterized=True,
                               zorder=2, label=f"{label} ({count} runs)")
        for ax, key in ((raw, "raw"), (rel, "rel")):
            if references[key]:
                # one line for every run's reference (NaN rows break it), dots where a front is a single point
                xy = np.vstack(references[key])
                ax.plot(xy[:, 0], xy[:, 1], color="0.45", lw=0.8, alpha=0.45, zorder=1, rasterized=True)
                alone = np.isnan(np.roll(xy[:, 0], 1)) & np.isnan(np.roll(xy[:, 0], -1)) & ~np.isnan(xy[:, 0])
                ax.plot(xy[alone, 0], xy[alone, 1], ".", color="0.45", ms=4, alpha=0.6, zorder=1)
        raw.plot([], [], color="0.45", lw=0.8, label="reference front of each run")
        raw.set(xlabel="f1 = |R - R_safe| (m)", ylabel="f2 = ||lambda| - 90| (deg)",
                title=f"({'abcdefgh'[column]}) t = {t:g} s, as the paper")
        rel.set(xlabel="f1 - min f1 of the run's reference (m)", ylabel="f2 - min f2 of the run's reference (deg)",
                title=f"({'abcdefgh'[len(times) + column]}) t = {t:g} s, relative to each run's reference ideal point")
        for ax in (raw, rel):
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="x", useOffset=False)
        raw.legend(fontsize=8, markerscale=2)
    what = "Pareto fronts at fixed times (Fig. 13); points: obtained fronts over the runs"
    suptitle(fig, sweep_title(settings, what, _count(arms)))
    return _save(fig, out_dir, "sweep_fronts", settings)


# --- the whole sweep ------------------------------------------------------------------------------------


def draw_sweep(arms: list[Arm], out_dir: Path, settings: dict) -> list[Path]:
    """Every sweep figure that has data (the problem's sweep figure); returns the paths."""
    out_dir = Path(out_dir)
    colors = _arm_colors(arms, settings)
    runs = [(arm.label, [Run(record) for record in arm.records]) for arm in arms]
    target, r_safe, r_switch = scene(arms[0].records[0])
    paths: list[Path] = []
    paths += draw_errors(runs, colors, out_dir, settings)
    paths += draw_trajectories(runs, colors, out_dir, settings, target, r_safe, r_switch)
    paths += draw_separation(runs, colors, out_dir, settings)
    paths += draw_range_cond(runs, colors, out_dir, settings, r_safe, r_switch)
    paths += draw_fronts(runs, colors, out_dir, settings)
    return paths
