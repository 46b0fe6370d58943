"""``summary.tex``: a booktabs table through pandas' ``Styler.to_latex``: arms as rows, metrics as columns,
``mean (std)`` or ``median (IQR)``, the best arm per metric in bold by the metric's declared direction, the
marks against the control, and with a reference a "reference" column beside each of ours."""

from __future__ import annotations

import pandas as pd

from harness.report.cells import CELL_STATISTICS, metric_cells, reference_cell
from harness.report.compare import rule_description, test_description
from harness.report.reference import has_reference

_ESCAPES = (("\\", r"\textbackslash{}"), ("_", r"\_"), ("%", r"\%"), ("&", r"\&"), ("#", r"\#"), ("$", r"\$"))


def latex_escape(text: str) -> str:
    for char, escaped in _ESCAPES:
        text = text.replace(char, escaped)
    return text


def caption(summary: pd.DataFrame, stat: str, directions: dict, source: str | None = None) -> str:
    """What the table shows, and only that: the statistic; the bold where some metric has a best arm; the
    marks (meaning, test, alpha, Holm, control) where there are any; where the reference values come from."""
    from harness.report.text import has_best

    sentences = [f"{CELL_STATISTICS[stat][0]}."]
    if has_best(summary, stat):
        sentences.append("The best arm per metric in bold (lower or higher, as the metric's direction says).")
    marked = summary[summary["mark"] != ""] if "mark" in summary.columns else summary.iloc[:0]
    if len(marked):
        controls = ", ".join(latex_escape(str(c)) for c in dict.fromkeys(marked["control"]))
        sentences.append(
            f"Against the control {controls}: $+$ significantly better, $-$ significantly worse, $=$ no "
            f"significant difference, by the {test_description(summary)}, "
            f"{rule_description(summary.attrs.get('alpha', 0.05), summary.attrs.get('negligible', 0.0))}."
        )
    if source and has_reference(summary):
        sentences.append(f"Reference: {latex_escape(source)}; -- where it reports none.")
    return " ".join(sentences)


def table_cells(summary: pd.DataFrame, stat: str = "mean", escape=latex_escape, mark_format: str = " ${}$"):
    """The cells of the arms-by-metrics table, for every page format: a frame of cell texts (one column per
    grouping key, one per metric, a second "reference" one per metric that has reported values; with those
    the columns are ``(metric, ours|reference)`` pairs) and ``{column: row}`` of the best arm per column."""
    by, directions = summary.attrs["by"], summary.attrs["directions"]
    metrics = list(dict.fromkeys(summary["metric"]))
    arms = summary.drop_duplicates(subset=by)[by]
    with_reference = [m for m in metrics if has_reference(summary, m)]
    columns: dict[tuple[str, str], list[str]] = {(key, ""): [escape(str(v)) for v in arms[key]] for key in by}
    best: dict = {}
    for metric in metrics:
        part = summary[summary["metric"] == metric]
        texts, winner, marks = metric_cells(part, stat, directions.get(metric))
        column = (metric, "ours" if with_reference else "")
        columns[column] = [escape(t) + (mark_format.format(m) if m else "") for t, m in zip(texts, marks)]
        if winner is not None:
            best[column] = winner
        if metric in with_reference:
            columns[(metric, "reference")] = [escape(reference_cell(row, stat)) for _, row in part.iterrows()]
    frame = pd.DataFrame(columns)
    if not with_reference:
        frame.columns = [name for name, _ in frame.columns]
        best = {name: row for (name, _), row in best.items()}
    return frame, best


def bolder(best: dict, style: str):
    """A ``Styler.apply`` function giving the best cell of each column ``style``."""

    def bold(column: pd.Series) -> list[str]:
        return [style if best.get(column.name) == i else "" for i in range(len(column))]

    return bold


def to_latex(summary: pd.DataFrame, *, stat: str = "mean", table_caption: str | None = None) -> str:
    """The booktabs table of a :func:`harness.report.build_summary` (rows: arms, by the keys of
    ``summary.attrs["by"]``; one column per metric, two with a reference)."""
    by, directions, source = summary.attrs["by"], summary.attrs["directions"], summary.attrs.get("source")
    frame, best = table_cells(summary, stat)
    styler = frame.style.hide(axis="index").format_index(escape="latex", axis=1)
    styler = styler.apply(bolder(best, "textbf:--rwrap;"), axis=0)
    return styler.to_latex(
        hrules=True, multicol_align="c", position="t", position_float="centering",
        column_format="l" * len(by) + "r" * (frame.shape[1] - len(by)),
        caption=table_caption or caption(summary, stat, directions, source),
    )
