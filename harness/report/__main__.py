"""``python -m harness.report RESULTS_DIR [--against PART [--all-seeds]] [--by KEY ...] [--metrics NAME ... | --all]
[--out DIR] [--control ARM] [--stat STAT] [--reference NAME_OR_FILE] [--alpha A] [--negligible W] [--html]
[--ranks [--block problem|problem-seed] [--nemenyi] [--rope W]] [--export ioh DIR]``

Reads every ``record.json`` under RESULTS_DIR (unreadable or foreign ones are skipped with a warning), or the
runs of an archive part when RESULTS_DIR names one (``default/table5``, see ``python -m harness.archive list``);
with ``--against PART`` joins the archived arms of PART at the same seeds (refused, naming the difference, when
RESULTS_DIR ran another problem);
groups the ``ok`` records into arms (default: as the sweep's ``multirun.yaml`` report settings say, else by
problem and optimizer; any flattened config key such as
``problem.theta0`` works; the last key tells the arms apart, the others form strata), compares every arm with
a control arm, prints a compact table of it, and writes ``summary.csv`` and ``summary.tex`` (with ``--html``
also ``report.html``; see docs/report.md). With ``--ranks`` it also ranks the arms across the problems the
folder spans (average ranks, Friedman, pairwise signed-rank with Holm, cliques, ``ranks.csv``,
``ranks_pairs.csv`` and the critical-difference diagram ``ranks_cd.png``; docs/report.md, "Rankings across
problems").
With ``--export ioh DIR`` it also writes the runs' anytime curves in the IOHprofiler format (docs/anytime.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.results.archive import ArchiveError
from harness.results.records import warnings_as_lines
from harness.report import DEFAULT_ALPHA, DEFAULT_BY, build_summary, ranks, to_text, write_tables
from harness.report.cells import CELL_STATISTICS
from harness.report.summary import ReportError
from harness.results.resultset import against, load
from harness.indicators.stats import NEGLIGIBLE_A12


def parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m harness.report", description=__doc__.splitlines()[0])
    parser.add_argument("results_dir", help="a run, sweep or results directory, or an archive part")
    parser.add_argument("--against", metavar="PART",
                        help="compare with the archived arms of this part (python -m harness.archive list), seed by seed")
    parser.add_argument("--all-seeds", action="store_true",
                        help="with --against: every archived seed, not only those RESULTS_DIR has")
    parser.add_argument("--archive", type=Path, help="the archive folder (default: results/archive)")
    parser.add_argument(
        "--by", nargs="+", metavar="KEY",
        help="group keys; the last tells the arms apart (default: the sweep's report.by, else problem optimizer)",
    )
    parser.add_argument("--metrics", nargs="+", metavar="NAME", help="metrics to include (default: the headline ones)")
    parser.add_argument("--all", action="store_true", dest="everything", help="every metric the records have")
    parser.add_argument("--out", type=Path,
                        help="output directory (default: RESULTS_DIR; for an archive part results/report/PART)")
    parser.add_argument(
        "--control", metavar="ARM",
        help="the arm to compare with: a value of the last --by key or a full arm label (default: the first arm)",
    )
    parser.add_argument(
        "--stat", choices=list(CELL_STATISTICS), default="mean",
        help="table cells: mean (std), median (IQR), or for error curves the Monte Carlo RMSE over runs and time "
             "(mc_time) or the curve's mean over time (mc_mean), each with its std over time"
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
    parser.add_argument(
        "--html", action="store_true",
        help="also write report.html: the tables, the figures and the study's claims in one self-contained page",
    )
    parser.add_argument(
        "--export", nargs=2, metavar=("FORMAT", "DIR"),
        help="also write the runs' anytime curves in FORMAT into DIR (ioh: the IOHprofiler format that "
             "IOHinspector and IOHanalyzer read; docs/anytime.md)",
    )
    group = parser.add_argument_group("rankings across problems (docs/report.md)")
    group.add_argument("--ranks", action="store_true",
                       help="rank the arms (the last --by key) over the problems, on the first metric with a direction")
    group.add_argument("--block", choices=list(ranks.BLOCKS),
                       help="the blocking unit: each problem (the arms' means over seeds; the default) or each "
                            "(problem, seed) pair")
    group.add_argument("--nemenyi", action="store_true", help="also the Nemenyi critical distance, on the diagram")
    group.add_argument("--rope", type=float, metavar="W",
                       help="also the Bayesian signed-rank test with a region of practical equivalence +- W "
                            "(in the metric's unit)")
    return parser


def main(argv: list[str] | None = None) -> int:
    command = parser()
    args = command.parse_args(argv)
    if not args.ranks and (args.block or args.nemenyi or args.rope is not None):
        command.error("--block, --nemenyi and --rope go with --ranks")
    args.block = args.block or "problem"
    if args.export and args.export[0] not in ("ioh",):
        command.error(f"--export {args.export[0]}: no such format (choose from ioh)")
    try:
        results = warnings_as_lines(load, args.results_dir, args.archive)
        if args.against:
            results = against(results, args.against, args.archive, args.all_seeds)
    except ArchiveError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    records = results.records
    if not records:
        print(f"error: no readable record.json under {args.results_dir}", file=sys.stderr)
        return 2
    failed = [r for r in records if r["status"] != "ok"]
    if failed:
        paths = ", ".join(r["path"] for r in failed)
        print(f"note: {len(failed)} failed record(s) left out: {paths}", file=sys.stderr)
    for note in results.notes:
        print(f"note: {note}", file=sys.stderr)
    out = args.out or (Path("results") / "report" / results.name if results.part else results.path)
    settings = results.settings  # a sweep's own report settings are the defaults
    if not (args.metrics or args.everything):
        args.metrics = settings.get("metrics") or None
    args.by = args.by or settings.get("by") or list(DEFAULT_BY)
    args.control = args.control if args.control is not None else settings.get("control")
    args.reference = args.reference or settings.get("reference")
    try:
        summary = warnings_as_lines(
            build_summary, records, args.by, args.metrics, everything=args.everything, control=args.control,
            reference=args.reference, alpha=args.alpha, negligible=args.negligible,
        )
        ranking = _ranking(records, args) if args.ranks else None
        Path(out).mkdir(parents=True, exist_ok=True)
        written = write_tables(summary, out, stat=args.stat)
        if ranking is not None:
            written += ranks.write_ranks(ranking, out)
        if args.export:
            from harness.report.ioh import export_ioh

            exported = export_ioh(_arms(records, summary), Path(args.export[1]))
            if not exported:
                raise ReportError(f"--export {args.export[0]}: no run under {args.results_dir} has anytime data")
            written += exported
        if args.html:
            from harness.report.html import write_html

            written.append(warnings_as_lines(write_html, records, summary, out, args.stat, results, ranking=ranking))
    except ReportError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for note in summary.attrs.get("notes", []) + (ranking.notes if ranking is not None else []):
        print(f"note: {note}", file=sys.stderr)
    print(to_text(summary, args.stat))
    if len(summary.attrs.get("anytime", ())):
        from harness.report import anytime

        print(f"\n{anytime.to_text(summary.attrs['anytime'])}")
    if ranking is not None:
        print(f"\n{ranks.to_text(ranking)}\n")
    for path in written:
        print(path)
    return 0


def _arms(records: list[dict], summary):
    """The summary's arms (its grouping keys, a config split included)."""
    from harness.results.arms import group_records

    return group_records(records, summary.attrs["by"])


def _ranking(records: list[dict], args):
    """The rankings ``--ranks`` asks for: the arms of the last ``--by`` key, on the first of ``--metrics`` with a
    direction (default: the first such headline metric)."""
    metric = ranks.ranking_metric([r for r in records if r["status"] == "ok"], args.metrics)
    return ranks.build_ranking(records, metric, args.by[-1], args.block, args.alpha, args.nemenyi, args.rope)


if __name__ == "__main__":
    import signal

    if hasattr(signal, "SIGPIPE"):  # `... | head` ends the listing quietly, as it does any Unix tool's
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.exit(main())
