"""``summary.tex``: a booktabs table through pandas' ``Styler.to_latex``, made to go into a paper unchanged
(``\\input{summary.tex}``).

- Its first line is a comment naming the packages it needs (``% needs \\usepackage{booktabs}``, and graphicx
  where the table has to be scaled).
- Arms as rows, the headline metrics as columns, ``mean (std)`` or ``median (IQR)``; headers are the metrics'
  readable names (``MetricInfo.label``, else derived from the name) with their declared units and an arrow for
  the better direction.
- What is the same everywhere goes into the caption, not a column: a grouping key with one value (the
  problem) and a metric whose value is identical in every run of every arm (``evals_per_call`` under a budget).
- Bold marks the best arm of a metric only where the marks say it differs (:func:`~.cells.bold_rows`); each
  non-control cell carries its mark; with a reference a "reference" column stands beside each of ours.
- The caption states the statistic, the runs, the control, the test, alpha, the Holm correction and the
  practical-significance rule; a ``\\label{tab:...}`` follows it.
- It fits the ``\\textwidth`` of a default ``article`` (345 pt), by its estimated width (:func:`table_width`,
  glyph by glyph): arms as rows in normal size, else ``\\small`` (with a narrower ``\\tabcolsep``), else metrics
  as rows and arms as columns (:func:`transposed`, for many metrics) in those sizes, else ``\\footnotesize``;
  a table too wide even so is scaled down to the line width (``\\resizebox``, graphicx), never up.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from harness.results.arms import value_text
from harness.report.cells import CELL_STATISTICS, constant_value, metric_cells, number, reference_cell
from harness.report.compare import rule_description, test_description
from harness.report.reference import has_reference
from harness.report.summary import readable

_ESCAPES = (("\\", r"\textbackslash{}"), ("_", r"\_"), ("%", r"\%"), ("&", r"\&"), ("#", r"\#"), ("$", r"\$"),
            ("{", r"\{"), ("}", r"\}"), ("~", r"\textasciitilde{}"), ("^", r"\textasciicircum{}"))
BOOKTABS, GRAPHICX = r"\usepackage{booktabs}", r"\usepackage{graphicx}"
#: the header's sign of the better direction, per format
LATEX_ARROWS = {"min": r"$\downarrow$", "max": r"$\uparrow$"}
#: the ``\textwidth`` of a default ``\documentclass{article}`` (10 pt), which the table must fit
TEXTWIDTH_PT = 345.0
#: the layouts tried in turn: (size command, its width relative to 10 pt, ``\tabcolsep`` in pt); the table takes
#: the first whose estimated width fits :data:`TEXTWIDTH_PT` with a margin, else the last one scaled down
LAYOUTS = ((None, 1.0, 6.0), ("small", 0.93, 4.0), ("footnotesize", 0.85, 3.0))
MARGIN = 0.97
#: a table that needs scaling is wrapped in this: shrunk to the line width where it is wider, never enlarged
RESIZE = "\\resizebox{\\ifdim\\width>\\linewidth\\linewidth\\else\\width\\fi}{!}{%\n"


def latex_escape(text: str) -> str:
    # one pass, so that the braces of an escape are not escaped again
    table = dict(_ESCAPES)
    return "".join(table.get(char, char) for char in text)


@dataclass
class Table:
    """The cells of the summary table, for every page format.

    ``frame``: arms as rows; one column per grouping key that varies (the first ``keys`` columns), one per
    metric that varies and a second "reference" one per metric with reported values; the header is the name
    with the arrow of the better direction, the unit below it where some metric has one, and "ours" or
    "reference" below that where there is a reference (a tuple per column for more than one header row).
    ``lines``: each non-key column's header on one line.
    ``bold``: ``{column: [row, ...]}`` of the cells to bold. ``constants``: ``(metric, text)`` of the metrics
    left out for having one value in every run; ``fixed``: ``(key, value)`` of the grouping keys left out for
    having one value (both unescaped); ``arrows``: the directions the headers show."""

    frame: pd.DataFrame
    bold: dict = field(default_factory=dict)
    constants: list[tuple[str, str]] = field(default_factory=list)
    fixed: list[tuple[str, str]] = field(default_factory=list)
    arrows: set[str] = field(default_factory=set)
    keys: int = 1
    lines: list[str] = field(default_factory=list)

    def shared(self) -> list[str]:
        """What every run has and the table leaves out, as text: ``problem zdt1``, ``evaluations per call 1100``."""
        return [f"{key} {value}" for key, value in self.fixed] + [text for _, text in self.constants]


def metric_header(summary: pd.DataFrame, metric: str, escape=latex_escape, arrows=LATEX_ARROWS) -> tuple[str, str, str]:
    """``(name, unit, arrow)`` of a metric's column: its readable label, its unit in brackets and the arrow of
    its direction (each empty where there is none)."""
    unit = summary.attrs.get("units", {}).get(metric) or ""
    label = summary.attrs.get("labels", {}).get(metric) or readable(metric, unit)
    arrow = arrows.get(summary.attrs.get("directions", {}).get(metric) or "", "")
    return escape(label), f"[{escape(unit)}]" if unit else "", arrow


def _constant_text(summary: pd.DataFrame, metric: str, value: float) -> str:
    unit = summary.attrs.get("units", {}).get(metric) or ""
    label = summary.attrs.get("labels", {}).get(metric) or readable(metric, unit)
    return f"{label} {number(value)}" + (f" {unit}" if unit and unit not in label else "")


def _join(*parts: str) -> str:
    return " ".join(p for p in parts if p)


def table_cells(summary: pd.DataFrame, stat: str = "mean", escape=latex_escape, mark_format: str = " ${}$",
                arrows: dict | None = None) -> Table:
    """The :class:`Table` of a :func:`harness.report.build_summary`, its texts escaped by ``escape``, the marks
    written by ``mark_format`` and the directions by ``arrows`` (default: LaTeX's)."""
    arrows = LATEX_ARROWS if arrows is None else arrows
    by, directions = summary.attrs["by"], summary.attrs["directions"]
    metrics = list(dict.fromkeys(summary["metric"]))
    arms = summary.drop_duplicates(subset=by)[by].reset_index(drop=True)
    fixed = [key for key in by[:-1] if arms[key].map(value_text).nunique() == 1]
    with_reference = [m for m in metrics if has_reference(summary, m)]
    parts = {m: summary[summary["metric"] == m] for m in metrics}
    constant = {m: constant_value(parts[m]) for m in metrics if m not in with_reference}
    constant = {m: v for m, v in constant.items() if v is not None}
    if len(constant) == len(metrics):
        constant = {}  # a table of constants keeps them: there is nothing else to show
    shown = [m for m in metrics if m not in constant]
    with_units = any(summary.attrs.get("units", {}).get(m) for m in shown)

    def header(*levels: str) -> tuple[str, ...] | str:
        # name (and arrow); the unit where some metric has one; ours | reference where there is a reference
        levels = (levels[0], *(levels[1:2] if with_units else ()), *(levels[2:3] if with_reference else ()))
        return levels if len(levels) > 1 else levels[0]

    columns: dict = {
        header(escape(key.rsplit(".", 1)[-1]), "", ""): [escape(value_text(v)) for v in arms[key]]
        for key in by if key not in fixed
    }
    bold: dict = {}
    lines = []
    for metric in shown:
        part = parts[metric]
        texts, bold_rows, marks = metric_cells(part, stat, directions.get(metric), by)
        name, unit, arrow = metric_header(summary, metric, escape, arrows)
        if header(_join(name, arrow), unit, "ours") in columns:  # two metrics of one label: told apart
            name = f"{name} ({escape(metric)})"
        lines.append(_join(name, unit, arrow))
        column = header(_join(name, arrow), unit, "ours")
        columns[column] = [escape(t) + (mark_format.format(m) if m else "") for t, m in zip(texts, marks)]
        if bold_rows:
            bold[column] = bold_rows
        if metric in with_reference:
            columns[header(_join(name, arrow), unit, "reference")] = [
                escape(reference_cell(row, stat)) for _, row in part.iterrows()
            ]
            lines.append("reference")
    frame = pd.DataFrame(columns)
    return Table(
        frame, bold,
        constants=[(m, _constant_text(summary, m, v)) for m, v in constant.items()],
        fixed=[(key.rsplit(".", 1)[-1], value_text(arms[key].iloc[0])) for key in fixed],
        arrows={directions.get(m) for m in shown} & set(arrows),
        keys=len(by) - len(fixed),
        lines=lines,
    )


def transposed(table: Table) -> Table:
    """``table`` the other way round, for many metrics: metrics as rows (the header on one line, a reference
    row indented under its metric), arms as columns (several keys: one header row each)."""
    frame, keys = table.frame, table.keys
    heads = [tuple(str(v) for v in frame.iloc[i, :keys]) for i in range(len(frame))]
    heads = [h if keys > 1 else h[0] for h in heads]
    corner = ("",) * keys if keys > 1 else ""
    columns = {corner: ["\\quad " + line if line == "reference" else line for line in table.lines]}
    columns.update({head: list(frame.iloc[i, keys:]) for i, head in enumerate(heads)})
    others = list(frame.columns[keys:])
    bold: dict = {}
    for column, rows in table.bold.items():
        for row in rows:
            bold.setdefault(heads[row], []).append(others.index(column))
    return Table(pd.DataFrame(columns), bold, table.constants, table.fixed, table.arrows, keys=1,
                 lines=[str(h) for h in heads])


def bolder(best: dict, style: str):
    """A ``Styler.apply`` function giving the cells of ``best`` (``{column: [row, ...]}``) ``style``."""

    def bold(column: pd.Series) -> list[str]:
        rows = best.get(column.name, ())
        return [style if i in rows else "" for i in range(len(column))]

    return bold


def caption(summary: pd.DataFrame, stat: str, table: Table) -> str:
    """What the table shows, and only that: the statistic and the runs; what every arm shares (the fixed keys,
    the constant metrics); the arrows; the bold where some cell is; the marks (meaning, control, test, alpha,
    Holm, the practical rule) where there are any; where the reference values come from."""
    runs = summary.drop_duplicates(subset=summary.attrs["by"])["n"]
    sentences = [CELL_STATISTICS[stat][0] + (f", {int(runs.iloc[0])} per arm." if runs.nunique() == 1 else ".")]
    shared = [latex_escape(text) for text in table.shared()]
    if shared:
        sentences.append(f"Every run: {'; '.join(shared)}.")
    sense = {"min": r"$\downarrow$ lower is better", "max": r"$\uparrow$ higher is better"}
    if table.arrows:
        sentences.append(", ".join(sense[d] for d in ("min", "max") if d in table.arrows) + ".")
    if table.bold:
        sentences.append(
            "Bold: the best arm of a metric where the marks say it differs (marked $+$, or the control with every "
            "other arm marked $-$)."
        )
    marked = summary[summary["mark"] != ""] if "mark" in summary.columns else summary.iloc[:0]
    if len(marked):
        controls = ", ".join(latex_escape(str(c)) for c in dict.fromkeys(marked["control"]))
        sentences.append(
            f"Against the control {controls}: $+$ significantly better, $-$ significantly worse, $=$ no "
            f"significant difference, by the {test_description(summary)}, "
            f"{rule_description(summary.attrs.get('alpha', 0.05), summary.attrs.get('negligible', 0.0))}."
        )
    source = summary.attrs.get("source")
    if source and has_reference(summary):
        sentences.append(f"Reference: {latex_escape(source)}; -- where it reports none.")
    return " ".join(sentences)


# -------------------------------------------------------------------------------------------------- width
#: glyph widths of Computer Modern Roman 10 pt (cmr10), in pt; other characters count as 5.5
_WIDTHS = {
    **dict.fromkeys("0123456789", 5.0), " ": 3.33, ".": 2.78, ",": 2.78, ":": 2.78, ";": 2.78, "(": 3.89, ")": 3.89,
    "[": 2.78, "]": 2.78, "-": 3.33, "+": 7.78, "=": 7.78, "/": 5.0, "'": 2.78, "|": 2.78,
    "a": 5.0, "b": 5.56, "c": 4.44, "d": 5.56, "e": 4.44, "f": 3.06, "g": 5.0, "h": 5.56, "i": 2.78, "j": 3.06,
    "k": 5.28, "l": 2.78, "m": 8.33, "n": 5.56, "o": 5.0, "p": 5.56, "q": 5.28, "r": 3.92, "s": 3.94, "t": 3.89,
    "u": 5.56, "v": 5.28, "w": 7.22, "x": 5.28, "y": 5.28, "z": 4.44,
    "A": 7.5, "B": 7.08, "C": 7.22, "D": 7.64, "E": 6.81, "F": 6.53, "G": 7.85, "H": 7.5, "I": 3.61, "J": 5.14,
    "K": 7.78, "L": 6.25, "M": 9.17, "N": 7.5, "O": 7.78, "P": 6.81, "Q": 7.78, "R": 7.36, "S": 5.56, "T": 7.22,
    "U": 7.5, "V": 7.5, "W": 10.28, "X": 7.5, "Y": 7.5, "Z": 6.11,
}
_TOKENS = re.compile(r"\$[^$]*\$|\\[A-Za-z]+(?:\{\})?|\\.|.", re.DOTALL)
_MATH = re.compile(r"\\[A-Za-z]+|[-+=<>]|_\{[^}]*\}|.")
BOLD_FACTOR = 1.12


def text_width(latex: str) -> float:
    """The estimated natural width (pt, 10 pt Computer Modern) of a cell's LaTeX text: glyph by glyph, math
    symbols and escapes included; a generous estimate, for choosing a layout (never for typesetting)."""
    width = 0.0
    for token in _TOKENS.findall(latex):
        if token.startswith("$") and len(token) > 1:
            for part in _MATH.findall(token[1:-1]):
                width += 7.78 if part in "-+=<>" else 3.5 * (len(part) - 3) if part.startswith("_{") else 5.5
        elif token.startswith("\\") and len(token) > 1:  # an escaped character or a command such as \_
            width += {"\\%": 8.33, "\\&": 7.78, "\\#": 8.33, "\\quad": 10.0}.get(token, 5.0)
        else:
            width += _WIDTHS.get(token, 5.5)
    return width


def table_width(table: Table, scale: float = 1.0, tabcolsep: float = 6.0) -> float:
    """The estimated width (pt) of ``table`` typeset at ``scale`` (relative to 10 pt) with ``tabcolsep``."""
    frame = table.frame
    heads = [column if isinstance(column, tuple) else (column,) for column in frame.columns]
    widths = []
    for j, column in enumerate(frame.columns):
        rows = table.bold.get(column, ())
        body = [text_width(str(v)) * (BOLD_FACTOR if i in rows else 1.0) for i, v in enumerate(frame.iloc[:, j])]
        widths.append(max([*body, text_width(heads[j][-1])]))
    for level in range(len(heads[0]) - 1 if heads else 0):  # a header over the columns that share it
        j = 0
        while j < len(heads):
            spanned = [k for k in range(j, len(heads)) if heads[k][: level + 1] == heads[j][: level + 1]]
            spanned = spanned[: next((n for n, k in enumerate(spanned) if k != j + n), len(spanned))]
            inner = sum(widths[k] for k in spanned) + 2 * tabcolsep * (len(spanned) - 1)
            needed = text_width(heads[j][level])
            if needed > inner:
                widths[spanned[-1]] += needed - inner
            j = spanned[-1] + 1
    return sum(w * scale + 2 * tabcolsep for w in widths)


def layout(table: Table, textwidth: float = TEXTWIDTH_PT) -> tuple[Table, str | None, float, bool]:
    """``(table, size command, tabcolsep, scaled)``: the first that fits ``textwidth`` of arms as rows in normal
    size or ``\\small``, metrics as rows (:func:`transposed`) in those, either in ``\\footnotesize``; else the
    narrower of the two in ``\\footnotesize``, scaled down."""
    candidates = (table, transposed(table))
    # the smallest size last: the other orientation at a readable size before arms as rows in the smallest
    order = [(candidate, each) for candidate in candidates for each in LAYOUTS[:-1]]
    order += [(candidate, LAYOUTS[-1]) for candidate in candidates]
    for candidate, (size, scale, tabcolsep) in order:
        if table_width(candidate, scale, tabcolsep) <= MARGIN * textwidth:
            return candidate, size, tabcolsep, False
    size, scale, tabcolsep = LAYOUTS[-1]
    narrower = min(candidates, key=lambda t: table_width(t, scale, tabcolsep))
    return narrower, size, tabcolsep, True


# -------------------------------------------------------------------------------------------------- label
_TIMESTAMP = re.compile(r"^\d{4}-\d{2}-\d{2}")


def slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", str(text).lower()).strip("-")


def default_label(summary: pd.DataFrame, folder: Path | str | None = None) -> str:
    """``tab:<folder>`` for a folder with a name of its own (``table5``), else from what the table compares:
    ``tab:<the fixed keys' values>-<the arms' key>`` (``tab:bearing-only-optimizer``), so that a rerun of the
    report, or of a sweep into a new timestamped folder, keeps the label a paper refers to."""
    name = slug(Path(folder).resolve().name) if folder is not None else ""
    if name and not _TIMESTAMP.match(Path(folder).resolve().name):
        return f"tab:{name}"
    by = summary.attrs["by"]
    arms = summary.drop_duplicates(subset=by)[by]
    fixed = [value_text(arms[key].iloc[0]) for key in by[:-1] if arms[key].map(value_text).nunique() == 1]
    return "tab:" + "-".join(filter(None, map(slug, [*fixed, by[-1].rsplit(".", 1)[-1]])))


def to_latex(summary: pd.DataFrame, *, stat: str = "mean", table_caption: str | None = None,
             label: str | None = None) -> str:
    """``summary.tex`` of a :func:`harness.report.build_summary`: the needs-comment, then the booktabs table
    (rows: arms; one column per metric that varies, two with a reference), ``\\label{label}`` (default
    :func:`default_label` of the summary, or ``summary.attrs["label"]``)."""
    table, size, tabcolsep, scaled = layout(table_cells(summary, stat))
    frame = table.frame
    styler = frame.style.hide(axis="index").apply(bolder(table.bold, "textbf:--rwrap;"), axis=0)
    styles = [{"selector": size, "props": ":;"}] if size else []
    if tabcolsep != LAYOUTS[0][2]:
        styles.append({"selector": "setlength", "props": f":{{\\tabcolsep}}{{{tabcolsep:g}pt}};"})
    if styles:
        styler = styler.set_table_styles(styles, overwrite=False)
    latex = styler.to_latex(
        hrules=True, multicol_align="c", position="t", position_float="centering",
        column_format="l" * table.keys + "r" * (frame.shape[1] - table.keys),
        caption=table_caption or caption(summary, stat, table),
        label=label or summary.attrs.get("label") or default_label(summary),
    )
    needs = [BOOKTABS]
    if scaled:
        needs.append(GRAPHICX)
        latex = latex.replace("\\begin{tabular}", RESIZE + "\\begin{tabular}", 1).replace(
            "\\end{tabular}\n", "\\end{tabular}}\n", 1)
    return f"% needs {' '.join(needs)}\n{latex}"
