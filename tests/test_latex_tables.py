"""``summary.tex`` goes into a paper unchanged: ``\\input{summary.tex}`` compiles in a plain ``article`` that loads
what the file's first line says it needs, within ``\\textwidth`` (no ``Overfull \\hbox``); headers are readable
names with units, what every run shares is in the caption, there is a ``\\label``, and bold only where the marks
say an arm differs. The compiling tests need ``pdflatex`` (Debian's texlive-latex-base and
texlive-latex-recommended; .ci/run installs them) and skip, saying so, without it."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from harness import report
from harness.api import declarations
from harness.results.records import read_records, write_record
from harness.report.html import summary_html
from harness.report.latex import BOOKTABS, default_label
from problems.validation import ValidationProblem
from tests.conftest import run_cli

PDFLATEX = shutil.which("pdflatex")
needs_pdflatex = pytest.mark.skipif(
    PDFLATEX is None,
    reason="no pdflatex: install texlive-latex-base and texlive-latex-recommended (apt-get install) to compile "
           "the tables",
)
NEEDS = re.compile(r"\\usepackage(?:\[[^\]]*\])?\{[^}]+\}")


def needed_packages(tex: str) -> list[str]:
    """The packages the first line of ``tex`` names; it must be the needs-comment."""
    first = tex.splitlines()[0]
    assert first.startswith("% needs \\usepackage{booktabs}"), first
    return NEEDS.findall(first)


def compile_in_article(tex: str, where: Path) -> tuple[int, str]:
    """``\\input{summary.tex}`` in a minimal article with the needed packages: (pdflatex's return code, its log)."""
    where.mkdir(parents=True, exist_ok=True)
    (where / "summary.tex").write_text(tex)
    packages = "".join(dict.fromkeys([BOOKTABS, *needed_packages(tex)]))
    (where / "paper.tex").write_text(
        f"\\documentclass{{article}}\n{packages}\n\\begin{{document}}\n\\input{{summary.tex}}\n\\end{{document}}\n"
    )
    done = subprocess.run([PDFLATEX, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", "paper.tex"],
                          cwd=where, capture_output=True, text=True, timeout=120)
    return done.returncode, (where / "paper.log").read_text(errors="replace")


def assert_compiles_within_the_text_width(tex: str, where: Path) -> None:
    code, log = compile_in_article(tex, where)
    errors = [line for line in log.splitlines() if line.startswith("!")]
    assert code == 0 and not errors, errors or log[-3000:]
    assert "Overfull \\hbox" not in log, [line for line in log.splitlines() if "Overfull" in line]


def body(tex: str) -> str:
    return tex[tex.index("\\midrule"):tex.index("\\bottomrule")]


def caption_of(tex: str) -> str:
    return tex[tex.index("\\caption{"):tex.index("\\label{")]


# ------------------------------------------------------------------------------------------- the sweeps
@pytest.fixture(scope="module")
def bearing_only(tmp_path_factory) -> Path:
    where = tmp_path_factory.mktemp("bearing_only")
    out = run_cli("-m", "seed=range(3)", "optimizer=ncmogwo,mopso", "problem.duration=2", "hydra.sweep.dir=bo",
                  cwd=where)
    assert out.returncode == 0, out.stderr
    return where / "bo"


@pytest.fixture(scope="module")
def zdt1(tmp_path_factory) -> Path:
    where = tmp_path_factory.mktemp("zdt1")
    out = run_cli("problem=zdt1", "problem.max_evals=2000", "-m", "optimizer=nsga2,ncmogwo", "seed=range(3)",
                  "hydra.sweep.dir=z", cwd=where)
    assert out.returncode == 0, out.stderr
    return where / "z"


@needs_pdflatex
@pytest.mark.parametrize("sweep", ["bearing_only", "zdt1"])
def test_the_default_table_compiles_in_a_plain_article_within_the_text_width(sweep, request, tmp_path):
    folder = request.getfixturevalue(sweep)
    assert_compiles_within_the_text_width((folder / "summary.tex").read_text(), tmp_path)


def test_the_default_bearing_only_table_reads_as_a_paper_table(bearing_only):
    tex = (bearing_only / "summary.tex").read_text()
    assert needed_packages(tex) == [BOOKTABS]
    assert "\\label{tab:bo}" in tex  # the folder's name
    head = tex[tex.index("\\toprule"):tex.index("\\midrule")]
    for header in ("pos. RMSE $\\downarrow$", "[m]", "bias RMSE $\\downarrow$", "[deg]", "GD $\\downarrow$"):
        assert header in head, header
    assert "pos\\_rmse" not in tex and "evals\\_per\\_call" not in tex and "bearing\\_only &" not in tex
    caption = caption_of(tex)
    # every run spent the budget and ran the one problem: said once in the caption, no column of it
    assert "Every run: problem bearing\\_only; evaluations per call 1100." in caption
    assert "1100" not in body(tex)
    for said in ("Mean (standard deviation) over runs, 3 per arm", "control mopso",
                 "Wilcoxon signed-rank test on the runs paired by seed", "$\\alpha = 0.05$ after Holm correction",
                 "$A_{12}$ of the runs outside [0.44, 0.56]", "$\\downarrow$ lower is better"):
        assert said in caption, said
    # three pairs: no signed-rank p below 0.25, every mark is "=", so no arm is bold
    assert "$=$" in body(tex) and "$+$" not in body(tex) and "$-$" not in body(tex)
    assert "\\textbf" not in tex and "Bold" not in caption


def test_the_html_table_has_the_same_readable_headers(bearing_only):
    html = summary_html(report.build_summary(read_records(bearing_only)))
    for header in (">pos. RMSE ↓</th>", ">[m]</th>", ">bias RMSE ↓</th>", ">[deg]</th>"):
        assert header in html, header
    assert "pos_rmse" not in html and "every run: problem bearing_only, evaluations per call 1100" in html


# ------------------------------------------------------------------------------------ without pdflatex
def _record(optimizer: str, seed: int, igd: float, hv: float, **metrics) -> dict:
    return {
        "problem": "zdt1", "optimizer": optimizer, "seed": seed, "status": "ok", "error": None,
        "metrics": {"igd": igd, "hv": hv, **metrics}, "config": {"seed": seed, "problem": {}, "optimizer": {}},
        "declarations": declarations(ValidationProblem("zdt1", n_front_points=2)),
    }


def _summary(folder: Path, seeds: int, **kwargs):
    """Two arms on ``seeds`` pairs: b has the lower igd and hv than the control a in every pair (by a margin
    that leaves no overlap), every run 1100 evaluations per call."""
    for seed in range(seeds):
        write_record(folder / f"a{seed}", _record("a", seed, 3.0 + seed / 10, 0.7 + seed / 100, evals_per_call=1100))
        write_record(folder / f"b{seed}", _record("b", seed, 1.0 + seed / 10, 0.3 + seed / 100, evals_per_call=1100))
    return report.build_summary(read_records(folder), metrics=["igd", "hv", "evals_per_call"], **kwargs)


def test_a_constant_metric_is_in_the_caption_not_the_body(tmp_path):
    tex = report.to_latex(_summary(tmp_path, 3))
    assert "evaluations per call 1100" in caption_of(tex)
    assert "1100" not in body(tex) and "evaluations per call" not in tex[tex.index("\\toprule"):]
    assert "IGD $\\downarrow$" in tex and "HV $\\uparrow$" in tex


def test_the_first_line_says_what_it_needs_and_a_label_follows_the_caption(tmp_path):
    summary = _summary(tmp_path, 3)
    tex = report.to_latex(summary)
    assert tex.splitlines()[0] == "% needs \\usepackage{booktabs}"
    assert "\\label{tab:zdt1-optimizer}" in tex  # the fixed problem and the arms' key
    assert "\\label{tab:mine}" in report.to_latex(summary, label="tab:mine")
    assert default_label(summary, tmp_path / "table5") == "tab:table5"
    assert default_label(summary, tmp_path / "2026-12-13_10-00-00.123456") == "tab:zdt1-optimizer"
    written = report.write_tables(summary, tmp_path / "out", label="tab:override")
    assert "\\label{tab:override}" in written[1].read_text()


def test_nothing_is_bold_where_every_mark_is_equal_and_the_best_is_where_the_rule_says_it_differs(tmp_path):
    equal = _summary(tmp_path / "three", 3)  # three pairs: the test cannot reach 0.05
    assert set(equal.loc[(equal["optimizer"] == "b") & equal["metric"].isin(["igd", "hv"]), "mark"]) == {"="}
    tex, html = report.to_latex(equal), summary_html(equal)
    assert "\\textbf" not in tex and "Bold" not in tex and "font-weight: bold" not in html and "in bold" not in html

    differs = _summary(tmp_path / "six", 6)  # six pairs, all one way: b is better on igd, worse on hv
    marks = differs[differs["optimizer"] == "b"].set_index("metric")["mark"]
    assert marks["igd"] == "+" and marks["hv"] == "-"
    tex, html = report.to_latex(differs), summary_html(differs)
    rows = {line.split(" & ")[0]: line.split(" & ")[1:] for line in body(tex).splitlines()[1:]}
    assert rows["b"][0].startswith("\\textbf{") and not rows["a"][0].startswith("\\textbf{")  # igd: b, marked +
    assert rows["a"][1].startswith("\\textbf{") and not rows["b"][1].startswith("\\textbf{")  # hv: the control
    assert "Bold: the best arm of a metric where the marks say it differs" in caption_of(tex)
    style = html[:html.index("</style>")]
    assert set(re.findall(r"#T_\w+?_(row\d+_col\d+)", style)) == {"row1_col1", "row0_col2"}  # the same two cells


@needs_pdflatex
def test_a_wide_table_still_fits(tmp_path):
    """Many metrics and arms: the table turns (metrics as rows) or shrinks, and says what it then needs."""
    declared = declarations(ValidationProblem("zdt1", n_front_points=2))
    names = [f"metric_{i}_{'x' * i}" for i in range(12)]
    for arm in ("alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta"):
        for seed in range(4):
            metrics = {name: 1000.0 / (i + 1) + seed + len(arm) / 7 for i, name in enumerate(names)}
            record = {**_record(arm, seed, 0.1, 0.2), "metrics": metrics, "declarations": declared}
            write_record(tmp_path / "runs" / f"{arm}{seed}", record)
    summary = report.build_summary(read_records(tmp_path / "runs"), everything=True)
    tex = report.to_latex(summary)
    assert " & alpha & beta & delta & epsilon" in tex  # turned: metrics as rows, the arms as columns
    assert_compiles_within_the_text_width(tex, tmp_path / "paper")
    assert ("\\resizebox" in tex) == ("\\usepackage{graphicx}" in tex.splitlines()[0])
