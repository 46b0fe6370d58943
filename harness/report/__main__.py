"""``python -m harness.report RESULTS_DIR [--by KEY ...] [--metrics NAME ... | --all] [--out DIR]
[--control ARM] [--stat mean|median] [--reference NAME_OR_FILE] [--alpha A]``

Reads every ``record.json`` under RESULTS_DIR (unreadable or foreign ones are skipped with a warning),
groups the ``ok`` records into arms (default: by problem and optimizer; any flattened config key such as
``problem.theta0`` works; the last key tells the arms apart, the others form strata), compares every arm with
a control arm, and writes ``summary.csv`` and ``summary.tex`` (see docs/report.md).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

from harness.records import read_records
from harness.report import DEFAULT_ALPHA, DEFAULT_BY, write_summary
from harness.report.cells import CELL_STATISTICS
from harness.report.summary import ReportError
from harness.stats import NEGLIGIBLE_A12


def printing_warnings(function, *args, **kwargs):
    """``function(*args, **kwargs)``, its warnings printed to stderr as one line each."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            return function(*args, **kwargs)
        finally:
            for warning in caught:
                print(f"warning: {warning.message}", file=sys.stderr)


def parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m harness.report", description=__doc__.splitlines()[0])
    parser.add_argument("results_dir", type=Path, help="a run, sweep or results directory")
    parser.add_argument(
        "--by", nargs="+", default=list(DEFAULT_BY), metavar="KEY", help="group keys; the last tells the arms apart"
    )
    parser.add_argument("--metrics", nargs="+", metavar="NAME", help="metrics to include (default: the headline ones)")
    parser.add_argument("--all", action="store_true", dest="everything", help="every metric the records have")
    parser.add_argument("--out", type=Path, help="output directory (default: RESULTS_DIR)")
    parser.add_argument(
        "--control", metavar="ARM",
        help="the arm to compare with: a value of the last --by key or a full arm label (default: the first arm)",
    )
    parser.add_argument(
        "--stat", choices=list(CELL_STATISTICS), default="mean", help="LaTeX cells: mean (std) or median (IQR)"
    )
    parser.add_argument(
        "--reference", metavar="NAME_OR_FILE",
        help="reported values beside ours: a reference the records' problem declares, or a CSV file",
    )
    parser.add_argument("--alpha", type=float, default=DEFAULT_ALPHA, help="significance level of the marks")
    parser.add_argument(
        "--negligible", type=float, default=NEGLIGIBLE_A12, metavar="W",
        help="a significant difference is marked only when the runs' A12 lies outside 0.5 +- W (default 0.06; 0: off)",
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if not args.results_dir.exists():
        print(f"error: {args.results_dir}: no such directory", file=sys.stderr)
        return 2
    records = printing_warnings(read_records, args.results_dir)
    if not records:
        print(f"error: no readable record.json under {args.results_dir}", file=sys.stderr)
        return 2
    failed = [r for r in records if r["status"] != "ok"]
    if failed:
        paths = ", ".join(r["path"] for r in failed)
        print(f"note: {len(failed)} failed record(s) left out: {paths}", file=sys.stderr)
    try:
        written = printing_warnings(
            write_summary, records, args.out or args.results_dir, args.by, args.metrics,
            everything=args.everything, control=args.control, stat=args.stat, reference=args.reference,
            alpha=args.alpha, negligible=args.negligible,
        )
    except ReportError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
