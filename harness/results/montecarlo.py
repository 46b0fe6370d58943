"""Monte Carlo statistics of a sweep, computed from its runs' traces: for every error curve a problem declares
(:class:`harness.api.ErrorCurve`), the RMSE over an arm's runs at each time,

    ``RMSE(t) = sqrt(mean over runs of err(t)^2)``,

its summaries over time, and its ratio to the declared bound (``sqrt(mean over runs of bound(t)^2)``: each run's
bound along its own track; the mean squared error is at least the mean of the squared bounds). The summaries are
the candidates for what a publication's "mean and std of the RMSE over N runs" means:

- ``per_run``: the mean and std over runs of each run's RMS error (the per-run metric itself);
- ``mc_time``: the curve's RMS over time (the overall RMSE over runs and times) and its std over time;
- ``mc_mean``: the curve's mean over time and its std over time.
"""

from __future__ import annotations

import numpy as np

from harness.results.arms import Arm
from harness.results.records import declared, run_table

MC_STATISTICS = ("per_run", "mc_time", "mc_mean")
#: the columns :func:`summaries` adds per arm and curve
SUMMARY_COLUMNS = ("n_runs", "mc_time", "mc_time_std", "mc_mean", "bound_rms", "ratio", "ratio_min")


def _trace(record: dict, columns: list[str]):
    table = run_table(record, "trace", columns)
    return table if table is not None and "t" in table.columns else None


def curves(arm: Arm, name: str, bound: str | None):
    """The arm's ``RMSE(t)`` of trace column ``name`` (and the bound's RMS over runs), at the times every run
    with a trace has: a DataFrame ``t, rmse, bound, n``; ``None`` without traces."""
    import pandas as pd

    columns = ["t", name] + ([bound] if bound else [])
    traces = [t for t in (_trace(r, columns) for r in arm.records) if t is not None and name in t.columns]
    if not traces:
        return None
    times = [t["t"].round(9).to_numpy() for t in traces]
    if all(len(t) == len(times[0]) and np.array_equal(t, times[0]) for t in times):
        return _curves_on_one_grid(traces, times[0], name, bound)
    data = pd.concat([t.assign(t=t["t"].round(9)) for t in traces], ignore_index=True)
    grouped = data.groupby("t")
    result = pd.DataFrame({
        "rmse": np.sqrt(grouped[name].apply(lambda v: np.mean(np.square(v)))),
        "n": grouped[name].count(),
    })
    if bound and bound in data.columns:
        result["bound"] = np.sqrt(grouped[bound].apply(lambda v: np.mean(np.square(v))))
    result = result[result["n"] == len(traces)].reset_index()
    return result if len(result) else None


def _root_mean_square_rows(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row, the root mean square of its finite entries (missing ones skipped, as pandas skips them) and
    their count."""
    square = np.square(matrix)
    missing = np.isnan(square)
    count = (~missing).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(np.where(missing, 0.0, square).sum(axis=1) / count), count


def _curves_on_one_grid(traces, t: np.ndarray, name: str, bound: str | None):
    """:func:`curves` when every trace has the same times: one array (times x runs) instead of a group per time."""
    import pandas as pd

    rmse, count = _root_mean_square_rows(np.column_stack([trace[name].to_numpy(float) for trace in traces]))
    result = pd.DataFrame({"t": t, "rmse": rmse, "n": count})
    if bound and all(bound in trace.columns for trace in traces):
        result["bound"] = _root_mean_square_rows(np.column_stack([trace[bound].to_numpy(float) for trace in traces]))[0]
    result = result[result["n"] == len(traces)].reset_index(drop=True)
    return result if len(result) else None


def summaries(arms: list[Arm], records: list[dict]):
    """One row per arm and declared error curve: the arm's key values, ``curve``, ``metric`` (the per-run
    metric it belongs to) and :data:`SUMMARY_COLUMNS` (``ratio`` columns only where the bound holds)."""
    import pandas as pd

    declared_curves = declared(records, "error_curves")
    rows = []
    for arm in arms:
        for name, spec in declared_curves.items():
            curve = curves(arm, name, spec.get("bound"))
            if curve is None:
                continue
            rmse = curve["rmse"].to_numpy()
            row = {**dict(zip(arm.keys, arm.values)), "curve": name, "metric": spec["metric"],
                   "n_runs": int(curve["n"].iloc[0]), "mc_time": float(np.sqrt(np.mean(rmse**2))),
                   "mc_time_std": float(np.std(rmse)), "mc_mean": float(np.mean(rmse))}
            if "bound" in curve.columns:
                bound = curve["bound"].to_numpy()
                row["bound_rms"] = float(np.sqrt(np.mean(bound**2)))
                if spec.get("bound_holds"):
                    positive = bound > 0
                    row["ratio"] = row["mc_time"] / row["bound_rms"]
                    row["ratio_min"] = float(np.min(rmse[positive] / bound[positive])) if positive.any() else np.nan
            rows.append(row)
    keys = list(arms[0].keys) if arms else []
    return pd.DataFrame(rows, columns=[*keys, "curve", "metric", *SUMMARY_COLUMNS])
