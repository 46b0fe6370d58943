"""The three documented ways to add an optimizer, run as a user would."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

from harness.testing import check_optimizer
from optimizers.nsga2 import NSGA2

EXAMPLE = Path(__file__).resolve().parent.parent / "docs" / "examples" / "my_optimizers"


def _record(directory: Path) -> dict:
    return json.loads((directory / "record.json").read_text())


def test_bundled_nsga2_passes_the_conformance_suite():
    report = check_optimizer(NSGA2(pop_size=100, n_iter=10))
    assert report["igd_zdt1"] < 0.5 * report["igd_random_search"]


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
