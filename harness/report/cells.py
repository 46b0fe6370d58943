"""What a table cell shows, for every output format (LaTeX, terminal, Markdown, HTML): numbers with a
consistent number of significant digits, ``centre (spread)``, the mark against the control, and the best arm
per metric by the metric's direction."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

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


def metric_cells(part: pd.DataFrame, stat: str, direction: str | None) -> tuple[list[str], int | None, list[str]]:
    """For the rows of one metric (one per arm): the cell texts, which one is best, and the marks."""
    _, centre_name, spread_of = CELL_STATISTICS[stat]
    if centre_name not in part.columns or part[centre_name].isna().all():
        _, centre_name, spread_of = CELL_STATISTICS["mean"]  # a metric without a Monte Carlo curve
    centres = part[centre_name].to_numpy(dtype=float)
    spreads = spread_of(part).to_numpy(dtype=float)
    texts = [centre_spread(c, s) for c, s in zip(centres, spreads)]
    marks = [str(m or "") for m in part["mark"]] if "mark" in part.columns else [""] * len(part)
    return texts, best_index(centres, direction), marks


def reference_cell(row: pd.Series, stat: str) -> str:
    """The reported value beside ours: ``mean (std)``, or the median (references give no quartiles)."""
    if stat == "median":
        return number(row.get("reference_median", np.nan))
    return centre_spread(row.get("reference_mean", np.nan), row.get("reference_std", np.nan))
