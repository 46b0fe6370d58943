"""Summary tables of runs: statistics per arm and metric, tests against a control arm, CSV and LaTeX.

One job a module: :mod:`harness.results.arms` groups the records into arms; :mod:`.summary` chooses the metrics and
describes them; :mod:`.compare` tests every arm against the control; :mod:`.reference` puts reported values
beside ours; :mod:`.cells` formats numbers; :mod:`.latex` writes ``summary.tex``; :mod:`.__main__` is the
command line (``python -m harness.report``). This module puts them together:

- ``summary.csv``: tidy, one row per arm and metric: the grouping keys, ``metric``, the statistics
  (:data:`~.summary.STATISTICS`), ``control`` and the comparison with it (:data:`~.compare.COMPARISONS`,
  empty on the control's own rows), and with a reference the reported values
  (:data:`~.reference.REFERENCE_COLUMNS`);
- ``summary.tex``: the same as a booktabs table for a paper's ``\\input`` (:func:`.latex.to_latex`: readable
  headers with units, what every run shares in the caption, a ``\\label``, fitted to an article's width);
- ``montecarlo.csv``: where the problem declares error curves, their Monte Carlo statistics per arm
  (:mod:`harness.results.montecarlo`); the summary's rows of the curves' metrics carry ``mc_time``, ``mc_time_std``
  and ``mc_mean``, which ``--stat mc_time`` or ``--stat mc_mean`` shows in the cells;
- ``anytime_curves.csv``: where runs carry anytime data (:mod:`harness.report.anytime`), each arm's anytime curves
  (the median HV ratio and normalised IGD+ over runs at each checkpoint of a call's budget, their quartiles);
- on the terminal, a compact table of the same cells (:func:`.text.to_text`);
- with ``--html``, one self-contained page of the tables, figures and claims (:mod:`.html`).

Records of different configs never pool into one arm: the keys they differ in are added to the grouping
(:func:`split_by_config`), and ``attrs["notes"]`` says so in one line.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from harness.report.anytime import arm_curves
from harness.results.arms import clashing_keys, config_row, group_records, value_text
from harness.results.montecarlo import summaries
from harness.results.records import atomic_write_csv, atomic_write_text, records_table
from harness.report.cells import CELL_STATISTICS
from harness.report.compare import COMPARISONS, compare_family, compare_with_control
from harness.report.latex import default_label, to_latex
from harness.report.reference import REFERENCE_COLUMNS, load_reference, reference_columns
from harness.report.summary import STATISTICS, ReportError, choose_metrics, describe, directions, labels, units
from harness.report.text import to_text
from harness.indicators.stats import NEGLIGIBLE_A12

DEFAULT_BY = ("problem", "optimizer")
#: the Monte Carlo statistics a summary row of an error curve's metric carries
MC_COLUMNS = ("mc_time", "mc_time_std", "mc_mean")
DEFAULT_ALPHA = 0.05
#: the anytime curves per arm and checkpoint (harness.report.anytime.arm_curves), where any run has them
ANYTIME_FILE = "anytime_curves.csv"

__all__ = [
    "COMPARISONS", "DEFAULT_ALPHA", "DEFAULT_BY", "REFERENCE_COLUMNS", "STATISTICS", "ReportError",
    "build_summary", "compare_family", "split_by_config", "summarize", "to_latex", "to_text", "write_summary",
    "write_tables",
]


def _grouped(records: list[dict], by: list[str]):
    try:
        return group_records(records, by)
    except KeyError as err:
        raise ReportError(f"--by {err.args[0]}") from None


def split_by_config(records: list[dict], by: list[str]) -> tuple[list[str], list[str]]:
    """``by`` with the keys added that records of one arm differ in, and the note that says so (empty when
    nothing was added). They go before the last key, so that the arms are still told apart by it, unless that
    key has one value only: then they tell the arms apart."""
    extra = clashing_keys(records, by)
    if not extra:
        return by, []
    last = {value_text(config_row(r).get(by[-1])) for r in records if r.get("status") == "ok"}
    split = [*by, *extra] if len(last) == 1 else [*by[:-1], *extra, by[-1]]
    note = (
        f"records of different configs share an arm (they differ in {', '.join(extra)}): "
        f"split by it, as --by {' '.join(split)}"
    )
    return split, [note]


def summarize(records: list[dict], by: list[str] | None = None, metrics: list[str] | None = None) -> pd.DataFrame:
    """The descriptive part of the summary: grouping keys, ``metric``, then the statistics."""
    by = list(by or DEFAULT_BY)
    return describe(records_table(records), _grouped(records, by), choose_metrics(records, metrics))


def build_summary(
    records: list[dict],
    by: list[str] | None = None,
    metrics: list[str] | None = None,
    *,
    everything: bool = False,
    control: str | None = None,
    reference: str | None = None,
    alpha: float = DEFAULT_ALPHA,
    negligible: float = NEGLIGIBLE_A12,
) -> pd.DataFrame:
    """The whole summary: statistics, the comparison with ``control`` (default: the first arm), and the
    values of ``reference`` (a declared name or a CSV file) beside ours.

    ``metrics`` default to the headline metrics the problems declare (every metric with ``everything``).
    A mark needs the Holm-corrected test at ``alpha`` and, with ``negligible > 0``, an unpaired A12 outside
    ``0.5 +- negligible`` (0 turns the practical rule off). ``attrs`` says how the summary was made, for every
    writer: ``by`` (with any keys added to split configs), ``directions``, ``units`` and ``labels`` (readable
    header names) of its metrics, ``source`` (of the reference), ``alpha``, ``negligible``, ``montecarlo`` (the
    Monte Carlo statistics of the declared error curves) and ``notes`` (one line each: what the reader should
    know, such as a split).
    """
    by, notes = split_by_config(records, list(by or DEFAULT_BY))
    table = records_table(records)
    arms = _grouped(records, by)
    metrics = choose_metrics(records, metrics, everything)
    sense = directions(records, metrics)
    compared = compare_with_control(table, arms, metrics, sense, control, alpha, negligible)
    notes += compared.attrs.get("notes", [])
    summary = pd.concat([describe(table, arms, metrics), compared], axis=1)
    mc = summaries(arms, records)
    if len(mc):
        keys = [*by, "metric"]
        summary = summary.merge(mc[[*keys, *MC_COLUMNS]], on=keys, how="left", sort=False)
    source = None
    if reference:
        reported, source = load_reference(reference, records)
        summary = pd.concat([summary, reference_columns(summary, by[-1], reported)], axis=1)
    summary.attrs.update(
        by=by, directions=sense, units=units(records, metrics), labels=labels(records, metrics), source=source,
        montecarlo=mc, anytime=arm_curves(arms), alpha=alpha, negligible=negligible, notes=notes,
    )
    return summary


def write_summary(
    records: list[dict],
    out_dir: Path,
    by: list[str] | None = None,
    metrics: list[str] | None = None,
    *,
    everything: bool = False,
    control: str | None = None,
    stat: str = "mean",
    reference: str | None = None,
    alpha: float = DEFAULT_ALPHA,
    negligible: float = NEGLIGIBLE_A12,
    label: str | None = None,
) -> list[Path]:
    """Write ``summary.csv`` and ``summary.tex`` (and ``montecarlo.csv``) for ``records`` into ``out_dir``;
    return their paths."""
    summary = build_summary(
        records, by, metrics, everything=everything, control=control, reference=reference, alpha=alpha,
        negligible=negligible,
    )
    return write_tables(summary, out_dir, stat=stat, label=label)


def write_tables(summary: pd.DataFrame, out_dir: Path, *, stat: str = "mean", label: str | None = None) -> list[Path]:
    """Write the files of a :func:`build_summary` into ``out_dir``: ``summary.csv``, ``summary.tex`` and, where
    the problem declares error curves, ``montecarlo.csv``; return their paths. ``label``: the table's
    ``\\label`` (default ``summary.attrs["label"]``, else :func:`.latex.default_label` of ``out_dir``)."""
    if stat not in CELL_STATISTICS:
        raise ReportError(f"--stat {stat}: no such statistic (choose from {', '.join(CELL_STATISTICS)})")
    out_dir = Path(out_dir)
    csv_path, tex_path = out_dir / "summary.csv", out_dir / "summary.tex"
    atomic_write_csv(csv_path, summary)
    latex = to_latex(summary, stat=stat, label=label or summary.attrs.get("label") or default_label(summary, out_dir))
    atomic_write_text(tex_path, latex)
    written = [csv_path, tex_path]
    if len(summary.attrs["montecarlo"]):
        written.append(out_dir / "montecarlo.csv")
        atomic_write_csv(written[-1], summary.attrs["montecarlo"])
    if len(summary.attrs.get("anytime", ())):
        written.append(out_dir / ANYTIME_FILE)
        atomic_write_csv(written[-1], summary.attrs["anytime"])
    return written
