"""``python -m harness.report RESULTS_DIR [--by KEY ...] [--metrics NAME ...] [--out DIR]``.

Reads every ``record.json`` under RESULTS_DIR (unreadable or foreign ones are skipped with a warning),
groups the ``ok`` records (default: by problem and optimizer; any flattened config key such as
``problem.theta0`` works), and writes

- ``summary.csv``: tidy, one row per group and metric: the group keys, ``metric, n, mean, std, median,
  min, max``;
- ``summary.tex``: a booktabs table, rows are groups, columns metrics as ``mean (std)``, the best value
  of each column in bold where the metric's direction is known (:data:`harness.metrics.DIRECTIONS`).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from harness.metrics import direction
from harness.records import atomic_write_csv, atomic_write_text, read_records, records_table

DEFAULT_BY = ("problem", "optimizer")
STATISTICS = ("n", "mean", "std", "median", "min", "max")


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


def summarize(records: list[dict], by: list[str] | None = None, metrics: list[str] | None = None) -> pd.DataFrame:
    """The tidy summary: group keys, ``metric``, then :data:`STATISTICS`."""
    by = list(by or DEFAULT_BY)
    table = records_table(records)
    table = table[table["status"] == "ok"]
    missing = [key for key in by if key not in table.columns]
    if missing:
        known = ", ".join(sorted(c for c in table.columns if c not in ("path", "error")))
        raise KeyError(f"--by {', '.join(missing)}: no such key in the records (known: {known})")
    metrics = list(metrics or metric_names(records))
    unknown = [m for m in metrics if m not in table.columns]
    if unknown:
        raise KeyError(f"--metrics {', '.join(unknown)}: no such metric (known: {', '.join(metric_names(records))})")
    rows = []
    for keys, group in table.groupby(by, sort=False, dropna=False):
        keys = keys if isinstance(keys, tuple) else (keys,)
        for metric in metrics:
            values = pd.to_numeric(group[metric], errors="coerce").dropna().to_numpy(dtype=float)
            stats = _statistics(values)
            rows.append({**dict(zip(by, keys)), "metric": metric, **stats})
    return pd.DataFrame(rows, columns=[*by, "metric", *STATISTICS])


def _statistics(values: np.ndarray) -> dict[str, float]:
    if len(values) == 0:
        return {"n": 0, **dict.fromkeys(STATISTICS[1:], np.nan)}
    return {
        "n": len(values),
        "mean": float(values.mean()),
        "std": float(values.std(ddof=1)) if len(values) > 1 else 0.0,
        "median": float(np.median(values)),
        "min": float(values.min()),
        "max": float(values.max()),
    }


def latex_escape(text: str) -> str:
    for char, escaped in (("\\", r"\textbackslash{}"), ("_", r"\_"), ("%", r"\%"), ("&", r"\&"), ("#", r"\#")):
        text = text.replace(char, escaped)
    return text


def _format(value: float) -> str:
    if not np.isfinite(value):
        return "--"
    magnitude = abs(value)
    if magnitude != 0 and (magnitude >= 1e5 or magnitude < 1e-3):
        return f"{value:.2e}"
    return f"{value:.4g}" if magnitude < 100 else f"{value:.1f}"


def to_latex(summary: pd.DataFrame, by: list[str], caption: str | None = None) -> str:
    """A booktabs table of ``mean (std)``, groups as rows and metrics as columns, the best in bold."""
    metrics = list(dict.fromkeys(summary["metric"]))
    groups = summary.drop_duplicates(subset=by)[by]
    cells: dict[str, list[str]] = {}
    for metric in metrics:
        part = summary[summary["metric"] == metric].set_index(by)
        means = part["mean"].to_numpy(dtype=float)
        best = _best_index(means, direction(metric))
        column = []
        for i, key in enumerate(part.index):
            text = f"{_format(part['mean'].iloc[i])} ({_format(part['std'].iloc[i])})"
            column.append(rf"\textbf{{{text}}}" if i == best else text)
        cells[metric] = column
    frame = pd.DataFrame({latex_escape(k): groups[k].astype(str).map(latex_escape).to_list() for k in by})
    for metric in metrics:
        frame[latex_escape(metric)] = cells[metric]
    latex = frame.style.hide(axis="index").to_latex(hrules=True, column_format="l" * len(by) + "r" * len(metrics))
    caption = caption or "Mean (standard deviation) over runs; best per column in bold."
    return "\\begin{table}[t]\n\\centering\n\\caption{" + caption + "}\n" + latex + "\\end{table}\n"


def _best_index(means: np.ndarray, sense: str | None) -> int | None:
    finite = np.isfinite(means)
    if sense is None or finite.sum() < 2:
        return None
    masked = np.where(finite, means, np.inf if sense == "min" else -np.inf)
    return int(np.argmin(masked) if sense == "min" else np.argmax(masked))


def write_summary(
    records: list[dict], out_dir: Path, by: list[str] | None = None, metrics: list[str] | None = None
) -> list[Path]:
    """Write ``summary.csv`` and ``summary.tex`` for ``records`` into ``out_dir``; return their paths."""
    by = list(by or DEFAULT_BY)
    summary = summarize(records, by, metrics)
    out_dir = Path(out_dir)
    csv_path, tex_path = out_dir / "summary.csv", out_dir / "summary.tex"
    atomic_write_csv(csv_path, summary)
    atomic_write_text(tex_path, to_latex(summary, by))
    return [csv_path, tex_path]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.report", description=__doc__.splitlines()[0])
    parser.add_argument("results_dir", type=Path, help="a run, sweep or results directory")
    parser.add_argument("--by", nargs="+", default=list(DEFAULT_BY), metavar="KEY", help="group keys")
    parser.add_argument("--metrics", nargs="+", metavar="NAME", help="metrics to include (default: all)")
    parser.add_argument("--out", type=Path, help="output directory (default: RESULTS_DIR)")
    args = parser.parse_args(argv)
    if not args.results_dir.exists():
        print(f"error: {args.results_dir}: no such directory", file=sys.stderr)
        return 2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        records = read_records(args.results_dir)
    for warning in caught:
        print(f"warning: {warning.message}", file=sys.stderr)
    if not records:
        print(f"error: no readable record.json under {args.results_dir}", file=sys.stderr)
        return 2
    failed = [r for r in records if r["status"] != "ok"]
    if failed:
        print(f"note: {len(failed)} failed record(s) left out: " + ", ".join(r["path"] for r in failed), file=sys.stderr)
    try:
        written = write_summary(records, args.out or args.results_dir, args.by, args.metrics)
    except KeyError as err:
        print(f"error: {err.args[0]}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
