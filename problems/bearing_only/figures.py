"""The paper's Figure 8 panels, drawn from one run's ``trace.csv`` (angles in degrees there), and Figure 4.

(a) trajectory with the target, R_safe and R_switch circles and the estimate's path; (b) the estimated target
position; (c) localization error with the posterior CRLB; (d) bias error; (e) speed; (f) turn rate;
(g) bearing and heading; (h) separation angle; (i) CBF rate delta; (j) range; (k) rank of the observability
matrices; (l) condition number. A dotted vertical line marks the first TCM step (the switch at R_switch).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

PANEL_LETTERS = "abcdefghijkl"


def _wrapped_line(values: np.ndarray) -> np.ndarray:
    """Angles in degrees with NaN breaks where they wrap, so a line plot does not draw the jumps."""
    values = np.asarray(values, dtype=float).copy()
    jumps = np.flatnonzero(np.abs(np.diff(values)) > 180.0)
    values[jumps + 1] = np.nan
    return values


def _problem_value(record: dict, key: str, default: float) -> float:
    """A problem parameter from the record's config, wherever the runner put it, else the default."""
    for container in (record.get("config", {}).get("problem", {}), record.get("problem", {}), record):
        if isinstance(container, dict) and key in container and container[key] is not None:
            return float(container[key])
    return default


def draw_figure8(trace: pd.DataFrame, record: dict | None = None, title: str | None = None):
    """The twelve Figure 8 panels as a matplotlib figure."""
    record = record or {}
    target = (_problem_value(record, "target_x", 500.0), _problem_value(record, "target_y", 500.0))
    r_safe = _problem_value(record, "r_safe", 50.0)
    r_switch = _problem_value(record, "r_switch", 300.0)
    t = trace["t"].to_numpy()
    tcm = np.flatnonzero(trace["chosen_by"].to_numpy() == "tcm")
    t_switch = t[tcm[0]] if len(tcm) else None

    fig, axes = plt.subplots(4, 3, figsize=(15, 16))
    ax = dict(zip(PANEL_LETTERS, axes.ravel()))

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
    c.plot(t, trace["crlb_pos"], "k--", lw=1, label="posterior CRLB")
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

    j = ax["j"]
    j.plot(t, trace["range"], color="C0", label="true")
    j.plot(t, trace["planner_range"], color="C1", lw=0.8, alpha=0.7, label="planner's R_hat")
    j.axhline(r_safe, color="k", lw=0.8, label="R_safe")
    j.axhline(r_switch, color="0.6", lw=0.8, ls="--", label="R_switch")
    j.set(ylabel="m", title="(j) range R")
    j.legend(fontsize=7)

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
    fig.tight_layout()
    return fig


def _title(record: dict) -> str:
    metrics = record.get("metrics", {})
    parts = [str(record.get("problem_name") or "bearing_only")]
    optimizer = record.get("optimizer")
    if isinstance(optimizer, dict):
        optimizer = optimizer.get("name")
    if optimizer:
        parts.append(str(optimizer))
    if "seed" in record:
        parts.append(f"seed {record['seed']}")
    for key, unit in (("pos_rmse", " m"), ("bias_rmse_deg", " deg"), ("efficiency", "")):
        if key in metrics:
            parts.append(f"{key} {metrics[key]:.3g}{unit}")
    return ", ".join(parts)


def draw_run(run_dir: Path, out_dir: Path | None = None, record: dict | None = None) -> list[Path]:
    """Draw Figure 8 of the run in ``run_dir`` into ``figure8.png`` and ``figure8.pdf``; returns the paths."""
    run_dir = Path(run_dir)
    out_dir = Path(out_dir) if out_dir else run_dir
    out_dir.mkdir(parents=True, exist_ok=True)
    trace = pd.read_csv(run_dir / "trace.csv")
    fig = draw_figure8(trace, record, _title(record or {}))
    paths = [out_dir / "figure8.png", out_dir / "figure8.pdf"]
    fig.savefig(paths[0], dpi=110)
    fig.savefig(paths[1])
    plt.close(fig)
    return paths


# --- Figure 4: 1/cond(O) over R/V and the separation angle ---------------------------------------------

#: R/V and lambda grids of Figure 4: (a) the paper's view, linear R/V around 1; (b) log R/V up to the values
#: of an episode (R from R_safe = 50 m to about 700 m, V from 5 to 30 m/s: R/V from 1.7 to 140)
HEATMAP_RV_LINEAR = (0.0, 5.0)
HEATMAP_RV_LOG = (0.01, 1000.0)
HEATMAP_EPISODE_RV = (50.0 / 30.0, 700.0 / 5.0)


def inverse_condition(range_over_speed, separation_deg) -> np.ndarray:
    """``c = 1 / cond(O)`` at ``R/V`` and ``lambda`` (deg); cond depends on R and V only through R/V, so this is
    :func:`~problems.bearing_only.observability.condition_number` at ``V = 1``; 0 where O is singular."""
    from .observability import condition_number

    rv = np.asarray(range_over_speed, dtype=float)
    cond = condition_number(rv, np.deg2rad(np.asarray(separation_deg, dtype=float)), 1.0)
    with np.errstate(divide="ignore"):
        return np.where(np.isfinite(cond), 1.0 / cond, 0.0)


def draw_heatmap(out_dir: Path, n: int = 401) -> list[Path]:
    """Figure 4 into ``fig4_heatmap.png`` and ``.pdf``: (a) linear R/V in [0, 5], (b) logarithmic R/V with the
    band of an episode marked; contours at c = 0.1, 0.25, 0.5, 0.75."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    lam = np.linspace(-180.0, 180.0, n)
    grids = (
        np.linspace(*HEATMAP_RV_LINEAR, n)[1:],
        np.geomspace(*HEATMAP_RV_LOG, n),
    )
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2), constrained_layout=True)
    for ax, rv, log, title in zip(axes, grids, (False, True), ("(a) R/V from 0 to 5", "(b) R/V on a log axis")):
        c = inverse_condition(rv[None, :], lam[:, None])
        mesh = ax.pcolormesh(rv, lam, c, cmap="viridis", vmin=0.0, vmax=1.0, shading="auto", rasterized=True)
        lines = ax.contour(rv, lam, c, levels=[0.1, 0.25, 0.5, 0.75], colors="w", linewidths=0.6)
        ax.clabel(lines, fontsize=7, fmt="%g")
        ax.plot([1.0, 1.0], [90.0, -90.0], "r+", ms=10, mew=1.5, ls="none", label="c = 1: R/V = 1, lambda = +-90 deg")
        if log:
            ax.set_xscale("log")
            for x in HEATMAP_EPISODE_RV:
                ax.axvline(x, color="w", ls="--", lw=1.0)
            ax.text(np.sqrt(np.prod(HEATMAP_EPISODE_RV)), 0, "R/V of an episode\n(R 50-700 m,\nV 5-30 m/s)",
                    color="w", ha="center", va="center", fontsize=8)
        ax.set(xlabel="R / V (s)", ylabel="separation angle lambda (deg)", title=title, yticks=range(-180, 181, 45))
        ax.legend(fontsize=8, loc="lower right")
    fig.colorbar(mesh, ax=axes, label="c = 1 / cond(O)", shrink=0.9, pad=0.015)
    fig.suptitle("Figure 4: inverse condition number of the observability matrix O (closed form, eq. 30 with the "
                 "square root)", fontsize=10)
    paths = [out_dir / "fig4_heatmap.png", out_dir / "fig4_heatmap.pdf"]
    fig.savefig(paths[0], dpi=110)
    fig.savefig(paths[1], dpi=150)
    plt.close(fig)
    return paths
