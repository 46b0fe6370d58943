"""Any pymoo algorithm as a plugin: through the command line, with its keywords passed through and checked,
reference directions for the problem's objectives, the budget spent, and no pymoo import for a config error."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from harness.checks import ConfigError
from harness.config import compose
from harness.running.measure import MeasuredOptimizer
from harness.running.runner import build
from harness.indicators.standard_problems import standard_problem
from optimizers.pymoo_adapter import PymooAlgorithm, reference_directions


def _record(path):
    return json.loads((path / "record.json").read_text())


@pytest.mark.parametrize(
    "args, n_obj",
    [
        (("problem=zdt1", "problem.n_var=10", "optimizer.algorithm=smsemoa"), 2),
        (("problem=dtlz2", "problem.n_obj=3", "optimizer.algorithm=nsga3"), 3),
    ],
)
def test_smsemoa_on_zdt1_and_nsga3_on_three_objective_dtlz2_run_through_the_adapter(cli, args, n_obj):
    out = cli("optimizer=pymoo", *args, "problem.max_evals=2000", "hydra.run.dir=run")
    assert out.returncode == 0, out.stderr
    record = _record(cli.cwd / "run")
    assert record["status"] == "ok" and record["metrics"]["n_evals"] == 2000
    assert record["metrics"]["igd_mean"] < 0.5 and record["metrics"]["n_front"] >= 10
    assert record["config"]["optimizer"]["algorithm"] == args[-1].split("=")[1]


def test_keywords_pass_through_and_a_misspelled_one_is_named(cli):
    out = cli("optimizer=pymoo", "optimizer.algorithm=smsemoa", "+optimizer.n_offsprings=10", "problem=zdt1",
              "problem.max_evals=305", "hydra.run.dir=run")
    assert out.returncode == 0, out.stderr
    assert _record(cli.cwd / "run")["metrics"]["n_evals"] == 305
    for override in ("+optimizer.n_offspring=10", "optimizer.n_offspring=10"):
        out = cli("optimizer=pymoo", override, "problem=zdt1", "hydra.run.dir=bad")
        assert out.returncode == 2 and not (cli.cwd / "bad").exists()
        assert out.stderr.startswith(
            "error: optimizer.n_offspring: unknown key 'n_offspring' for optimizer pymoo; did you mean "
            "'n_offsprings'? valid keys: algorithm, pop_size, n_iter, eliminate_duplicates, "
        ), out.stderr
        assert "Traceback" not in out.stderr
    out = cli("optimizer=pymoo", "optimizer.algorithm=nsga4", "+optimizer.n_offsprings=10", "problem=zdt1")
    assert out.returncode == 2 and out.stderr.startswith("error: optimizer.algorithm: must be one of nsga2, nsga3")
    with pytest.raises(ConfigError, match="not a key of the pymoo adapter .* nor a keyword of pymoo's NSGA2"):
        PymooAlgorithm(n_offspring=10)  # the same check for Python callers, in the constructor


def test_a_config_error_imports_neither_pymoo_nor_scipy():
    code = (
        "import sys\n"
        "from harness.config import compose\n"
        "from harness.running.runner import build\n"
        "from harness.checks import ConfigError\n"
        "for overrides in (['optimizer=pymoo', 'optimizer.algorithm=nsga4'], ['optimizer=nsga2', 'optimizer.pop_size=1'],\n"
        "                  ['optimizer=sqp', 'optimizer.n_points=1']):\n"
        "    try:\n"
        "        build(compose(overrides).optimizer, 'optimizer')\n"
        "    except ConfigError as err:\n"
        "        print(err)\n"
        "print(sorted(m for m in ('pymoo', 'scipy') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.splitlines()
    assert out[0].startswith("optimizer.algorithm: must be one of nsga2, nsga3")
    assert out[1] == "optimizer.pop_size: must be >= 2, got 1"
    assert out[2] == "optimizer.n_points: must be >= 2, got 1"
    assert out[3] == "[]"


def test_own_keys_cannot_be_passed_through_and_moead_refuses_constraints():
    with pytest.raises(ConfigError, match="set by the adapter"):
        PymooAlgorithm("nsga3", ref_dirs=3)
    with pytest.raises(ConfigError, match="handles no constraints; this problem has 2"):
        PymooAlgorithm("moead").minimize(standard_problem("bnh"), np.random.default_rng(0))


def test_reference_directions_are_made_for_the_problems_objectives():
    assert reference_directions(2, 100).shape == (100, 2)
    assert reference_directions(3, 100).shape == (91, 3)
    directions = reference_directions(3, 100)
    directions[0] = 7.0  # a copy: pymoo's survivals write into theirs
    assert reference_directions(3, 100)[0, 0] != 7.0
    front = PymooAlgorithm("nsga3").minimize(standard_problem("dtlz2", n_obj=3, max_evals=1100), np.random.default_rng(0))
    assert front.F.shape[1] == 3


def test_nsga2_preset_is_the_adapter():
    node = compose(["optimizer=nsga2"]).optimizer
    optimizer = build(node, "optimizer")
    assert isinstance(optimizer, PymooAlgorithm) and optimizer.algorithm == "nsga2"
    measured = MeasuredOptimizer(optimizer, np.random.default_rng(0))
    measured.minimize(standard_problem("zdt1", n_var=10))
    assert measured.n_evals == 1100  # 100 x (10 + 1) without a budget, as the other arms
