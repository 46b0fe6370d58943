"""``python -m harness.report DIR --html``: one self-contained page, rendered in headless Chromium (Debian's
``chromium``; .ci/run installs it): the tables and figures show, the screenshot is not blank, no console
errors. Skips, saying why, where no browser is installed."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from harness.results.records import read_records

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="no headless browser: install Debian's chromium (apt-get install chromium) to render the page"
)
#: as root, Chromium needs these to start headless, alone and offline
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--enable-logging=stderr", "--v=0")
#: appended to a copy of the page (the page itself runs no script): what a reader would see, counted
CHECK = """<script>
window.addEventListener("load", () => {
  const images = [...document.images];
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0)).length;
  const rows = document.querySelectorAll("table tbody tr").length;
  document.body.setAttribute("data-check", `tables=${document.querySelectorAll("table").length} rows=${rows} images=${images.length} broken=${broken}`);
});
</script>"""


def _chromium(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    profile = tmp_path / f"profile{len(list(tmp_path.glob('profile*')))}"
    return subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args], capture_output=True, text=True,
                          timeout=180)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    from tests.conftest import run_cli

    where = tmp_path_factory.mktemp("html")
    out = run_cli("problem=zdt1", "optimizer.n_iter=3", "-m", "optimizer=nsga2,mopso", "seed=range(3)",
                  "hydra.sweep.dir=s", cwd=where)
    assert out.returncode == 0, out.stderr
    return where / "s"


def test_the_page_is_self_contained(sweep, cli):
    out = cli(str(sweep), "--html", module="harness.report")
    assert out.returncode == 0, out.stderr
    page = (sweep / "report.html").read_text()
    assert str(sweep / "report.html") in out.stdout
    # the summary and the anytime quality's table (zdt1 declares its front, so every call is scored)
    assert page.count("<table") == 2 and "Anytime quality" in page
    assert page.count("src=\"data:image/png;base64,") >= 1  # the box plots
    assert not re.search(r'(src|href)="(?!data:)', page)  # nothing to fetch: it opens from the disk
    assert "<script" not in page
    assert "against the control mopso" in page and "IGD ↓</th>" in page and "↓ lower is better" in page
    # three pairs: no signed-rank p below 0.25, so no arm differs by the rule and nothing is bold
    assert "font-weight: bold" not in page and "in bold" not in page


@needs_chromium
def test_chromium_shows_the_tables_and_figures_without_console_errors(sweep, cli, tmp_path):
    from matplotlib.image import imread

    assert cli(str(sweep), "--html", module="harness.report").returncode == 0
    page = sweep / "report.html"
    shot = tmp_path / "shot.png"
    rendered = _chromium(tmp_path, "--window-size=1280,1600", f"--screenshot={shot}", page.as_uri())
    assert rendered.returncode == 0 and shot.exists(), rendered.stderr[-2000:]
    assert ":CONSOLE" not in rendered.stderr, [line for line in rendered.stderr.splitlines() if ":CONSOLE" in line]
    pixels = imread(shot)[..., :3]
    ink = (pixels.mean(axis=2) < 0.9).mean()
    assert pixels.std() > 0.05 and ink > 0.01, (pixels.std(), ink)  # not a blank page
    checked = tmp_path / "checked.html"
    checked.write_text(page.read_text().replace("</body>", CHECK + "</body>"))
    dom = _chromium(tmp_path, "--virtual-time-budget=10000", "--dump-dom", checked.as_uri())
    found = re.search(r'data-check="tables=(\d+) rows=(\d+) images=(\d+) broken=(\d+)"', dom.stdout)
    assert found, dom.stdout[-2000:] + dom.stderr[-2000:]
    tables, rows, images, broken = map(int, found.groups())
    assert tables == 2 and rows == 4  # the summary and the anytime table: one row per arm each
    assert images == page.read_text().count("<img") >= 1 and broken == 0
    assert ":CONSOLE" not in dom.stderr


def test_claims_a_problem_declares_are_on_the_page(tmp_path, monkeypatch):
    from harness.report import build_summary, html as report_html
    from harness.report.html import page
    from tests.conftest import run_cli

    monkeypatch.setattr(report_html, "_figures", lambda results: [])  # the claims alone: the figures are tested above

    out = run_cli("+experiment=table2", "-m", "seed=range(3)", "problem.duration=2", "optimizer.pop_size=10",
                  "optimizer.n_iter=2", "hydra.sweep.dir=t2", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    records = read_records(tmp_path / "t2")
    text = page(records, build_summary(records, ["problem.mode"]), tmp_path / "t2")
    assert "<h2>Claims</h2>" in text and "closed loop has lower position error than open loop" in text
    assert re.search(r">(holds|does not hold|not judged)<", text)
