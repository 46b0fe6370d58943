"""The "why our numbers differ from the paper's" section of ``REPRODUCTION.md``, computed from the run's own
records and traces under each reading: nothing here is a constant but the paper's values."""

from __future__ import annotations


import numpy as np
import pandas as pd

from harness.results.arms import group_records
from harness.indicators.metrics import generational_distance, inverted_generational_distance
from harness.results.montecarlo import summaries
from harness.results.records import run_table
from problems.bearing_only.paper.runs import StudyRuns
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


def _fronts(records: list[dict]) -> pd.DataFrame:
    """Every run's obtained fronts at the stored times, with its optimizer and seed (f1 in m, f2 in deg)."""
    tables = []
    for record in records:
        table = run_table(record, "fronts")
        if table is not None:
            tables.append(table[table["kind"] == "obtained"].assign(optimizer=record["optimizer"], seed=record["seed"]))
    return pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()


def gd_scale(records: list[dict]) -> pd.DataFrame:
    """Candidates for the paper's GD and IGD scale (Van Veldhuizen's form, f1 in m and f2 in deg), per optimizer
    and stored time (t = 10 s and 50 s, Figure 13), as means over runs of a run's front against

    - ``ideal``: the ideal point (f1 = 0, f2 = 0: R = R_safe at lambda = +-90 deg), taken as the "true front";
    - ``pooled``: the non-dominated set of every optimizer's fronts over every run at that time (Figure 13 pools
      50 runs), taken as the "true front".
    """
    from harness.indicators.dominance import nondominated_mask

    fronts = _fronts(records)
    rows = []
    if fronts.empty:
        return pd.DataFrame(columns=["t", "optimizer", "reference", "gd", "igd"])
    for t, at_t in fronts.groupby("t"):
        points = at_t[["f1", "f2_deg"]].to_numpy()
        references = {"ideal": np.zeros((1, 2)), "pooled": points[nondominated_mask(points)]}
        for (optimizer, _seed), run in at_t.groupby(["optimizer", "seed"]):
            obtained = run[["f1", "f2_deg"]].to_numpy()
            for name, reference in references.items():
                rows.append({"t": t, "optimizer": optimizer, "reference": name,
                             "gd": generational_distance(obtained, reference),
                             "igd": inverted_generational_distance(obtained, reference)})
    return pd.DataFrame(rows).groupby(["t", "optimizer", "reference"], as_index=False)[["gd", "igd"]].mean()


def _gd_lines(records: list[dict]) -> list[str]:
    scale = gd_scale(records)
    if scale.empty:
        return []
    lines = ["", "  | t (s) | reference | " + " | ".join(f"{o} GD / IGD" for o in dict.fromkeys(scale["optimizer"])) + " |",
             "  |---|---|" + "---|" * scale["optimizer"].nunique()]
    for (t, reference), part in scale.groupby(["t", "reference"]):
        part = part.set_index("optimizer")
        cells = [f"{part.at[o, 'gd']:.3g} / {part.at[o, 'igd']:.3g}" for o in dict.fromkeys(scale["optimizer"])]
        lines.append(f"  | {t:g} | {reference} | " + " | ".join(cells) + " |")
    return lines


def discussion_section(runs: StudyRuns, readings: list[str]) -> str:
    lines = ["## Why our numbers differ from the paper's", "",
             "From this run's records and traces (NCMOGWOA unless stated).", ""]
    paper_mean, paper_std = _paper(5, "ncmogwo", "pos_rmse"), _paper(5, "ncmogwo", "pos_rmse", "std")
    for reading in readings:
        records, table5 = runs.ok(reading, "table5")
        if not len(table5):
            continue
        nc = table5[table5["optimizer"] == "ncmogwo"]
        stats = statistic_evidence(records)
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
            f"{_paper(6, 'ncmogwo', 'igd'):.2f}. The paper states neither its true front nor a normalisation; two "
            "candidates, measured on the fronts stored at t = 10 s and 50 s (f1 in m, f2 in deg; means over runs), "
            "against the ideal point or against the non-dominated set pooled over all runs and optimizers:")
        lines += _gd_lines(records) + [""]
    return "\n".join(lines)
