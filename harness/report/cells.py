"""What a table cell shows, for every output format (LaTeX, terminal, Markdown, HTML): numbers with a
consistent number of significant digits, ``centre (spread)``, the mark against the control, the best arm per
metric by the metric's direction where the marks say it differs, and the metrics every run has the same value of."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from harness.results.arms import value_text

#: ``--stat``: what a table cell shows, as (caption wording, centre column, spread); the spread of the
#: median is the interquartile range q3 - q1
CELL_STATISTICS = {
    "mean": ("Mean (standard deviation) over runs", "mean", lambda rows: rows["std"]),
    "median": ("Median (interquartile range $q_3 - q_1$) over runs", "median", lambda rows: rows["q3"] - rows["q1"]),
    "mc_time": ("For error curves, the Monte Carlo RMSE over runs and time (its standard deviation over time); "
                "other metrics: mean (standard deviation) over runs", "mc_time", lambda rows: rows["mc_time_std"]),
    "mc_mean": ("For error curves, the mean over time of the Monte Carlo RMSE curve (its standard deviation over "
                "time); other metrics: mean (standard deviation) over runs", "mc_mean", lambda rows: rows["mc_time_std"]),
}
DIGITS = 3
MISSING = "--"


def decimals(value: float, digits: int = DIGITS) -> int | None:
    """Decimal places that show ``value`` with ``digits`` significant digits; ``None`` where it is better
    written with an exponent (below 0.001 or from a million on); 0 for whole numbers of any size (counts:
    ``1100000``, never ``1.10e+06``)."""
    magnitude = abs(value)
    if magnitude == 0 or float(value).is_integer() and magnitude < 1e15:
        return 0
    if not 1e-3 <= magnitude < 1e6:
        return None
    return max(digits - 1 - math.floor(math.log10(magnitude)), 0)


def number(value, digits: int = DIGITS, places: int | None = -1) -> str:
    """``value`` as text: whole numbers as integers (``1100``, ``0``), others with ``digits`` significant digits
    (``12.3``, ``0.0123``, ``1.23e-05``); ``places`` forces that many decimals (``None``: the exponent form)."""
    if value is None or not np.isfinite(value):
        return MISSING
    places = decimals(value, digits) if places == -1 else places
    return f"{value:.{digits - 1}e}" if places is None else f"{value:.{places}f}"


def centre_spread(centre: float, spread: float, digits: int = DIGITS) -> str:
    """``centre (spread)``, the spread with the centre's decimals so that both read to the same place."""
    if centre is None or not np.isfinite(centre):
        return MISSING
    places = decimals(centre, digits)
    if spread is None or not np.isfinite(spread):
        return number(centre, digits, places)
    if places is None or (places == 0 and spread != 0 and abs(spread) < 1):
        return f"{number(centre, digits, places)} ({number(spread, digits)})"
    return f"{number(centre, digits, places)} ({number(spread, digits, places)})"


def best_index(centres: np.ndarray, direction: str | None) -> int | None:
    """The position of the best of at least two finite centres by ``direction``; ``None`` without one."""
    centres = np.asarray(centres, dtype=float)
    finite = np.isfinite(centres)
    if direction not in ("min", "max") or finite.sum() < 2:
        return None
    masked = np.where(finite, centres, np.inf if direction == "min" else -np.inf)
    choice = np.argmin(masked) if direction == "min" else np.argmax(masked)
    ties = np.flatnonzero(masked == masked[choice])
    return None if len(ties) == finite.sum() else int(choice)


def metric_cells(
    part: pd.DataFrame, stat: str, direction: str | None, by: list[str] | None = None
) -> tuple[list[str], list[int], list[str]]:
    """For the rows of one metric (one per arm): the cell texts, the positions to bold (:func:`bold_rows`;
    ``by`` the summary's grouping keys) and the marks."""
    _, centre_name, spread_of = CELL_STATISTICS[stat]
    if centre_name not in part.columns or part[centre_name].isna().all():
        _, centre_name, spread_of = CELL_STATISTICS["mean"]  # a metric without a Monte Carlo curve
    centres = part[centre_name].to_numpy(dtype=float)
    spreads = spread_of(part).to_numpy(dtype=float)
    texts = [centre_spread(c, s) for c, s in zip(centres, spreads)]
    marks = [str(m or "") for m in part["mark"]] if "mark" in part.columns else [""] * len(part)
    return texts, bold_rows(part, centres, marks, direction, by), marks


def bold_rows(
    part: pd.DataFrame, centres: np.ndarray, marks: list[str], direction: str | None, by: list[str] | None
) -> list[int]:
    """Where the best arm of a stratum (the keys but the last) differs by the rule behind the marks: the best
    centre by ``direction`` (:func:`best_index`) is bold only if it is an arm marked ``+`` (significantly,
    and not negligibly, better than the control), or the control itself with every other arm of its stratum
    marked ``-``. Where every mark is ``=`` nothing is bold: the order of the centres is no finding."""
    by = list(by or [])
    if direction not in ("min", "max") or not by or "control" not in part.columns:
        return []
    strata = [tuple(map(value_text, row)) for row in part[by[:-1]].itertuples(index=False)]
    names = [value_text(v) for v in part[by[-1]]]
    controls = [str(c or "") for c in part["control"]]
    bold = []
    for stratum in dict.fromkeys(strata):
        rows = [i for i, s in enumerate(strata) if s == stratum]
        best = best_index(centres[rows], direction)
        if best is None:
            continue
        row = rows[best]
        others = [marks[i] for i in rows if i != row]
        is_control = bool(controls[row]) and names[row] == controls[row]
        if marks[row] == "+" or is_control and others and all(m == "-" for m in others):
            bold.append(row)
    return bold


def constant_value(part: pd.DataFrame) -> float | None:
    """The value of a metric (its rows, one per arm) where every run of every arm has that same value
    (``evals_per_call`` = 1100 under a budget); ``None`` where runs differ or an arm has none."""
    if not len(part) or (part["n"] <= 0).any():
        return None
    low, high = part["min"].to_numpy(dtype=float), part["max"].to_numpy(dtype=float)
    if not (np.isfinite(low).all() and (low == high).all() and (low == low[0]).all()):
        return None
    return float(low[0])


def reference_cell(row: pd.Series, stat: str) -> str:
    """The reported value beside ours: ``mean (std)``, or the median (references give no quartiles)."""
    if stat == "median":
        return number(row.get("reference_median", np.nan))
    return centre_spread(row.get("reference_mean", np.nan), row.get("reference_std", np.nan))
