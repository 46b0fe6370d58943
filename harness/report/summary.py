"""Which metrics a table shows, which way each is better, and the descriptive statistics per arm."""

from __future__ import annotations

import numpy as np
import pandas as pd

from harness.results.arms import Arm
from harness.results.records import declared, headline_names, timing_names

STATISTICS = ("n", "mean", "std", "median", "q1", "q3", "min", "max")


class ReportError(KeyError):
    """A key, metric, arm or reference named by the user that the records do not have; ``str()`` is a
    one-line message for the command line."""

    def __str__(self) -> str:
        return str(self.args[0])


def metric_names(records: list[dict]) -> list[str]:
    """Every numeric metric that appears in an ``ok`` record, in first-seen order."""
    names: dict[str, None] = {}
    for record in records:
        if record["status"] != "ok":
            continue
        for name, value in record["metrics"].items():
            if value is None or isinstance(value, (int, float)) and not isinstance(value, bool):
                names.setdefault(name, None)
    return list(names)


def headline_metrics(records: list[dict]) -> list[str]:
    """The metrics the records' problems declare as headline, in declaration order, that some record has (every
    metric of a problem that declares none of its own: :func:`harness.results.records.headline_names`)."""
    return headline_names(declared(records, "metrics"), metric_names(records))


def choose_metrics(records: list[dict], metrics: list[str] | None = None, everything: bool = False) -> list[str]:
    """``metrics`` if given (each must exist, as a metric or a timing), else every metric with ``everything``,
    else the headline metrics (every metric when none is declared)."""
    known = metric_names(records) + timing_names(records)
    if metrics:
        unknown = [m for m in metrics if m not in known]
        if unknown:
            raise ReportError(f"--metrics {', '.join(unknown)}: no such metric (known: {', '.join(known)})")
        return list(metrics)
    if everything:
        return metric_names(records)
    return headline_metrics(records) or metric_names(records)


def directions(records: list[dict], metrics: list[str]) -> dict[str, str | None]:
    """``"min"``, ``"max"`` or ``None`` per metric: as the problem declares it; every timing is a cost."""
    info = declared(records, "metrics")
    timings = set(timing_names(records))
    return {m: (info.get(m) or {}).get("direction") or ("min" if m in timings else None) for m in metrics}


def _timing_unit(name: str) -> str:
    """The unit a timing's name says: ``..._s`` seconds, ``..._ms_...`` milliseconds."""
    parts = name.split("_")
    return "ms" if "ms" in parts[1:] else "s" if len(parts) > 1 and parts[-1] == "s" else ""


def units(records: list[dict], metrics: list[str]) -> dict[str, str]:
    """The unit of each metric as the problem declares it; a timing's from its name (``run_s``, ``..._ms_p95``)."""
    info = declared(records, "metrics")
    return {m: (info.get(m) or {}).get("unit") or _timing_unit(m) for m in metrics}


#: words of metric names a table header writes otherwise (``pos_rmse`` -> "pos. RMSE")
WORDS = {
    "rmse": "RMSE", "gd": "GD", "igd": "IGD", "hv": "HV", "crlb": "CRLB", "cbf": "CBF", "tcm": "TCM", "cpu": "CPU",
    "pos": "pos.", "err": "error", "evals": "evaluations", "plus": "+", "n": "no. of", "min": "min.", "max": "max.",
    "p95": "95th percentile", "cond": "cond.", "norm": "norm.",
}


def readable(name: str, unit: str = "") -> str:
    """A header for a metric that declares no ``label``, from its name: words spelt out, abbreviations in
    capitals, a trailing short unit dropped (the header shows the unit), a time unit read as "time":
    ``bias_rmse_deg`` -> "bias RMSE", ``evals_per_call`` -> "evaluations per call", ``optimizer_ms_median``
    -> "optimizer time median"."""
    words = name.split("_")
    if len(words) > 1 and words[-1] == unit and len(unit) <= 3 and unit not in ("s", "ms"):
        words = words[:-1]  # deg, m: the header's unit says it
    text = " ".join("time" if w == unit and unit in ("s", "ms") else WORDS.get(w, w) for w in words)
    return text.replace(" +", "+")


def labels(records: list[dict], metrics: list[str]) -> dict[str, str]:
    """The header of each metric: the ``label`` some record's problem declares (``MetricInfo.label``), else
    :func:`readable` of its name."""
    declared_labels: dict[str, str] = {}
    for record in records:
        for name, info in ((record.get("declarations") or {}).get("metrics") or {}).items():
            if isinstance(info, dict) and info.get("label"):
                declared_labels[name] = info["label"]
    unit = units(records, metrics)
    return {m: declared_labels.get(m) or readable(m, unit[m]) for m in metrics}


def values(table: pd.DataFrame, arm: Arm, metric: str) -> np.ndarray:
    """The arm's values of ``metric`` in seed order (NaN where a run lacks it)."""
    if metric not in table.columns:
        return np.full(len(arm.indices), np.nan)
    return pd.to_numeric(table[metric].iloc[arm.indices], errors="coerce").to_numpy(dtype=float)


def describe(table: pd.DataFrame, arms: list[Arm], metrics: list[str]) -> pd.DataFrame:
    """One row per arm and metric: the arm's key values, ``metric``, then :data:`STATISTICS`."""
    keys = list(arms[0].keys) if arms else []
    rows = [
        {**dict(zip(keys, arm.values)), "metric": metric, **statistics(values(table, arm, metric))}
        for arm in arms
        for metric in metrics
    ]
    return pd.DataFrame(rows, columns=[*keys, "metric", *STATISTICS])


def statistics(sample: np.ndarray) -> dict[str, float]:
    sample = sample[~np.isnan(sample)]
    if len(sample) == 0:
        return {"n": 0, **dict.fromkeys(STATISTICS[1:], np.nan)}
    q1, median, q3 = np.percentile(sample, [25, 50, 75])
    return {
        "n": len(sample),
        "mean": float(sample.mean()),
        "std": float(sample.std(ddof=1)) if len(sample) > 1 else 0.0,
        "median": float(median),
        "q1": float(q1),
        "q3": float(q3),
        "min": float(sample.min()),
        "max": float(sample.max()),
    }
