"""How close a set of our runs comes to what the paper reports: in numbers and in behaviour.

Numbers: the mean of ``|ln(ours / paper)|`` over the reported cells (means and standard deviations of
Tables 2, 3 and 5) that our runs cover, under each reading of the tables' statistic
(:data:`harness.results.montecarlo.MC_STATISTICS`: ``per_run``, ``mc_time``); 0 is a perfect match, 0.1 is about 10 %
off on average. Table 6's GD and IGD are on another scale (docs/readings.md), so only the order of its arms is
compared (Kendall's tau with the paper's order).

Behaviour, each a share of runs or a yes/no:

- Figure 8: the closest approach within 10 % of R_safe and the last 10 s inside R_safe +- 10 %;
- Figure 11: the orbit direction by theta0 (counter-clockwise below 45 deg, clockwise above);
- Table 2: the closed loop has the lower position error; Table 3: the error grows with delta.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from harness.results.arms import Arm, group_records, same_value
from harness.results.montecarlo import summaries

REPORTED = Path(__file__).with_name("reported-results.csv")
#: per experiment: the table, the key whose values are the paper's groups, the metrics compared in numbers
EXPERIMENTS = {
    "table2": (2, "problem.mode", ("pos_rmse",)),
    "table3": (3, "problem.delta", ("pos_rmse",)),
    "table5": (5, "optimizer", ("pos_rmse", "bias_rmse_deg")),
}
#: Table 6's order of the paper's four optimizers, best first, by GD and by IGD
TABLE6_ORDER = {"gd": ("ncmogwo", "sqp", "mopso", "moaoa"), "igd": ("ncmogwo", "sqp", "mopso", "moaoa")}
STATISTIC_READINGS = ("per_run", "mc_time")
TOLERANCE = 0.10  # Figure 8: within 10 % of R_safe


def reported() -> pd.DataFrame:
    return pd.read_csv(REPORTED, dtype={"group": str})


def ours(arms: list[Arm], records: list[dict], statistic: str) -> pd.DataFrame:
    """Per arm and metric our ``mean`` and ``std`` under a statistic reading: ``per_run`` (over the runs'
    metrics) or ``mc_time`` (the Monte Carlo RMSE curve's RMS and std over time)."""
    rows = []
    if statistic == "per_run":
        for arm in arms:
            for metric in ("pos_rmse", "bias_rmse_deg"):
                values = np.array([r["metrics"].get(metric, np.nan) for r in arm.records], dtype=float)
                values = values[np.isfinite(values)]
                if len(values) > 1:
                    rows.append({"arm": arm.values[-1], "metric": metric, "mean": values.mean(), "std": values.std(ddof=1)})
        return pd.DataFrame(rows, columns=["arm", "metric", "mean", "std"])
    mc = summaries(arms, records)
    if not len(mc):
        return pd.DataFrame(columns=["arm", "metric", "mean", "std"])
    return pd.DataFrame({"arm": mc[arms[0].keys[-1]], "metric": mc["metric"], "mean": mc[statistic],
                         "std": mc["mc_time_std"]})


def log_ratios(experiment: str, records: list[dict], statistic: str) -> list[float]:
    """``ln(ours / paper)`` for every cell of the experiment's table that our records cover."""
    table, key, metrics = EXPERIMENTS[experiment]
    arms = group_records(records, [key])
    if not arms:
        return []
    values = ours(arms, records, statistic)
    paper = reported()
    paper = paper[(paper["table"] == table) & paper["metric"].isin(metrics)]
    found = []
    for _, cell in paper.iterrows():
        if cell["statistic"] not in ("mean", "std"):
            continue
        match = values[(values["metric"] == cell["metric"]) & values["arm"].map(lambda a: same_value(a, cell["group"]))]
        if len(match) and match[cell["statistic"]].iloc[0] > 0:
            found.append(float(np.log(match[cell["statistic"]].iloc[0] / cell["value"])))
    return found


def numbers_distance(by_experiment: dict[str, list[dict]], statistic: str) -> tuple[float, int]:
    """The mean ``|ln(ours / paper)|`` over every covered cell of the given experiments, and the cell count."""
    cells = [abs(r) for name, records in by_experiment.items() if name in EXPERIMENTS
             for r in log_ratios(name, records, statistic)]
    return (float(np.mean(cells)) if cells else float("nan")), len(cells)


def _metric(records: list[dict], name: str) -> np.ndarray:
    return np.array([r["metrics"].get(name, np.nan) for r in records], dtype=float)


def figure8_share(records: list[dict]) -> float:
    """The share of runs whose closest approach is within 10 % of R_safe and whose last 10 s stay inside
    R_safe +- 10 %."""
    if not records:
        return float("nan")
    r_safe = np.array([r["config"]["problem"]["r_safe"] for r in records], dtype=float)
    low, high = r_safe * (1 - TOLERANCE), r_safe * (1 + TOLERANCE)
    closest, tail_low, tail_high = (_metric(records, m) for m in ("min_range", "tail_range_min", "tail_range_max"))
    return float(np.mean((closest >= low) & (closest <= high) & (tail_low >= low) & (tail_high <= high)))


def figure11_share(records: list[dict]) -> float:
    """The share of runs off 45 deg whose last 10 s orbit in the paper's direction: separation angle and turn
    rate positive (counter-clockwise) below 45 deg, negative above."""
    off = [r for r in records if not same_value(r["config"]["problem"]["theta0"], 45)]
    if not off:
        return float("nan")
    side = np.array([1.0 if r["config"]["problem"]["theta0"] < 45 else -1.0 for r in off])
    agree = (np.sign(_metric(off, "tail_separation_deg")) == side) & (np.sign(_metric(off, "tail_omega_deg")) == side)
    return float(np.mean(agree))


def mean_by(records: list[dict], key: str, value, metric: str = "pos_rmse") -> float:
    arms = [arm for arm in group_records(records, [key]) if same_value(arm.values[0], value)]
    return float(np.nanmean(_metric(arms[0].records, metric))) if arms else float("nan")


def closed_beats_open(records: list[dict]) -> float:
    """1 when the closed loop's mean position error is the lower, 0 when not, NaN without both modes."""
    closed, open_ = mean_by(records, "problem.mode", "closed"), mean_by(records, "problem.mode", "open")
    return float("nan") if np.isnan(closed) or np.isnan(open_) else float(closed < open_)


def delta_order(records: list[dict]) -> float:
    """1 when the mean position error grows with delta over 0.06, 0.08, 0.10 (Table 3), else 0."""
    means = [mean_by(records, "problem.delta", d) for d in (0.06, 0.08, 0.10)]
    return float("nan") if np.isnan(means).any() else float(means[0] < means[1] < means[2])


def table6_tau(records: list[dict]) -> float:
    """Kendall's tau between our order of the paper's four optimizers by mean GD and IGD and the paper's (the
    mean of the two taus; 1 is the paper's order)."""
    from scipy.stats import kendalltau

    taus = []
    for metric, order in TABLE6_ORDER.items():
        means = [mean_by(records, "optimizer", name, metric) for name in order]
        if not np.isnan(means).any():
            taus.append(kendalltau(range(len(order)), means).statistic)
    return float(np.mean(taus)) if taus else float("nan")
