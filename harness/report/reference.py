"""Reference values (what a publication reported) shown beside ours: ``--reference NAME_OR_FILE``.

A reference is a long table with the columns ``group, metric, statistic, value`` (any others are kept and may
be filtered on): ``group`` names an arm by the value of the last grouping key (an optimizer, a mode, a delta:
compared as :func:`harness.results.arms.same_value` does), ``metric`` is one of our metric names and ``statistic`` is
``mean``, ``std`` or ``median``. It is given either by a name a problem declares (:class:`harness.api.Reference`,
carried in every record's declarations) or as the path of a CSV file.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from harness.results.arms import same_value
from harness.results.records import declared
from harness.report.summary import ReportError

REFERENCE_STATISTICS = ("mean", "std", "median")
REFERENCE_COLUMNS = tuple(f"reference_{s}" for s in REFERENCE_STATISTICS)
REQUIRED = ("group", "metric", "statistic", "value")


def load_reference(name_or_file: str, records: list[dict]) -> tuple[pd.DataFrame, str]:
    """The reference table and a description of where it comes from (for captions)."""
    declared_references = declared(records, "references")
    if name_or_file in declared_references:
        spec = declared_references[name_or_file]
        with resources.files(spec["package"]).joinpath(spec["resource"]).open(encoding="utf-8") as handle:
            table = pd.read_csv(handle, dtype={"group": str})
        for column, wanted in (spec.get("where") or {}).items():
            table = table[table[column].map(lambda v, w=wanted: same_value(v, w))]
        source = spec.get("description") or name_or_file
    elif Path(name_or_file).is_file():
        table = pd.read_csv(name_or_file, dtype={"group": str})
        source = Path(name_or_file).name
    else:
        names = ", ".join(declared_references) or "none"
        raise ReportError(f"--reference {name_or_file}: no such file, nor a reference the problems declare ({names})")
    missing = [c for c in REQUIRED if c not in table.columns]
    if missing:
        raise ReportError(f"--reference {name_or_file}: the table has no column {', '.join(missing)}")
    return table, source


def reference_columns(summary: pd.DataFrame, key: str, reference: pd.DataFrame) -> pd.DataFrame:
    """:data:`REFERENCE_COLUMNS` for every row of ``summary``: the reported value for the same metric and arm
    (the value of ``key``, the last grouping key); NaN where the reference has none."""
    rows = []
    for _, row in summary.iterrows():
        matches = reference[(reference["metric"] == row["metric"]) & reference["group"].map(lambda g: same_value(row[key], g))]
        found = {}
        for statistic in REFERENCE_STATISTICS:
            hits = matches.loc[matches["statistic"] == statistic, "value"]
            if len(hits) > 1:
                raise ReportError(
                    f"--reference: {len(hits)} values for {row[key]} {row['metric']} {statistic}; "
                    "choose a reference that gives one (a problem's reference per table, or a filtered file)"
                )
            found[f"reference_{statistic}"] = float(hits.iloc[0]) if len(hits) else np.nan
        rows.append(found)
    return pd.DataFrame(rows, columns=list(REFERENCE_COLUMNS), index=summary.index, dtype=float)


def has_reference(summary: pd.DataFrame, metric: str | None = None) -> bool:
    """Whether ``summary`` carries reference columns with some value (for ``metric`` if given)."""
    if not all(c in summary.columns for c in REFERENCE_COLUMNS):
        return False
    rows = summary if metric is None else summary[summary["metric"] == metric]
    return bool(rows[list(REFERENCE_COLUMNS)].notna().any().any())
