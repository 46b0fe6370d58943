"""The run figure of ``problem=bearing_tracking`` (``python -m harness.plot RUN_DIR``), drawn from ``trace.csv``:
(a) the UAV's and the target's tracks and the estimate; (b) position error, (c) velocity error and (d) bias error
over time against the posterior CRLB; (e) range; (f) speed and turn rate.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from harness.report.figures import DEFAULT_FORMATS, new_figure, save
from problems.bearing_only.figures import draw_range

PANELS = "abcdef"


def draw_tracking(trace: pd.DataFrame, record: dict, title: str | None = None):
    """The six panels as a matplotlib figure."""
    problem = (record.get("config") or {}).get("problem") or {}
    r_safe, r_switch = float(problem.get("r_safe", np.nan)), float(problem.get("r_switch", np.nan))
    t = trace["t"].to_numpy()
    fig = new_figure(figsize=(15, 8.5))
    fig.subplots_adjust(left=0.05, right=0.985, bottom=0.07, top=0.92, wspace=0.25, hspace=0.32)
    ax = dict(zip(PANELS, fig.subplots(2, 3).ravel()))

    a = ax["a"]
    a.plot(trace["x_u"], trace["y_u"], color="C0", lw=1.2, label="UAV")
    a.plot(trace["x_t"], trace["y_t"], color="k", lw=1.2, label="target")
    a.plot(trace["x_hat"], trace["y_hat"], color="C3", lw=0.8, alpha=0.8, label="estimate")
    for column, color in (("x_u", "C0"), ("x_t", "k")):
        y_column = "y" + column[1:]
        a.plot(trace[column].iloc[0], trace[y_column].iloc[0], "o", color=color)
        a.plot(trace[column].iloc[-1], trace[y_column].iloc[-1], "s", color=color, ms=5)
    a.set_aspect("equal", adjustable="datalim")
    a.set(xlabel="x (m)", ylabel="y (m)", title="(a) tracks (o start, s end)")
    a.legend(fontsize=7)

    x0 = problem.get("x0", "random")
    bound_label = "posterior CRLB" + ("" if x0 == "random" else " (a bound only for x0=random)")
    for letter, error, bound, unit, name in (
        ("b", "pos_err", "pcrb_pos", "m", "position error"),
        ("c", "vel_err", "pcrb_vel", "m/s", "velocity error"),
    ):
        ax[letter].semilogy(t, trace[error], color="C3", label="|estimate - truth|")
        ax[letter].semilogy(t, trace[bound], "k--", lw=1, label=bound_label)
        ax[letter].set(ylabel=unit, title=f"({letter}) {name}")
        ax[letter].legend(fontsize=7)

    d = ax["d"]
    d.plot(t, trace["bias_err_deg"], color="C3", label="b_hat - b")
    d.fill_between(t, -trace["pcrb_bias_deg"], trace["pcrb_bias_deg"], color="0.85", label="+- PCRB")
    d.axhline(0, color="0.6", lw=0.8)
    d.set(ylabel="deg", title="(d) bias error")
    d.legend(fontsize=7)

    draw_range(ax["e"], t, trace, r_safe, r_switch, "(e) range to the target")

    f = ax["f"]
    f.plot(t, trace["v"], color="C0", lw=0.8, label="speed V (m/s)")
    f.plot(t, trace["omega"], color="C1", lw=0.8, label="turn rate omega (deg/s)")
    f.set(title="(f) control")
    f.legend(fontsize=7)

    for letter in PANELS[1:]:
        ax[letter].set_xlabel("t (s)")
        ax[letter].grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def _title(record: dict) -> str:
    metrics = record.get("metrics", {})
    optimizer = record.get("optimizer")
    if isinstance(optimizer, dict):
        optimizer = optimizer.get("name")
    parts = [str(record.get("problem") or "bearing_tracking"), str(optimizer or ""), f"seed {record.get('seed', '?')}"]
    parts += [f"{key} {metrics[key]:.3g}" for key in ("pos_rmse", "vel_rmse", "bias_rmse_deg") if key in metrics]
    return ", ".join(part for part in parts if part)


def draw_run(run_dir: Path, out_dir: Path, record: dict, formats=DEFAULT_FORMATS) -> list[Path]:
    """Draw the run in ``run_dir`` into ``out_dir/tracking.<format>``; returns the paths."""
    trace = pd.read_csv(Path(run_dir) / "trace.csv")
    return save(draw_tracking(trace, record, _title(record)), out_dir, "tracking", formats)
