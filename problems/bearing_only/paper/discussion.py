"""The "why our numbers differ from the paper's" section of ``REPRODUCTION.md``, computed from the run's own
records and traces under each reading: nothing here is a constant but the paper's values."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from harness.arms import group_records
from harness.metrics import generational_distance, inverted_generational_distance
from harness.montecarlo import summaries
from problems.bearing_only.paper.reproduction import ok_runs
from problems.bearing_only.paper.scores import reported


def _paper(table: int, group: str, metric: str, statistic: str = "mean") -> float:
    rows = reported()
    row = rows[(rows["table"] == table) & (rows["group"] == group) & (rows["metric"] == metric)
               & (rows["statistic"] == statistic)]
    return float(row["value"].iloc[0]) if len(row) else float("nan")


def _mean(table: pd.DataFrame, metric: str, how: str = "mean", **where) -> float:
    for key, value in where.items():
        column = key.replace("__", ".")
        if not len(table) or column not in table:
            return float("nan")
        table = table[table[column].astype(str) == str(value)]
    if not len(table) or metric not in table:
        return float("nan")
    return float(getattr(pd.to_numeric(table[metric], errors="coerce"), how)())


def statistic_evidence(records: list[dict]) -> dict[str, float]:
    """NCMOGWOA's position error under both statistic readings, and their std/mean ratios."""
    arms = [a for a in group_records(records, ["optimizer"]) if a.values[0] == "ncmogwo"]
    if not arms:
        return {}
    values = np.array([r["metrics"]["pos_rmse"] for r in arms[0].records], dtype=float)
    mc = summaries(arms, records)
    row = mc[mc["metric"] == "pos_rmse"]
    found = {"per_run_mean": float(values.mean()), "per_run_std": float(values.std(ddof=1)) if len(values) > 1 else 0.0}
    if len(row):
        found.update(mc_time=float(row["mc_time"].iloc[0]), mc_time_std=float(row["mc_time_std"].iloc[0]))
    return found


def gd_against_the_ideal(records: list[dict], t: float = 10.0) -> tuple[float, float]:
    """A candidate for the paper's GD scale: GD and IGD (Van Veldhuizen's form) of NCMOGWOA's front at time ``t``
    against the *ideal point* (f1 = 0, f2 = 0: R = R_safe at lambda = +-90 deg) in metres and degrees, as if that
    point were the "true Pareto front"; the mean over runs."""
    gd, igd = [], []
    for record in records:
        if record.get("optimizer") != "ncmogwo":
            continue
        path = Path(record["path"]) / "fronts.csv"
        if not path.exists():
            continue
        fronts = pd.read_csv(path)
        obtained = fronts[(fronts["kind"] == "obtained") & np.isclose(fronts["t"], t)][["f1", "f2_deg"]].to_numpy()
        if len(obtained):
            ideal = np.zeros((1, 2))
            gd.append(generational_distance(obtained, ideal))
            igd.append(inverted_generational_distance(obtained, ideal))
    return (float(np.mean(gd)), float(np.mean(igd))) if gd else (float("nan"), float("nan"))


def discussion_section(out: Path, readings: list[str]) -> str:
    lines = ["## Why our numbers differ from the paper's", "",
             "From this run's records and traces (NCMOGWOA unless stated).", ""]
    paper_mean, paper_std = _paper(5, "ncmogwo", "pos_rmse"), _paper(5, "ncmogwo", "pos_rmse", "std")
    for reading in readings:
        records, table5 = ok_runs(out, reading, "table5")
        if not len(table5):
            continue
        nc = table5[table5["optimizer"] == "ncmogwo"]
        stats = statistic_evidence(records)
        gd_ideal, igd_ideal = gd_against_the_ideal(records)
        lines += [f"### Reading `{reading}`", ""]
        if stats:
            lines.append(
                f"- **The tables' statistic.** Position error per run: mean {stats['per_run_mean']:.1f} m, std "
                f"{stats['per_run_std']:.1f} m (std/mean {stats['per_run_std'] / stats['per_run_mean']:.2f}); as the "
                f"Monte Carlo RMSE curve over time: {stats.get('mc_time', np.nan):.1f} m, std over time "
                f"{stats.get('mc_time_std', np.nan):.1f} m (std/mean "
                f"{stats.get('mc_time_std', np.nan) / stats.get('mc_time', np.nan):.2f}); the paper: {paper_mean:.1f} m "
                f"(std {paper_std:.1f} m, std/mean {paper_std / paper_mean:.2f}).")
        lines.append(
            f"- **Geometry.** Closest approach {_mean(nc, 'min_range', 'median'):.1f} m (median), last 10 s between "
            f"{_mean(nc, 'tail_range_min', 'median'):.1f} and {_mean(nc, 'tail_range_max', 'median'):.1f} m (R_safe "
            f"{_mean(nc, 'problem.r_safe'):.0f} m); control chatter {_mean(nc, 'chatter_v'):.2f} m/s and "
            f"{_mean(nc, 'chatter_omega_deg'):.2f} deg/s per step.")
        lines.append(
            f"- **Bias.** bias_rmse_deg {_mean(nc, 'bias_rmse_deg'):.2f} (paper {_paper(5, 'ncmogwo', 'bias_rmse_deg'):.2f}), "
            f"final bias error {_mean(nc, 'final_bias_err_deg'):.2f} deg (prior `{nc['problem.prior'].iloc[0]}`, EKF "
            f"input `{nc['problem.ekf_input'].iloc[0]}`).")
        lines.append(
            f"- **GD and IGD scale.** Ours against each step's dense-grid reference front (m and rad): GD "
            f"{_mean(nc, 'gd'):.2g}, IGD {_mean(nc, 'igd'):.2g}; the paper: GD {_paper(6, 'ncmogwo', 'gd'):.2f}, IGD "
            f"{_paper(6, 'ncmogwo', 'igd'):.2f}. Measured against the ideal point (f1 = 0 m, f2 = 0 deg) as the "
            f"'true front', at t = 10 s: GD {gd_ideal:.3g}, IGD {igd_ideal:.3g}.")
        lines.append("")
    return "\n".join(lines)
