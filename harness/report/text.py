"""The summary as a compact plain-text table for the terminal: one row per arm, its number of runs, and per
metric the ``centre (spread)`` cell with the mark against the control; a legend says what the cells and the
marks mean. Grouping keys with one value over all arms are named in the title instead of a column."""

from __future__ import annotations

import pandas as pd

from harness.report.cells import CELL_STATISTICS, metric_cells
from harness.report.compare import test_description
from harness.report.reference import has_reference
from harness.results.arms import value_text

SENSE = {"min": "lower is better", "max": "higher is better"}


def _heading(metric: str, unit: str, direction: str | None) -> str:
    arrow = {"min": " (min)", "max": " (max)"}.get(direction or "", "")
    return f"{metric} [{unit}]{arrow}" if unit else f"{metric}{arrow}"


def legend(summary: pd.DataFrame, stat: str = "mean", bold: bool = False, shared: list[str] | None = None,
           arrows: set[str] | None = None) -> str:
    """What the cells and marks of :func:`to_text` mean (and only what the table shows); ``bold`` for a page
    that shows the best arm per metric in bold (said only where some metric has one); ``shared``: what every
    run has and the table leaves out (``problem zdt1``, ``evaluations per call 1100``); ``arrows``: the
    directions (``min``, ``max``) a page's headers show as arrows."""
    text = CELL_STATISTICS[stat][0].replace("$", "").replace("_", "")  # the caption's words, without LaTeX
    if shared:
        text += f"; every run: {', '.join(shared)}"
    if arrows:
        text += "; " + ", ".join({"min": "↓ lower is better", "max": "↑ higher is better"}[d]
                                 for d in ("min", "max") if d in arrows)
    if bold and has_best(summary, stat):
        text += "; in bold the best arm of a metric where the marks say it differs (marked +, or the control with " \
                "every other arm marked -)"
    marked = summary[summary["mark"] != ""] if "mark" in summary.columns else summary.iloc[:0]
    if len(marked):
        controls = ", ".join(str(c) for c in dict.fromkeys(marked["control"]))
        alpha, negligible = summary.attrs.get("alpha", 0.05), summary.attrs.get("negligible", 0.0)
        practical = f", A12 outside 0.5 +- {negligible:g}" if negligible > 0 else ""
        text += (
            f"; against the control {controls}: + better, - worse, = no significant difference "
            f"({test_description(summary)}, alpha {alpha:g}, Holm-corrected{practical})"
        )
    source = summary.attrs.get("source")
    if source and has_reference(summary):
        text += f"; reference: {source} (-- where it reports none)"
    return text + "."


def has_best(summary: pd.DataFrame, stat: str) -> bool:
    """Whether some metric of ``summary`` has a best arm to bold (:func:`harness.report.cells.bold_rows`: a
    direction, no tie, and marks that say it differs)."""
    directions, by = summary.attrs.get("directions", {}), summary.attrs.get("by")
    parts = [summary[summary["metric"] == m] for m in dict.fromkeys(summary["metric"])]
    return any(metric_cells(part, stat, directions.get(part["metric"].iloc[0]), by)[1] for part in parts)


def to_text(summary: pd.DataFrame, stat: str = "mean") -> str:
    """The terminal table of a :func:`harness.report.build_summary`."""
    by, directions = summary.attrs["by"], summary.attrs["directions"]
    units = summary.attrs.get("units", {})
    metrics = list(dict.fromkeys(summary["metric"]))
    arms = summary.drop_duplicates(subset=by)[by].reset_index(drop=True)
    fixed = [key for key in by[:-1] if arms[key].map(value_text).nunique() == 1]
    shown = [key for key in by if key not in fixed]
    columns: dict[str, list[str]] = {key.rsplit(".", 1)[-1]: [value_text(v) for v in arms[key]] for key in shown}
    first = summary[summary["metric"] == metrics[0]] if metrics else summary.iloc[:0]
    columns["runs"] = [str(int(n)) for n in first["n"]]
    for metric in metrics:
        texts, _, marks = metric_cells(summary[summary["metric"] == metric], stat, directions.get(metric))
        columns[_heading(metric, units.get(metric, ""), directions.get(metric))] = [
            f"{text} {mark}".rstrip() for text, mark in zip(texts, marks)
        ]
    title = ", ".join(f"{key}={value_text(arms[key].iloc[0])}" for key in fixed)
    table = pd.DataFrame(columns).to_string(index=False)
    return "\n".join(filter(None, [title, table, legend(summary, stat)]))
