"""``report.html``: one self-contained page of a results folder that opens from the disk, without a server.

It holds the summary table (pandas ``Styler.to_html``: the cells and headers of ``summary.tex``, the marks
against the control, the best arm in bold where the marks say it differs), the notes, the figures the
records' problem declares and the framework's box plots (drawn by :mod:`harness.report.draw` and embedded as base64
PNG), the claims where the problem's study declares them (``BenchmarkProblem.claims``), the rankings across problems
with their critical-difference diagram where ``--ranks`` asks for them (:mod:`.ranks`), the anytime quality
of the optimizer calls where runs carry it (:mod:`harness.report.anytime`), and the failed jobs.
Styles are inline; the page loads nothing else and runs no script.
"""

from __future__ import annotations

import base64
import html
import tempfile
from pathlib import Path

import pandas as pd

from harness.api import DeclarationError, load_declared
from harness.results.records import RECORD_NAME, atomic_write_text, declared
from harness.report.latex import bolder, table_cells
from harness.report.text import legend
from harness.results.resultset import Results

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 75em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { padding: 0.3em 0.8em; border-bottom: 1px solid #ccc; text-align: right; white-space: nowrap; }
table.claims td { white-space: normal; text-align: left; }
th { background: #f2f2f2; } td:first-child, th:first-child { text-align: left; }
caption { caption-side: bottom; text-align: left; color: #555; padding-top: 0.5em; max-width: 60em; }
.note { color: #8a5a00; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { color: #555; }
"""


#: the header's sign of the better direction (as ``summary.tex``'s)
HTML_ARROWS = {"min": "↓", "max": "↑"}


def summary_html(summary: pd.DataFrame, stat: str = "mean") -> str:
    """The summary table as HTML (the cells and headers of ``summary.tex``: readable names, units, arrows;
    what every run shares in the caption) with its legend as caption."""
    table = table_cells(summary, stat, escape=html.escape, mark_format=" {}", arrows=HTML_ARROWS)
    styler = table.frame.style.hide(axis="index").apply(bolder(table.bold, "font-weight: bold"), axis=0)
    text = legend(summary, stat, bold=True, shared=table.shared(), arrows=table.arrows)
    return styler.set_caption(html.escape(text)).to_html()


def _figures(results: Results) -> list[tuple[str, bytes]]:
    """(name, PNG bytes) of the source's figures, drawn afresh into a temporary folder."""
    from harness.report import draw as plot

    records = results.records
    with tempfile.TemporaryDirectory() as scratch:
        if not results.part and (results.path / RECORD_NAME).is_file():
            paths = plot.plot_run(results.path, scratch, ("png",)) if (records[0].get("declarations") or {}).get(
                "figures", {}).get("run") else []
            from harness.report.anytime import draw_curves

            arms = plot.sweep_arms(records, None, results.settings)
            paths += draw_curves(arms, Path(scratch), {"keys": [], "sweep": results.name, "formats": ("png",)})
        else:
            paths = plot.plot_records(records, results.settings, Path(scratch), results.name, None, ("png",))
        return [(Path(p).stem, Path(p).read_bytes()) for p in paths if Path(p).suffix == ".png"]


def claims_rows(records: list[dict], results_dir: Path) -> tuple[list[dict], str | None]:
    """The claims the records' problem declares, judged on the folder, and an error line if they cannot be."""
    targets = {(r.get("declarations") or {}).get("claims") for r in records if r.get("status") == "ok"} - {None}
    rows, problems = [], []
    for target in sorted(targets):
        try:
            rows += load_declared(target)(records, results_dir)
        except DeclarationError as err:
            problems.append(str(err))
    return rows, "; ".join(problems) or None


def _claims_html(rows: list[dict]) -> str:
    frame = pd.DataFrame(rows)

    def colour(column: pd.Series) -> list[str]:
        palette = {"holds": "color: #176117", "does not hold": "color: #9c1c1c"}
        return [palette.get(v, "") if column.name == "verdict" else "" for v in column]

    styler = frame.style.hide(axis="index").apply(colour, axis=0).set_table_attributes('class="claims"')
    return styler.to_html()


def ranks_html(ranking) -> list[str]:
    """The rankings section (a :class:`harness.report.ranks.Ranking`): the blocking unit, the average ranks, the
    Friedman test, the pairs, the cliques and the CD diagram (embedded PNG)."""
    from harness.report import ranks

    f = ranking.friedman
    sense = "lower" if ranking.direction == "min" else "higher"
    unit = ranks.describe_unit(ranking)
    average = pd.DataFrame({"arm": ranking.average_ranks.index,
                            "average rank": ranking.average_ranks.map("{:.3f}".format).to_numpy()})
    lines = [
        "<h2>Rankings across problems</h2>",
        f"<p>{html.escape(ranking.label or ranking.metric)} ({sense} is better; rank 1 the best, ties share the mean "
        f"rank). {html.escape(unit[:1].upper() + unit[1:])}: N = {ranking.n_blocks} blocks, k = {ranking.k} arms.</p>",
        *[f'<p class="note">note: {html.escape(n)}</p>' for n in ranking.notes],
        average.style.hide(axis="index").set_caption("Average ranks, best first").to_html(),
        f"<p>Friedman &chi;<sup>2</sup> = {f['chi2']:.3f} (df {f['df']}, tie-corrected), p = {f['p']:.3g}; "
        f"Iman-Davenport F = {f['f']:.3f} (df {f['df1']}, {f['df2']}), p = {f['p_f']:.3g}"
        + (f"; Nemenyi critical distance CD = {ranking.cd:.3f}" if ranking.cd is not None else "") + ".</p>",
        ranks.pairs_frame(ranking).style.hide(axis="index").set_caption(html.escape(
            f"Pairs: two-sided Wilcoxon signed-rank test on the {ranking.n_blocks} blocks, Holm-corrected over "
            f"{len(ranking.pairs)} pairs; * significant at alpha {ranking.alpha:g}"
            + (f"; Bayesian signed-rank test with a ROPE of +- {ranking.rope:g}" if ranking.rope is not None else "")
        )).to_html(),
        f"<p>Cliques (no significant difference within): {html.escape(ranks.cliques_text(ranking))}</p>",
    ]
    data = base64.b64encode(ranks.cd_png(ranking)).decode("ascii")
    lines.append(f'<figure><img alt="{ranks.CD_NAME}" src="data:image/png;base64,{data}">'
                 f"<figcaption>{ranks.CD_NAME}: critical-difference diagram</figcaption></figure>")
    return lines


def anytime_html(curves: pd.DataFrame) -> list[str]:
    """The anytime section: per arm the median HV ratio and normalised IGD+ at 10%, 50% and 100% of a call's
    budget (the curves themselves are the figure ``sweep_anytime``)."""
    from harness.report.anytime import arm_table

    table = arm_table(curves)
    caption = ("Anytime quality within an optimizer call: the feasible non-dominated set of the points evaluated so "
               "far, against the call's reference front (median over runs of each run's median over its calls; HV "
               "ratio higher, normalised IGD+ lower is better). Curves: figure sweep_anytime; every checkpoint: "
               "anytime_curves.csv.")
    styler = table.style.hide(axis="index").format(precision=4).set_caption(html.escape(caption))
    return ["<h2>Anytime quality</h2>", styler.to_html()]


def page(records: list[dict], summary: pd.DataFrame, source: "Results | Path", stat: str = "mean",
         ranking=None) -> str:
    """The whole page, as text, for the records of ``source`` (a folder or :class:`harness.results.resultset.Results`);
    with ``ranking`` (:func:`harness.report.ranks.build_ranking`) its section after the summary."""
    if not isinstance(source, Results):
        from harness.results.records import sweep_settings

        source = Results(records, sweep_settings(source), Path(source).name, Path(source))
    results = source
    results_dir = results.path
    ok = sum(r["status"] == "ok" for r in records)
    failed = [r for r in records if r["status"] != "ok"]
    title = f"harness report: {results_dir.resolve().name}"
    parts = [
        f"<h1>{html.escape(title)}</h1>",
        f"<p>{len(records)} records in <code>{html.escape(str(results_dir.resolve()))}</code>: {ok} ok, "
        f"{len(failed)} failed.</p>",
        *[f'<p class="note">note: {html.escape(n)}</p>' for n in summary.attrs.get("notes", [])],
        "<h2>Summary</h2>", summary_html(summary, stat),
    ]
    if ranking is not None:
        parts += ranks_html(ranking)
    if len(summary.attrs.get("anytime", ())):
        parts += anytime_html(summary.attrs["anytime"])
    rows, problem = claims_rows(records, results_dir)
    if rows or problem:
        parts.append("<h2>Claims</h2>")
        parts += [_claims_html(rows)] if rows else []
        parts += [f'<p class="note">{html.escape(problem)}</p>'] if problem else []
    from harness.report.draw import PlotError

    try:
        figures = _figures(results)
    except PlotError as err:
        figures = []
        parts.append(f'<p class="note">no figures: {html.escape(str(err))}</p>')
    if figures:
        parts.append("<h2>Figures</h2>")
        for name, png in figures:
            data = base64.b64encode(png).decode("ascii")
            parts.append(
                f'<figure><img alt="{html.escape(name)}" src="data:image/png;base64,{data}">'
                f"<figcaption>{html.escape(name)}</figcaption></figure>"
            )
    if failed:
        parts.append("<h2>Failed jobs</h2><ul>")
        parts += [f"<li><code>{html.escape(str(r.get('path')))}</code>: {html.escape(str(r.get('error')))}</li>"
                  for r in failed]
        parts.append("</ul>")
    units = declared(records, "metrics")
    described = [f"<li><code>{html.escape(m)}</code>: {html.escape(units[m].get('description') or '')}"
                 f"{' [' + html.escape(units[m]['unit']) + ']' if units[m].get('unit') else ''}</li>"
                 for m in dict.fromkeys(summary["metric"]) if m in units and units[m].get("description")]
    if described:
        parts += ["<h2>Metrics</h2><ul>", *described, "</ul>"]
    body = "\n".join(parts)
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>'
            f"<style>{STYLE}</style></head>\n<body>\n{body}\n</body></html>\n")


def write_html(records: list[dict], summary: pd.DataFrame, out_dir: Path, stat: str = "mean",
               source: "Results | Path | None" = None, ranking=None) -> Path:
    """Write ``report.html`` into ``out_dir`` (the figures and claims of ``source``, a folder or
    :class:`harness.results.resultset.Results`, default ``out_dir``; the rankings section with ``ranking``); return its
    path."""
    path = Path(out_dir) / "report.html"
    atomic_write_text(path, page(records, summary, source if source is not None else Path(out_dir), stat, ranking))
    return path
