"""The three documented ways to add an optimizer, and a problem from its own folder, run as a user would."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from harness.testing import check_optimizer

EXAMPLE = Path(__file__).resolve().parent.parent / "docs" / "examples" / "my_optimizers"


def _record(directory: Path) -> dict:
    return json.loads((directory / "record.json").read_text())


def test_the_documented_example_plugin_passes_every_conformance_check(monkeypatch):
    monkeypatch.syspath_prepend(str(EXAMPLE))
    from my_optimizers import MutationSearch

    report = check_optimizer(MutationSearch())
    assert report["expected_failures"] == {} and report["n_evals_at_1037"] == 1037


def test_route_b_own_config_dir_and_module_on_pythonpath(cli):
    conf = cli.cwd / "myconf" / "optimizer"
    conf.mkdir(parents=True)
    (conf / "mine.yaml").write_text("_target_: my_optimizers.MutationSearch\npop_size: 20\nn_iter: 5\n")
    out = cli(
        "--config-dir", "myconf", "optimizer=mine", "problem=zdt1", "hydra.run.dir=run",
        env={"PYTHONPATH": str(EXAMPLE)},
    )
    assert out.returncode == 0, out.stderr
    record = _record(cli.cwd / "run")
    assert record["optimizer"] == "mine" and record["status"] == "ok"
    assert record["metrics"]["n_evals"] == 100


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_route_c_installed_package_with_a_search_path_plugin(cli, tmp_path):
    source = tmp_path / "src"
    shutil.copytree(EXAMPLE, source)
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
         "--target", str(target), str(source)],
        check=True, capture_output=True, text=True,
    )
    out = cli("optimizer=mutation_search", "problem=zdt1", "optimizer.n_iter=3", "hydra.run.dir=run",
              env={"PYTHONPATH": str(target)})
    assert out.returncode == 0, out.stderr
    record = _record(cli.cwd / "run")
    assert record["optimizer"] == "mutation_search" and record["metrics"]["n_evals"] == 150


PROBLEM_EXAMPLE = Path(__file__).resolve().parent.parent / "docs" / "examples" / "my_problem"
HARNESS = Path(__file__).resolve().parent.parent / "harness"


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_a_problem_from_its_own_folder_gets_tables_marks_reference_and_figures(cli, tmp_path):
    """The problem counterpart of route b: a problem package outside the repo's packages, declaring a headline
    metric whose direction is max, a run figure and reference values; nothing under harness/ names it."""
    folder = tmp_path / "elsewhere"
    shutil.copytree(PROBLEM_EXAMPLE, folder)
    env = {"PYTHONPATH": str(folder)}
    sweep = ("--config-dir", str(folder / "conf"), "problem=circle", "-m", "optimizer=nsga2,mopso", "seed=range(3)",
             "optimizer.n_iter=3", "hydra.sweep.dir=s")
    out = cli(*sweep, env=env)
    assert out.returncode == 0, out.stderr
    assert "coverage=" in out.stdout and "distance=" in out.stdout  # the headline metrics on every job line

    out = cli(str(cli.cwd / "s"), "--by", "optimizer", "--reference", "circle-paper", module="harness.report", env=env)
    assert out.returncode == 0, out.stderr
    summary = pd.read_csv(cli.cwd / "s" / "summary.csv")
    coverage = summary[summary["metric"] == "coverage"].set_index("optimizer")
    assert coverage["reference_mean"].to_dict() == {"mopso": 0.8, "nsga2": 0.9}
    latex = (cli.cwd / "s" / "summary.tex").read_text()
    # the declared directions head the metrics (coverage "max"); three pairs cannot differ significantly (no
    # signed-rank p below 0.25), so no arm is bold
    assert r"coverage $\uparrow$" in latex and r"distance $\downarrow$" in latex and "\\textbf" not in latex
    assert "reference" in latex and "0.900 (0.050)" in latex and "Reference: an imagined paper" in latex

    run = next((cli.cwd / "s").glob("*optimizer=nsga2*seed=0"))
    out = cli(str(run), module="harness.plot", env=env)
    assert out.returncode == 0, out.stderr
    assert (run / "circle.png").stat().st_size > 5_000

    named = [p for p in HARNESS.rglob("*.py") if "CircleProblem" in p.read_text() or "my_problem" in p.read_text()]
    assert named == []


BARE_PROBLEM = '''
import numpy as np
from harness import MOProblem, RunResult


class Line(MOProblem):
    def __init__(self):
        super().__init__(n_var=2, n_obj=2, n_ieq=0, xl=np.zeros(2), xu=np.ones(2))

    def evaluate(self, X):
        return np.column_stack([X[:, 0], 1 - X[:, 0] + X[:, 1]]), np.zeros((len(X), 0))


class Bare:
    """A problem that declares nothing: no MetricInfo, no figures."""

    name = "bare"

    def run(self, optimizer, rng, progress=None):
        front = optimizer.minimize(Line())
        return RunResult(metrics={"spread": float(np.ptp(front.F[:, 0])), "miss": float(front.F[:, 1].min())})
'''


def test_a_problem_that_declares_no_metrics_shows_its_own_in_the_default_tables(cli, tmp_path):
    folder = tmp_path / "bare"
    (folder / "conf" / "problem").mkdir(parents=True)
    (folder / "bare_problem.py").write_text(BARE_PROBLEM)
    (folder / "conf" / "problem" / "bare.yaml").write_text("_target_: bare_problem.Bare\n")
    out = cli("--config-dir", str(folder / "conf"), "problem=bare", "-m", "optimizer=nsga2", "seed=range(2)",
              "optimizer.n_iter=2", "hydra.sweep.dir=s", env={"PYTHONPATH": str(folder)})
    assert out.returncode == 0, out.stderr
    assert "spread=" in out.stdout and "miss=" in out.stdout  # on the job lines
    summary = pd.read_csv(cli.cwd / "s" / "summary.csv")
    assert {"spread", "miss"} <= set(summary["metric"])


def test_a_plugin_from_its_own_folder_is_reported_against_every_archived_arm_of_table5(cli, capsys):
    """The use the archive is for: only the new arm runs (full length: a changed problem value is refused), and
    the report pairs it seed by seed with the five arms of the committed archive (9 s on 2 cores)."""
    from harness.report import __main__ as report_command

    conf = cli.cwd / "myconf" / "optimizer"
    conf.mkdir(parents=True)
    shutil.copy(EXAMPLE / "my_optimizers" / "conf" / "optimizer" / "mutation_search.yaml", conf / "mine.yaml")
    env = {"PYTHONPATH": str(EXAMPLE)}
    run = cli("--config-dir", "myconf", "+experiment=table5", "optimizer=mine", "-m", "seed=range(1)",
              "hydra.sweep.dir=mine", env=env)
    assert run.returncode == 0, run.stderr
    assert "--against default/table5" in run.stdout + run.stderr  # the sweep names the comparison
    capsys.readouterr()
    assert report_command.main([str(cli.cwd / "mine"), "--against", "default/table5"]) == 0
    assert "joined archive part default/table5: 5 run(s) of 5 arm(s) at the 1 seed(s)" in capsys.readouterr().err
    summary = pd.read_csv(cli.cwd / "mine" / "summary.csv")
    assert set(summary["optimizer"]) == {"mine", "ncmogwo", "mopso", "moaoa", "sqp", "nsga2"}
    assert set(summary.loc[summary["metric"] == "pos_rmse", "n"]) == {1}
