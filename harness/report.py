"""Summary tables of runs: statistics per group and metric, tests against a control arm, CSV and LaTeX.

``python -m harness.report RESULTS_DIR [--by KEY ...] [--metrics NAME ...] [--out DIR] [--control ARM]
[--stat mean|median] [--paper [TABLE]] [--alpha A]``

Reads every ``record.json`` under RESULTS_DIR (unreadable or foreign ones are skipped with a warning),
groups the ``ok`` records (default: by problem and optimizer; any flattened config key such as
``problem.theta0`` works), compares every group (an *arm*) with a control arm, and writes

- ``summary.csv``: tidy, one row per group and metric: the group keys, ``metric``, :data:`STATISTICS`,
  ``control`` and the comparison with it (:data:`COMPARISONS`; empty on the control's own rows), and with
  ``--paper`` the paper's reported values (:data:`PAPER_COLUMNS`);
- ``summary.tex``: a booktabs table, rows are groups, columns metrics as ``mean (std)`` or
  ``median (IQR)``, the best of each column in bold where the metric's direction is known
  (:data:`harness.metrics.DIRECTIONS`), ``+``/``-``/``=`` marks against the control, and with ``--paper`` a
  "paper" column next to each metric.

Arms are told apart by the last ``--by`` key; the other keys form strata (e.g. the problem), and an arm is
only compared with the control of its own stratum, run for run by seed. The statistics are in
:mod:`harness.stats` and described in docs/report.md.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from harness import stats
from harness.metrics import direction
from harness.records import atomic_write_csv, atomic_write_text, read_records, records_table

DEFAULT_BY = ("problem", "optimizer")
DEFAULT_ALPHA = 0.05
STATISTICS = ("n", "mean", "std", "median", "q1", "q3", "min", "max")
#: per arm and metric, against the control: the number of seed pairs, raw and Holm-adjusted p-values, the
#: effect sizes (unpaired and paired), the mark and the test that decided it
COMPARISONS = (
    "n_pairs", "p_rank_sum", "p_signed_rank", "p_rank_sum_holm", "p_signed_rank_holm", "a12", "a12_paired",
    "mark", "mark_test",
)
#: the effect size that says on which side of the control an arm lies, per deciding test
SIDE_EFFECT = {"signed_rank": "a12_paired", "rank_sum": "a12"}
PAPER_COLUMNS = ("paper_mean", "paper_std", "paper_median")
#: ``--stat``: what a table cell shows, as (caption wording, centre column, spread); the spread of the
#: median is the interquartile range q3 - q1
CELL_STATISTICS = {
    "mean": ("Mean (standard deviation)", "mean", lambda rows: rows["std"]),
    "median": ("Median (interquartile range $q_3 - q_1$)", "median", lambda rows: rows["q3"] - rows["q1"]),
}
TEST_DESCRIPTIONS = {
    "signed_rank": "two-sided Wilcoxon signed-rank test on the runs paired by seed",
    "rank_sum": "two-sided Wilcoxon rank-sum test",
}

#: the paper's reported values (a copy of shared/paper/reported-results.csv), inside the harness package
PAPER_RESULTS = "data/reported-results.csv"
#: the paper's metric names -> this harness's
PAPER_METRICS = {"position_error": "pos_rmse", "bias_error": "bias_rmse_deg", "gd": "gd", "igd": "igd"}


class ReportError(KeyError):
    """A key, metric, arm or table named by the user that the records (or the paper) do not have;
    ``str()`` is a one-line message for the command line."""

    def __str__(self) -> str:
        return str(self.args[0])


# --- grouping -------------------------------------------------------------------------------------------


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


def ok_table(records: list[dict], by: list[str], metrics: list[str] | None) -> tuple[pd.DataFrame, list[str]]:
    """The ``ok`` records as a table (:func:`harness.records.records_table`) and the metrics to report,
    after checking that every ``by`` key and metric exists."""
    table = records_table(records)
    table = table[table["status"] == "ok"]
    missing = [key for key in by if key not in table.columns]
    if missing:
        known = ", ".join(sorted(c for c in table.columns if c not in ("path", "error")))
        raise ReportError(f"--by {', '.join(missing)}: no such key in the records (known: {known})")
    metrics = list(metrics or metric_names(records))
    unknown = [m for m in metrics if m not in table.columns]
    if unknown:
        known = ", ".join(metric_names(records))
        raise ReportError(f"--metrics {', '.join(unknown)}: no such metric (known: {known})")
    return table, metrics


def groups(table: pd.DataFrame, by: list[str]) -> list[tuple[tuple, pd.DataFrame]]:
    """``(key values, records)`` per group, in order of first appearance."""
    return [
        (keys if isinstance(keys, tuple) else (keys,), group)
        for keys, group in table.groupby(by, sort=False, dropna=False)
    ]


def label(keys: tuple) -> str:
    """A group's name: its key values joined by ``/`` (``bearing_only/ncmogwo``)."""
    return "/".join(map(str, keys))


def same_label(value, text) -> bool:
    """Whether a group value (``0.1``, ``"ncmogwo"``) is the one named by ``text`` (``"0.10"``, ``"NCMOGWO"``):
    numerically when both read as numbers, else as case-insensitive strings."""
    try:
        return math.isclose(float(value), float(text), rel_tol=1e-9, abs_tol=1e-12)
    except (TypeError, ValueError):
        return str(value).strip().lower() == str(text).strip().lower()


def _values(group: pd.DataFrame, metric: str) -> np.ndarray:
    return pd.to_numeric(group[metric], errors="coerce").to_numpy(dtype=float)


# --- descriptive statistics -----------------------------------------------------------------------------


def summarize(records: list[dict], by: list[str] | None = None, metrics: list[str] | None = None) -> pd.DataFrame:
    """The tidy summary: group keys, ``metric``, then :data:`STATISTICS`."""
    by = list(by or DEFAULT_BY)
    return describe(*ok_table(records, by, metrics), by)


def describe(table: pd.DataFrame, metrics: list[str], by: list[str]) -> pd.DataFrame:
    """:func:`summarize` on an :func:`ok_table`."""
    rows = [
        {**dict(zip(by, keys)), "metric": metric, **_statistics(_values(group, metric))}
        for keys, group in groups(table, by)
        for metric in metrics
    ]
    return pd.DataFrame(rows, columns=[*by, "metric", *STATISTICS])


def _statistics(values: np.ndarray) -> dict[str, float]:
    values = values[~np.isnan(values)]
    if len(values) == 0:
        return {"n": 0, **dict.fromkeys(STATISTICS[1:], np.nan)}
    q1, median, q3 = np.percentile(values, [25, 50, 75])
    return {
        "n": len(values),
        "mean": float(values.mean()),
        "std": float(values.std(ddof=1)) if len(values) > 1 else 0.0,
        "median": float(median),
        "q1": float(q1),
        "q3": float(q3),
        "min": float(values.min()),
        "max": float(values.max()),
    }


# --- comparison with the control ------------------------------------------------------------------------


def control_groups(keys: list[tuple], control: str | None) -> dict[tuple, int]:
    """The control group of each stratum (the key values but the last), as ``{stratum: group index}``.

    ``control`` names either an arm (a value of the last ``--by`` key; the control then exists in every
    stratum that has that arm) or one group by its full :func:`label`; ``None`` picks the arm of the first
    group.
    """
    if not keys:
        return {}
    if control is None:
        control = str(keys[0][-1])
    chosen = [i for i, k in enumerate(keys) if same_label(label(k), control)]
    if not chosen:
        chosen = [i for i, k in enumerate(keys) if same_label(k[-1], control)]
    if not chosen:
        arms = ", ".join(dict.fromkeys(str(k[-1]) for k in keys))
        raise ReportError(f"--control {control}: no such arm (arms: {arms})")
    strata: dict[tuple, int] = {}
    for i in chosen:
        strata.setdefault(_stratum(keys[i]), i)
    return strata


def _stratum(keys: tuple) -> tuple:
    # as strings, so that NaN key values compare equal
    return tuple(map(str, keys[:-1]))


def _pairable(group: pd.DataFrame) -> bool:
    """Whether the group's runs can be paired by seed: each seed at most once."""
    return not group["seed"].duplicated().any()


def compare_pair(arm: pd.DataFrame, control: pd.DataFrame, metric: str, paired: bool) -> dict:
    """Arm against control on one metric: ``n_pairs``, ``p_rank_sum``, ``p_signed_rank``, ``a12`` and
    ``a12_paired`` (of the arm against the control; the paired ones NaN without pairs)."""
    result = {
        "p_rank_sum": stats.rank_sum(_values(arm, metric), _values(control, metric)),
        "a12": stats.a12(_values(arm, metric), _values(control, metric)),
        "n_pairs": 0,
        "p_signed_rank": float("nan"),
        "a12_paired": float("nan"),
    }
    if paired:
        pairs = arm[["seed", metric]].merge(control[["seed", metric]], on="seed", suffixes=("_arm", "_control"))
        arm_values, control_values = stats.paired_finite(
            _values(pairs, f"{metric}_arm"), _values(pairs, f"{metric}_control")
        )
        result["n_pairs"] = len(arm_values)
        if len(arm_values):
            result["p_signed_rank"] = stats.signed_rank(arm_values, control_values)
            result["a12_paired"] = stats.paired_a12(arm_values, control_values)
    return result


def compare_family(results: list[dict], metric: str, alpha: float) -> list[dict]:
    """Holm-adjust the p-values of all arms compared with one control on one metric, and mark each arm.

    The signed-rank test decides the marks when every arm shares seeds with the control (the paired design
    of the sweeps); otherwise the rank-sum test decides for all of them, so one family uses one test. The
    side (better or worse) comes from the effect size that goes with the deciding test
    (:data:`SIDE_EFFECT`), so a mark never contradicts its test.
    """
    for name in ("p_rank_sum", "p_signed_rank"):
        for result, adjusted in zip(results, stats.holm([r[name] for r in results])):
            result[f"{name}_holm"] = adjusted
    test = "signed_rank" if all(r["n_pairs"] > 0 for r in results) else "rank_sum"
    for result in results:
        result["mark_test"] = test
        result["mark"] = stats.mark(result[f"p_{test}_holm"], result[SIDE_EFFECT[test]], direction(metric), alpha)
    return results


def compare_with_control(
    table: pd.DataFrame, by: list[str], metrics: list[str], control: str | None = None, alpha: float = DEFAULT_ALPHA
) -> pd.DataFrame:
    """``control`` and :data:`COMPARISONS` for every group and metric, in :func:`summarize`'s row order;
    the control's own rows and the strata without a control have empty comparisons."""
    grouped = groups(table, by)
    keys = [k for k, _ in grouped]
    controls = control_groups(keys, control)
    unpairable = [label(k) for k, group in grouped if not _pairable(group)]
    if unpairable:
        warnings.warn(
            f"seeds repeat within {', '.join(unpairable)}: runs are not paired, the rank-sum test decides "
            "the marks (add the key that varies to --by)",
            stacklevel=2,
        )
    compared: dict[tuple[int, str], dict] = {}
    for stratum, control_index in controls.items():
        arms = [i for i, k in enumerate(keys) if _stratum(k) == stratum and i != control_index]
        control_group = grouped[control_index][1]
        paired_control = _pairable(control_group)
        for metric in metrics:
            results = [
                compare_pair(grouped[i][1], control_group, metric, paired_control and _pairable(grouped[i][1]))
                for i in arms
            ]
            compared.update(((i, metric), r) for i, r in zip(arms, compare_family(results, metric, alpha)))
    rows = []
    for i, k in enumerate(keys):
        control_index = controls.get(_stratum(k))
        control_arm = "" if control_index is None else str(keys[control_index][-1])
        for metric in metrics:
            rows.append({"control": control_arm, **compared.get((i, metric), {})})
    frame = pd.DataFrame(rows, columns=["control", *COMPARISONS])
    frame["n_pairs"] = frame["n_pairs"].astype("Int64")
    frame[["mark", "mark_test"]] = frame[["mark", "mark_test"]].fillna("")
    return frame


# --- the paper's values ---------------------------------------------------------------------------------


def paper_results(table: int | None = None) -> pd.DataFrame:
    """The paper's reported values, one row per table, group and metric (our name): ``table, experiment,
    group, metric, mean, std, median`` (NaN where the paper reports none); only ``table`` if given."""
    with resources.files("harness").joinpath(PAPER_RESULTS).open(encoding="utf-8") as handle:
        raw = pd.read_csv(handle, dtype={"group": str})
    tables = sorted(raw["table"].unique())
    if table is not None and table not in tables:
        raise ReportError(f"--paper {table}: no such table (tables: {', '.join(map(str, tables))})")
    raw = raw[raw["metric"].isin(PAPER_METRICS)]
    if table is not None:
        raw = raw[raw["table"] == table]
    wide = raw.assign(metric=raw["metric"].map(PAPER_METRICS)).pivot_table(
        index=["table", "experiment", "group", "metric"], columns="statistic", values="value", aggfunc="first"
    )
    return wide.reindex(columns=["mean", "std", "median"]).reset_index()


def paper_columns(summary: pd.DataFrame, by: list[str], table: int | None = None) -> pd.DataFrame:
    """:data:`PAPER_COLUMNS` for every row of ``summary``: the paper's value for the same metric and arm
    (the last ``by`` key; optimizer name, mode, delta ... compared by :func:`same_label`), from ``table``
    or, without it, from whichever table has them (it is an error if two do)."""
    reported = paper_results(table)
    rows = []
    for _, row in summary.iterrows():
        matches = reported[
            (reported["metric"] == row["metric"]) & reported["group"].map(lambda g: same_label(row[by[-1]], g))
        ]
        if matches["table"].nunique() > 1:
            found = " and ".join(map(str, matches["table"].unique()))
            raise ReportError(f"--paper: {row[by[-1]]} {row['metric']} is in tables {found}; pass --paper TABLE")
        values = matches.iloc[0] if len(matches) else {}
        rows.append({f"paper_{name}": values.get(name, np.nan) for name in ("mean", "std", "median")})
    return pd.DataFrame(rows, columns=list(PAPER_COLUMNS), index=summary.index, dtype=float)


# --- the whole summary ----------------------------------------------------------------------------------


def build_summary(
    records: list[dict],
    by: list[str] | None = None,
    metrics: list[str] | None = None,
    *,
    control: str | None = None,
    paper: bool | int = False,
    alpha: float = DEFAULT_ALPHA,
) -> pd.DataFrame:
    """:func:`summarize` plus the comparison with the control, and the paper's values when ``paper`` is
    ``True`` (matched over all its tables) or a table number."""
    by = list(by or DEFAULT_BY)
    table, metrics = ok_table(records, by, metrics)
    summary = describe(table, metrics, by)
    summary = pd.concat([summary, compare_with_control(table, by, metrics, control, alpha)], axis=1)
    if paper is not False:
        summary = pd.concat([summary, paper_columns(summary, by, None if paper is True else int(paper))], axis=1)
    return summary


# --- LaTeX ----------------------------------------------------------------------------------------------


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


def _cell(centre: float, spread: float) -> str:
    return f"{_format(centre)} ({_format(spread)})" if np.isfinite(centre) else "--"


def table_caption(
    summary: pd.DataFrame, stat: str = "mean", alpha: float = DEFAULT_ALPHA, paper_table: int | None = None
) -> str:
    """What the table shows: the statistic, the bold, the marks (meaning, test, alpha, Holm, control) when
    there are any, and where the paper columns come from when there are any."""
    sentences = [f"{CELL_STATISTICS[stat][0]} over runs; best per column in bold."]
    marked = summary[summary["mark"] != ""] if "mark" in summary.columns else summary.iloc[:0]
    if len(marked):
        controls = ", ".join(latex_escape(c) for c in dict.fromkeys(marked["control"]))
        tests = set(marked["mark_test"])
        test = TEST_DESCRIPTIONS["signed_rank" if "signed_rank" in tests else "rank_sum"]
        if tests == {"signed_rank", "rank_sum"}:
            test += " (the rank-sum test where an arm shares no seed with the control)"
        sentences.append(
            f"Against the control {controls}: $+$ significantly better, $-$ significantly worse, $=$ no "
            f"significant difference, by the {test} at $\\alpha = {alpha:g}$ after Holm correction across the "
            "arms compared with the control."
        )
    if all(c in summary.columns for c in PAPER_COLUMNS):
        source = f"Table {paper_table} of " if paper_table is not None else ""
        sentences.append(f"Paper: as reported in {source}Peng et al. (2024); -- where it reports none.")
    return " ".join(sentences)


def to_latex(
    summary: pd.DataFrame,
    by: list[str],
    caption: str | None = None,
    stat: str = "mean",
    alpha: float = DEFAULT_ALPHA,
    paper_table: int | None = None,
) -> str:
    """A booktabs table, groups as rows and metrics as columns: ``mean (std)`` or ``median (IQR)``
    (``stat``), the best in bold, the control mark appended; with paper columns in ``summary`` a "paper"
    column after each metric."""
    _, centre_name, spread_of = CELL_STATISTICS[stat]
    metrics = list(dict.fromkeys(summary["metric"]))
    with_paper = all(c in summary.columns for c in PAPER_COLUMNS)
    groups_keys = summary.drop_duplicates(subset=by)[by]
    body = [[latex_escape(str(v)) for v in row] for row in groups_keys.itertuples(index=False)]
    for metric in metrics:
        part = summary[summary["metric"] == metric]
        centres = part[centre_name].to_numpy(dtype=float)
        spreads = spread_of(part).to_numpy(dtype=float)
        best = _best_index(centres, direction(metric))
        marks = part["mark"].to_list() if "mark" in part.columns else [""] * len(part)
        for i, row in enumerate(body):
            text = _cell(centres[i], spreads[i])
            text = rf"\textbf{{{text}}}" if i == best else text
            row.append(f"{text} ${marks[i]}$" if marks[i] else text)
            if with_paper:
                row.append(_paper_cell(part.iloc[i], stat))
    return (
        "\\begin{table}[t]\n\\centering\n\\caption{"
        + (caption or table_caption(summary, stat, alpha, paper_table))
        + "}\n"
        + _tabular(by, metrics, body, with_paper)
        + "\\end{table}\n"
    )


def _paper_cell(row: pd.Series, stat: str) -> str:
    # the paper gives a mean with its std, and for some tables a median without quartiles
    if stat == "median":
        return _format(row["paper_median"]) if np.isfinite(row["paper_median"]) else "--"
    return _cell(row["paper_mean"], row["paper_std"])


def _tabular(by: list[str], metrics: list[str], body: list[list[str]], with_paper: bool) -> str:
    keys = [latex_escape(k) for k in by]
    names = [latex_escape(m) for m in metrics]
    if with_paper:
        first = len(by) + 1
        header = [
            " & ".join([""] * len(by) + [rf"\multicolumn{{2}}{{c}}{{{name}}}" for name in names]) + r" \\",
            " ".join(rf"\cmidrule(lr){{{first + 2 * i}-{first + 2 * i + 1}}}" for i in range(len(names))),
            " & ".join(keys + ["ours", "paper"] * len(names)) + r" \\",
        ]
    else:
        header = [" & ".join(keys + names) + r" \\"]
    column_format = "l" * len(by) + "r" * (len(body[0]) - len(by) if body else 0)
    lines = [
        rf"\begin{{tabular}}{{{column_format}}}",
        r"\toprule",
        *header,
        r"\midrule",
        *(" & ".join(row) + r" \\" for row in body),
        r"\bottomrule",
        r"\end{tabular}",
    ]
    return "\n".join(lines) + "\n"


def _best_index(means: np.ndarray, sense: str | None) -> int | None:
    finite = np.isfinite(means)
    if sense is None or finite.sum() < 2:
        return None
    masked = np.where(finite, means, np.inf if sense == "min" else -np.inf)
    return int(np.argmin(masked) if sense == "min" else np.argmax(masked))


# --- files and command line -----------------------------------------------------------------------------


def write_summary(
    records: list[dict],
    out_dir: Path,
    by: list[str] | None = None,
    metrics: list[str] | None = None,
    *,
    control: str | None = None,
    stat: str = "mean",
    paper: bool | int = False,
    alpha: float = DEFAULT_ALPHA,
) -> list[Path]:
    """Write ``summary.csv`` and ``summary.tex`` for ``records`` into ``out_dir``; return their paths.

    ``control``: the arm the others are compared with (default: the first group's); ``stat``: ``"mean"``
    or ``"median"`` in the LaTeX cells; ``paper``: add the paper's values (``True``: from any table, or a
    table number); ``alpha``: the significance level of the marks.
    """
    if stat not in CELL_STATISTICS:
        raise ReportError(f"--stat {stat}: no such statistic (choose from {', '.join(CELL_STATISTICS)})")
    by = list(by or DEFAULT_BY)
    summary = build_summary(records, by, metrics, control=control, paper=paper, alpha=alpha)
    paper_table = None if isinstance(paper, bool) else int(paper)
    out_dir = Path(out_dir)
    csv_path, tex_path = out_dir / "summary.csv", out_dir / "summary.tex"
    atomic_write_csv(csv_path, summary)
    atomic_write_text(tex_path, to_latex(summary, by, stat=stat, alpha=alpha, paper_table=paper_table))
    return [csv_path, tex_path]


def _printing_warnings(function, *args, **kwargs):
    """``function(*args, **kwargs)``, its warnings printed to stderr as one line each."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            return function(*args, **kwargs)
        finally:
            for warning in caught:
                print(f"warning: {warning.message}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.report", description=__doc__.splitlines()[0])
    parser.add_argument("results_dir", type=Path, help="a run, sweep or results directory")
    parser.add_argument(
        "--by", nargs="+", default=list(DEFAULT_BY), metavar="KEY", help="group keys; the last tells the arms apart"
    )
    parser.add_argument("--metrics", nargs="+", metavar="NAME", help="metrics to include (default: all)")
    parser.add_argument("--out", type=Path, help="output directory (default: RESULTS_DIR)")
    parser.add_argument(
        "--control", metavar="ARM",
        help="the arm to compare with: a value of the last --by key or a full group label (default: the first group's)",
    )
    parser.add_argument(
        "--stat", choices=list(CELL_STATISTICS), default="mean", help="LaTeX cells: mean (std) or median (IQR)"
    )
    parser.add_argument(
        "--paper", nargs="?", type=int, const=True, default=False, metavar="TABLE",
        help="add the paper's reported values (from table TABLE only, if given: 2, 3, 5 or 6)",
    )
    parser.add_argument("--alpha", type=float, default=DEFAULT_ALPHA, help="significance level of the marks")
    args = parser.parse_args(argv)
    if not args.results_dir.exists():
        print(f"error: {args.results_dir}: no such directory", file=sys.stderr)
        return 2
    records = _printing_warnings(read_records, args.results_dir)
    if not records:
        print(f"error: no readable record.json under {args.results_dir}", file=sys.stderr)
        return 2
    failed = [r for r in records if r["status"] != "ok"]
    if failed:
        paths = ", ".join(r["path"] for r in failed)
        print(f"note: {len(failed)} failed record(s) left out: {paths}", file=sys.stderr)
    try:
        written = _printing_warnings(
            write_summary, records, args.out or args.results_dir, args.by, args.metrics,
            control=args.control, stat=args.stat, paper=args.paper, alpha=args.alpha,
        )
    except ReportError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
