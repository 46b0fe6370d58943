"""The paper's Figure 8 panels, drawn from one run's ``trace.csv`` (angles in degrees there): the run figure
the problem declares (``python -m harness.plot RUN_DIR``).

(a) trajectory with the target, R_safe and R_switch circles and the estimate's path; (b) the estimated target
position; (c) localization error with the posterior CRLB; (d) bias error; (e) speed; (f) turn rate;
(g) bearing and heading; (h) separation angle; (i) CBF rate delta; (j) range; (k) rank of the observability
matrices; (l) condition number. A dotted vertical line marks the first TCM step (the switch at R_switch).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from harness.report.figures import DEFAULT_FORMATS, new_figure, save

PANEL_LETTERS = "abcdefghijkl"


def _wrapped_line(values: np.ndarray) -> np.ndarray:
    """Angles in degrees with NaN breaks where they wrap, so a line plot does not draw the jumps."""
    values = np.asarray(values, dtype=float).copy()
    jumps = np.flatnonzero(np.abs(np.diff(values)) > 180.0)
    values[jumps + 1] = np.nan
    return values


def scene(record: dict) -> tuple[tuple[float, float], float, float]:
    """The target, R_safe and R_switch of a run, from its record's problem config."""
    problem = (record.get("config") or {}).get("problem") or {}
    return (float(problem["target_x"]), float(problem["target_y"])), float(problem["r_safe"]), float(problem["r_switch"])


def draw_range(ax, t, trace: pd.DataFrame, r_safe: float, r_switch: float, title: str) -> None:
    """The true and the planner's range over time with the R_safe and R_switch levels (m)."""
    ax.plot(t, trace["range"], color="C0", label="true")
    ax.plot(t, trace["planner_range"], color="C1", lw=0.8, alpha=0.7, label="planner's R_hat")
    ax.axhline(r_safe, color="k", lw=0.8, label="R_safe")
    ax.axhline(r_switch, color="0.6", lw=0.8, ls="--", label="R_switch")
    ax.set(ylabel="m", title=title)
    ax.legend(fontsize=7)


def draw_figure8(trace: pd.DataFrame, record: dict, title: str | None = None):
    """The twelve Figure 8 panels as a matplotlib figure."""
    target, r_safe, r_switch = scene(record)
    t = trace["t"].to_numpy()
    tcm = np.flatnonzero(trace["chosen_by"].to_numpy() == "tcm")
    t_switch = t[tcm[0]] if len(tcm) else None

    # fixed margins, not layout="tight": the tight layout measures every label before drawing, which was
    # 40% of the figure's time
    fig = new_figure(figsize=(15, 16))
    fig.subplots_adjust(left=0.05, right=0.985, bottom=0.035, top=0.955, wspace=0.22, hspace=0.3)
    ax = dict(zip(PANEL_LETTERS, fig.subplots(4, 3).ravel()))

    a = ax["a"]
    angle = np.linspace(0, 2 * np.pi, 361)
    for radius, style, label in ((r_safe, "-", "R_safe"), (r_switch, "--", "R_switch")):
        circle = (target[0] + radius * np.cos(angle), target[1] + radius * np.sin(angle))
        a.plot(*circle, style, color="0.6", lw=0.8, label=label)
    a.plot(trace["x_u"], trace["y_u"], color="C0", lw=1.2, label="UAV")
    a.plot(trace["x_hat"], trace["y_hat"], color="C3", lw=0.8, alpha=0.8, label="estimate")
    a.plot(*target, "k*", ms=12, label="target")
    a.plot(trace["x_u"].iloc[0], trace["y_u"].iloc[0], "o", color="C0", label="start")
    a.plot(trace["x_u"].iloc[-1], trace["y_u"].iloc[-1], "s", color="C0", ms=5, label="end")
    a.set_aspect("equal", adjustable="datalim")
    a.set(xlabel="x (m)", ylabel="y (m)", title="(a) trajectory")
    a.legend(fontsize=7, loc="best")

    b = ax["b"]
    b.plot(trace["x_hat"], trace["y_hat"], color="C3", lw=0.8)
    b.plot(trace["x_hat"].iloc[0], trace["y_hat"].iloc[0], "o", color="C3", label="first estimate")
    b.plot(trace["x_hat"].iloc[-1], trace["y_hat"].iloc[-1], "s", color="C3", ms=5, label="final estimate")
    b.plot(*target, "k*", ms=12, label="target")
    b.set_aspect("equal", adjustable="datalim")
    b.set(xlabel="x (m)", ylabel="y (m)", title="(b) estimated target position")
    b.legend(fontsize=7)

    c = ax["c"]
    c.plot(t, trace["pos_err"], color="C3", label="|p_hat - p_T|")
    x0 = ((record.get("config") or {}).get("problem") or {}).get("x0", "fixed")
    # the bound is on the Monte Carlo RMSE over first estimates drawn from P0; a fixed one can beat it
    c.plot(t, trace["crlb_pos"], "k--", lw=1, label="posterior CRLB" + ("" if x0 == "random" else " (a bound only for x0=random)"))
    c.set(ylabel="m", title="(c) localization error")
    c.legend(fontsize=7)

    ax["d"].plot(t, trace["bias_err_deg"], color="C3")
    ax["d"].axhline(0, color="0.6", lw=0.8)
    ax["d"].set(ylabel="deg", title="(d) bias error b_hat - b")

    ax["e"].plot(t, trace["v"], color="C0", lw=0.8)
    ax["e"].set(ylabel="m/s", title="(e) speed V")

    ax["f"].plot(t, trace["omega"], color="C0", lw=0.8)
    ax["f"].set(ylabel="deg/s", title="(f) turn rate omega")

    g = ax["g"]
    g.plot(t, _wrapped_line(trace["bearing_true"]), color="C2", label="bearing alpha")
    g.plot(t, _wrapped_line(trace["bearing_meas"]), color="C2", lw=0.3, alpha=0.5, label="measured h")
    g.plot(t, _wrapped_line(trace["theta"]), color="C0", label="heading theta")
    g.set(ylabel="deg", title="(g) bearing and heading", ylim=(-185, 185))
    g.legend(fontsize=7)

    h = ax["h"]
    h.plot(t, trace["separation_angle"], color="C0", label="true")
    h.plot(t, trace["planner_separation"], color="C1", lw=0.5, alpha=0.7, label="planner's")
    for level in (90, -90):
        h.axhline(level, color="0.6", lw=0.8, ls="--")
    h.set(ylabel="deg", title="(h) separation angle lambda", ylim=(-185, 185))
    h.legend(fontsize=7)

    ax["i"].plot(t, trace["delta"], color="C0", lw=0.8)
    ax["i"].set(ylabel="1/s", title="(i) CBF rate delta")

    draw_range(ax["j"], t, trace, r_safe, r_switch, "(j) range R")

    k = ax["k"]
    k.step(t, trace["rank"], where="post", color="C0", label="rank O (2 x 2)")
    if "rank_bias" in trace:
        k.step(t, trace["rank_bias"], where="post", color="C1", ls="--", label="rank O3 (with bias)")
    k.set(ylabel="rank", title="(k) rank of the observability matrix", ylim=(0, 3.5), yticks=[0, 1, 2, 3])
    k.legend(fontsize=7)

    cond = trace["cond"].replace(np.inf, np.nan)
    ax["l"].semilogy(t, cond, color="C0", lw=0.8)
    ax["l"].set(ylabel="cond(O)", title="(l) condition number")

    for letter in PANEL_LETTERS[2:]:
        ax[letter].set_xlabel("t (s)")
        ax[letter].grid(alpha=0.3)
        if t_switch is not None:
            ax[letter].axvline(t_switch, color="0.4", ls=":", lw=1)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def _title(record: dict) -> str:
    metrics = record.get("metrics", {})
    parts = [str(record.get("problem") or "bearing_only")]
    optimizer = record.get("optimizer")
    if isinstance(optimizer, dict):
        optimizer = optimizer.get("name")
    if optimizer:
        parts.append(str(optimizer))
    if "seed" in record:
        parts.append(f"seed {record['seed']}")
    for key, unit in (("pos_rmse", " m"), ("bias_rmse_deg", " deg")):
        if key in metrics:
            parts.append(f"{key} {metrics[key]:.3g}{unit}")
    return ", ".join(parts)


def draw_run(run_dir: Path, out_dir: Path, record: dict, formats=DEFAULT_FORMATS) -> list[Path]:
    """Draw Figure 8 of the run in ``run_dir`` into ``out_dir/figure8.<format>``; returns the paths."""
    trace = pd.read_csv(Path(run_dir) / "trace.csv")
    return save(draw_figure8(trace, record, _title(record)), out_dir, "figure8", formats)
