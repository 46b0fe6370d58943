"""The framework's own figures of a sweep (box plots of the metrics per arm; the Monte Carlo RMSE(t) of every
error curve the problem declares, with its bound) and the drawing helpers every figure uses: figures are plain
``matplotlib.figure.Figure`` objects (no pyplot, no global backend), saved in the formats asked for (PNG by
default; PDF on request)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from harness.results.arms import Arm
from harness.results.records import declared

DEFAULT_FORMATS = ("png",)
DPI = {"png": 110, "pdf": 150, "svg": 150}


def new_figure(**kwargs):
    """A ``matplotlib.figure.Figure`` (not registered with pyplot: nothing to close, no backend to pick)."""
    from matplotlib.figure import Figure

    return Figure(**kwargs)


def suptitle(fig, text: str, fontsize: float = 10) -> None:
    """Set the figure's title, each line wrapped to the figure's width, so that none runs past its edges and is
    cut (a title centred over one narrow panel is wider than the figure)."""
    import textwrap

    # an average glyph of a proportional font is about half its size wide; 0.9 leaves the margins
    width = max(20, int(0.9 * fig.get_figwidth() * 72 / (0.52 * fontsize)))
    lines = [wrapped for line in text.split("\n") for wrapped in (textwrap.wrap(line, width) or [""])]
    fig.suptitle("\n".join(lines), fontsize=fontsize)


def save(fig, out_dir: Path, name: str, formats=DEFAULT_FORMATS) -> list[Path]:
    """Write ``fig`` as ``out_dir/name.<format>`` for each format; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for extension in formats:
        path = out_dir / f"{name}.{extension}"
        fig.savefig(path, dpi=DPI.get(extension, 110))
        paths.append(path)
    return paths


def colors(n: int) -> list:
    """``n`` distinct colours: the default cycle up to 10, a sequential map beyond."""
    if n <= 10:
        return [f"C{i}" for i in range(n)]
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(i / (n - 1)) for i in range(n)]


def metric_values(records: list[dict], name: str) -> np.ndarray:
    """The finite values of a metric (or timing) over ``records``."""
    values = []
    for record in records:
        value = (record.get("metrics") or {}).get(name, (record.get("timings") or {}).get(name))
        values.append(value if isinstance(value, (int, float)) and not isinstance(value, bool) else np.nan)
    values = np.asarray(values, dtype=float)
    return values[np.isfinite(values)]


def box_metrics(records: list[dict], wanted: list[str] = ()) -> list[str]:
    """The metrics to box-plot: ``wanted`` (a sweep's ``report.metrics``), else the declared headline
    metrics, else every metric; only those with a finite value in some record and not one value in every run
    (a box of a constant, such as the evaluations per call every arm spends, shows nothing)."""
    info = declared(records, "metrics")
    names = list(wanted) or [n for n, i in info.items() if i.get("headline")]
    if not names:
        names = list(dict.fromkeys(n for r in records for n in (r.get("metrics") or {})))
    return [m for m in dict.fromkeys(names) if len(np.unique(metric_values(records, m))) > 1]


def title(settings: dict, what: str, runs: int) -> str:
    """A sweep figure's title: what it shows, the sweep, the arm keys and the number of ok runs."""
    keys = settings.get("keys") or []
    failed = settings.get("failed") or 0
    by = f"arms by {', '.join(keys)}" if keys else "one arm"
    tail = f" ({failed} failed)" if failed else ""
    return f"{what}\nsweep {settings.get('sweep', '')}, {by}, {runs} ok runs{tail}"


def draw_boxplots(arms: list[Arm], out_dir: Path, settings: dict, arm_colors=None) -> list[Path]:
    """One panel per metric (:func:`box_metrics`): a box per arm (quartiles, whiskers 1.5 IQR) and every run as
    a point; a log axis when the values are positive and span more than two decades; units as declared."""
    records = [r for arm in arms for r in arm.records]
    metrics = box_metrics(records, settings.get("metrics") or [])
    if not metrics:
        return []
    info = declared(records, "metrics")
    arm_colors = arm_colors or colors(len(arms))
    ncols = min(4, len(metrics))
    nrows = math.ceil(len(metrics) / ncols)
    width = max(3.4, 0.42 * len(arms) + 1.2)
    fig = new_figure(figsize=(width * ncols, 3.3 * nrows + 0.6), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    labels = [arm.label for arm in arms]
    jitter = np.random.default_rng(0)  # point positions only; the same picture every time
    for ax, metric in zip(axes.ravel(), metrics):
        data = [metric_values(arm.records, metric) for arm in arms]
        positions = [i + 1 for i, d in enumerate(data) if len(d)]
        boxes = ax.boxplot([d for d in data if len(d)], positions=positions, widths=0.6, showfliers=False,
                           patch_artist=True, medianprops={"color": "k"})
        for patch, position in zip(boxes["boxes"], positions):
            patch.set(facecolor=arm_colors[position - 1], alpha=0.35)
        for i, sample in enumerate(data):
            ax.scatter(i + 1 + jitter.uniform(-0.15, 0.15, len(sample)), sample, s=9, color=arm_colors[i], lw=0,
                       zorder=3, alpha=0.8)
        finite = np.concatenate([d for d in data if len(d)])
        if finite.min() > 0 and finite.max() / finite.min() > 100:
            ax.set_yscale("log")
        unit = (info.get(metric) or {}).get("unit") or ("s" if metric.endswith("_s") else "")
        ax.set_title(metric + (f" ({unit})" if unit else ""), fontsize=10)
        ax.set_xticks(range(1, len(arms) + 1))
        long = max(map(len, labels)) * len(labels) > 40
        ax.set_xticklabels(labels, rotation=30 if long else 0, ha="right" if long else "center", fontsize=8)
        ax.set_xlim(0.4, len(arms) + 0.6)
        ax.grid(alpha=0.3, axis="y")
    for ax in axes.ravel()[len(metrics):]:
        ax.set_visible(False)
    what = "Per-run metrics (box: quartiles, whiskers: 1.5 IQR; points: runs)"
    suptitle(fig, title(settings, what, len(records)))
    return save(fig, out_dir, "sweep_boxplots", settings.get("formats", DEFAULT_FORMATS))


def draw_error_curves(arms: list[Arm], out_dir: Path, settings: dict, arm_colors=None) -> list[Path]:
    """One panel per declared error curve: the Monte Carlo RMSE(t) over each arm's runs (solid) and, where the
    problem declares one, the RMS over the runs of their bound (dashed; labelled a bound only where it holds)."""
    from harness.results.montecarlo import curves

    records = [r for arm in arms for r in arm.records]
    declared_curves = declared(records, "error_curves")
    drawn = {name: [(arm, curves(arm, name, spec.get("bound"))) for arm in arms] for name, spec in declared_curves.items()}
    drawn = {name: [(arm, c) for arm, c in found if c is not None] for name, found in drawn.items()}
    drawn = {name: found for name, found in drawn.items() if found}
    if not drawn:
        return []
    arm_colors = arm_colors or colors(len(arms))
    color_of = {id(arm): color for arm, color in zip(arms, arm_colors)}
    fig = new_figure(figsize=(6.2 * len(drawn), 4.3), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(drawn)))
    for ax, (name, found) in zip(axes, drawn.items()):
        spec = declared_curves[name]
        for arm, curve in found:
            color = color_of[id(arm)]
            ax.plot(curve["t"], curve["rmse"], color=color, lw=1.2, label=f"{arm.label} (n={int(curve['n'].iloc[0])})")
            if "bound" in curve.columns:
                ax.plot(curve["t"], curve["bound"], color=color, lw=0.9, ls="--")
        if spec.get("bound"):
            what = "posterior bound" if spec.get("bound_holds") else "bound along the tracks (not a bound here)"
            ax.plot([], [], color="0.4", ls="--", label=f"{spec['bound']}: {what}")
        unit = spec.get("unit") or ""
        ax.set(xlabel="t", ylabel=f"RMSE over runs ({unit})" if unit else "RMSE over runs", title=name)
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    suptitle(fig, title(settings, "Monte Carlo RMSE(t) of the declared error curves", len(records)))
    return save(fig, out_dir, "sweep_rmse", settings.get("formats", DEFAULT_FORMATS))
