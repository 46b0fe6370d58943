"""The bundled optimizers (NCMOGWOA, MOPSO, MOAOA, SQP, and pymoo's through the adapter) as plugins:
conformance, parameters, configs, evaluation counting and budgets, constraints and quality against NSGA-II."""

from __future__ import annotations

import importlib.util
import inspect
import sys
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from harness.api import MOProblem
from harness.checks import ConfigError
from harness.running.measure import MeasuredOptimizer
from harness.running.runner import build
from harness.config import compose
from harness.indicators.standard_problems import standard_problem
from harness.testing import parametrize_with_checks
from optimizers.moaoa import MOAOA
from optimizers.mopso import MOPSO
from optimizers.ncmogwo import NCMOGWO
from optimizers.nsga2 import NSGA2
from optimizers.pymoo_adapter import PymooAlgorithm
from optimizers.sqp import SQP
from problems.validation import ValidationProblem

REPO = Path(__file__).resolve().parent.parent
CLASSES = {"ncmogwo": NCMOGWO, "mopso": MOPSO, "moaoa": MOAOA, "sqp": SQP, "nsga2": NSGA2}
PAPER = ["ncmogwo", "mopso", "moaoa", "sqp"]
#: every config of conf/optimizer and the class it builds
CONFIGS = {"ncmogwo": NCMOGWO, "mopso": MOPSO, "moaoa": MOAOA, "sqp": SQP, "nsga2": PymooAlgorithm, "pymoo": PymooAlgorithm}


def _benchmark_module():
    """``benchmarks/validation_table.py`` (not an installed package), loaded once by path."""
    name = "benchmarks_validation_table"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, REPO / "benchmarks" / "validation_table.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module  # its dataclasses look their module up by name
        spec.loader.exec_module(module)
    return sys.modules[name]


# ---------------------------------------------------------------------------------------------- conformance
# each bundled optimizer at its defaults, one case per check; the failures they declare (by design: see
# their expected_failed_checks) are strict expected failures
@parametrize_with_checks(
    {
        **{name: CLASSES[name]() for name in PAPER},
        "moaoa_relative_span": MOAOA(span="relative"),
        "ncmogwo_grid10": NCMOGWO(n_grid=10),
        "ncmogwo_archive100": NCMOGWO(archive_size=100),
        "nsga2": NSGA2(),
    }
)
def test_bundled_optimizers_conform(optimizer, check):
    check(optimizer)


@pytest.mark.slow
@parametrize_with_checks({name: PymooAlgorithm(name) for name in ("smsemoa", "nsga3", "moead", "rvea", "unsga3", "ctaea", "spea2")})
def test_more_pymoo_algorithms_conform(optimizer, check):
    check(optimizer)


# ---------------------------------------------------------------------------------------------- parameters
BAD_VALUES = {
    "ncmogwo": {"pop_size": 2, "n_iter": 0, "archive_size": 2, "n_grid": 2, "alpha": -0.1, "beta": -1.0,
                "gamma": -1.0, "penalty": -1.0},
    "mopso": {"pop_size": 0, "n_iter": 0, "archive_size": 0, "w": float("nan"), "w_damp": 1.5, "c1": -1.0,
              "c2": -1.0, "n_grid": 0, "alpha": -1.0, "beta": -1.0, "gamma": -1.0, "mu": 1.5},
    "moaoa": {"pop_size": 2, "n_iter": 0, "archive_size": 2, "alpha": 0.0, "mu": float("inf"), "span": "wide",
              "moa_min": -0.1, "moa_max": 1.1, "n_grid": 2, "grid_alpha": -1.0, "beta": -1.0, "gamma": -1.0,
              "penalty": -1.0},
    "sqp": {"n_points": 1, "n_iter": 0, "tol": 0.0, "fd_step": 0.0, "scalarization": "chebyshev",
            "augmentation": 1.0},
    "pymoo": {"algorithm": "nsga4", "pop_size": 1, "n_iter": 0, "eliminate_duplicates": None},
}


@pytest.mark.parametrize("name", [*PAPER, "pymoo"])
def test_every_parameter_is_validated_with_its_key_named(name):
    cls = CONFIGS[name]
    tunables = [p.name for p in inspect.signature(cls).parameters.values() if p.kind is not p.VAR_KEYWORD]
    assert set(BAD_VALUES[name]) == set(tunables), "every constructor argument needs a bad-value case"
    for key, bad in BAD_VALUES[name].items():
        with pytest.raises(ConfigError) as err:
            cls(**{key: bad})
        assert err.value.key == key, f"{name}({key}={bad!r}) blamed {err.value.key!r}"


def test_mopso_mutation_rate_zero_is_rejected_and_moa_range_must_be_ordered():
    with pytest.raises(ConfigError, match="mu"):
        MOPSO(mu=0.0)
    with pytest.raises(ConfigError, match="moa_max"):
        MOAOA(moa_min=0.8, moa_max=0.5)


# ---------------------------------------------------------------------------------------------- configs
@pytest.mark.parametrize("name", list(CONFIGS))
def test_config_file_states_the_constructor_defaults_and_builds(name):
    node = compose([f"optimizer={name}"]).optimizer
    cls = CONFIGS[name]
    assert node._target_ == f"{cls.__module__}.{cls.__name__}"
    defaults = {k: p.default for k, p in inspect.signature(cls).parameters.items() if p.kind is not p.VAR_KEYWORD}
    body = {k: v for k, v in OmegaConf.to_container(node).items() if k != "_target_"}
    assert body == defaults, f"conf/optimizer/{name}.yaml differs from {cls.__name__}'s defaults"
    assert isinstance(build(node, "optimizer"), cls)
    assert sorted(p.stem for p in (REPO / "conf" / "optimizer").glob("*.yaml")) == sorted(CONFIGS)


def test_paper_parameters_are_the_defaults():
    wolves = NCMOGWO()
    assert (wolves.pop_size, wolves.n_iter, wolves.archive_size) == (100, 10, 50)
    assert (wolves.n_grid, wolves.alpha, wolves.beta, wolves.gamma, wolves.penalty) == (30, 0.1, 4.0, 2.0, 1000.0)
    swarm = MOPSO()
    assert (swarm.w, swarm.c1, swarm.c2, swarm.beta, swarm.gamma) == (0.6, 1.2, 2.0, 2.0, 2.0)
    arithmetic = MOAOA()
    assert (arithmetic.alpha, arithmetic.mu, arithmetic.beta, arithmetic.gamma) == (5.0, 0.499, 2.0, 2.0)


# ---------------------------------------------------------------------------------------------- counting
class Recording(MOProblem):
    """A smooth 3-variable, 2-objective problem with one constraint that records every row it evaluates."""

    def __init__(self):
        super().__init__(3, 2, 1, [0.0, 0.0, 0.0], [1.0, 2.0, 4.0])
        self.rows: list[np.ndarray] = []
        self.calls = 0

    def evaluate(self, X):
        self.calls += 1
        self.rows.extend(np.array(X, dtype=float))
        F = np.column_stack([X[:, 0] ** 2 + X[:, 1], (X[:, 0] - 1) ** 2 + X[:, 2] / 4])
        return F, (0.5 - X[:, 1] - X[:, 2])[:, None]


@pytest.mark.parametrize("name", ["ncmogwo", "moaoa"])
def test_one_evaluate_call_per_iteration(name):
    problem = Recording()
    MeasuredOptimizer(CLASSES[name](pop_size=20, n_iter=7), np.random.default_rng(0)).minimize(problem)
    assert problem.calls == 8 and len(problem.rows) == 20 * 8


def test_mopso_evaluates_the_swarm_then_the_mutants_once_per_iteration():
    problem = Recording()
    measured = MeasuredOptimizer(MOPSO(pop_size=20, n_iter=5), np.random.default_rng(0))
    measured.minimize(problem)
    assert problem.calls <= 1 + 2 * 5
    assert measured.n_evals == len(problem.rows) > 20 * 6  # mutants cost evaluations too


def test_sqp_sends_every_point_slsqp_visits_through_the_counted_evaluate(monkeypatch):
    import optimizers.sqp as sqp_module

    visited: list[np.ndarray] = []
    answers: set[tuple] = set()
    real_minimize = sqp_module.scipy_minimize

    def spying_minimize(fun, x0, jac=None, **kwargs):
        def seen_fun(u):
            visited.append(np.clip(np.array(u, dtype=float), 0.0, 1.0))
            return fun(u)

        def seen_jac(u):
            visited.append(np.clip(np.array(u, dtype=float), 0.0, 1.0))
            return jac(u)

        result = real_minimize(seen_fun, x0, jac=seen_jac, **kwargs)
        answers.add(tuple(result.x))
        return result

    monkeypatch.setattr(sqp_module, "scipy_minimize", spying_minimize)
    problem = Recording()
    measured = MeasuredOptimizer(SQP(n_points=6, n_iter=10), np.random.default_rng(1))
    front = measured.minimize(problem)
    assert measured.n_evals == len(problem.rows)
    evaluated = {tuple(np.round(r, 12)) for r in problem.rows}
    xl, width = problem.xl, problem.xu - problem.xl
    missing = [u for u in visited if tuple(np.round(xl + u * width, 12)) not in evaluated]
    assert visited and not missing, f"{len(missing)} points SLSQP asked for were not evaluated by the problem"
    # finite differences are counted: at least n_var extra rows per gradient SLSQP asked for
    assert measured.n_evals >= 6 + 6 * problem.n_var
    # the subproblems reach different answers; how many of them the strict rule G <= 0 keeps depends on the
    # last bits of LAPACK's arithmetic on this CPU (answers on the constraint's boundary), so only one is asked
    assert len(answers) >= 4 and len(front) >= 1


def test_sqp_finite_difference_gradients_match_the_analytic_ones():
    from optimizers.sqp import _Evaluations

    problem = Recording()
    ev = _Evaluations(problem, fd_step=1e-7)
    u = np.array([0.3, 0.6, 1.0])  # at the upper bound of the last variable: backward difference
    dF, dG = ev.jacobians(u)
    x = problem.xl + u * (problem.xu - problem.xl)
    width = problem.xu - problem.xl
    analytic_F = np.array([[2 * x[0], 1.0, 0.0], [2 * (x[0] - 1), 0.0, 0.25]]) * width
    np.testing.assert_allclose(dF, analytic_F, atol=1e-5)
    np.testing.assert_allclose(dG, np.array([[0.0, -1.0, -1.0]]) * width, atol=1e-5)


@pytest.mark.parametrize("scalarization", ["epsilon", "weighted_sum"])
def test_sqp_scalarizations_reach_the_front_of_a_convex_problem(scalarization):
    problem = Recording()
    front = SQP(n_points=12, scalarization=scalarization).minimize(problem, np.random.default_rng(2))
    assert np.all(front.violation <= 1e-9)
    # Pareto set: x1 in [0, 1] and x2 + x3 = 0.5 (the constraint active); a weakly optimal anchor such as
    # (0, 0, 0.7) would not be on it
    np.testing.assert_allclose(front.X[:, 1] + front.X[:, 2], 0.5, atol=1e-3)
    assert len(front) >= 5


# ---------------------------------------------------------------------------------------------- constraints
class QuarterCircle(MOProblem):
    """``min (x1, x2)`` s.t. ``x1^2 + x2^2 >= 1`` on ``[0, 2]^2``: the whole front lies on the constraint."""

    def __init__(self):
        super().__init__(2, 2, 1, [0.0, 0.0], [2.0, 2.0])

    def evaluate(self, X):
        return X.copy(), (1.0 - (X**2).sum(axis=1))[:, None]


@pytest.mark.parametrize("name", PAPER)
def test_front_on_an_active_constraint_is_feasible_and_on_it(name):
    for seed in range(3):
        front = CLASSES[name]().minimize(QuarterCircle(), np.random.default_rng(seed))
        assert np.all(front.violation <= 0), f"{name} seed {seed}: infeasible members in the front"
        radius = np.hypot(front.X[:, 0], front.X[:, 1])
        assert np.median(radius) < 1.05, f"{name} seed {seed}: front is not on the constraint"
        assert len(front) >= 5


@pytest.mark.parametrize("name", PAPER)
def test_srn_fronts_are_feasible(name):
    srn = ValidationProblem("srn", n_front_points=300)
    result = srn.run(MeasuredOptimizer(CLASSES[name](), np.random.default_rng(0)), np.random.default_rng(0))
    assert result.metrics["n_feasible"] == result.metrics["n_front"] >= 5


# ---------------------------------------------------------------------------------------------- quality
def test_pymoo_nsga2_meets_jmetals_published_floor_on_zdt1():
    """docs/validation.md's first literature row at one seed: HV (jMetal's form) above jMetal's 0.65."""
    bench = _benchmark_module()
    source, label, budget, floor, _, archive = bench.LITERATURE_FLOORS[0]
    cell = bench.run_cell(bench.OPTIMIZERS["nsga2"], label, budget, [0], archive)
    assert cell.evals[0] == budget and cell.hv[0] > floor, f"HV {cell.hv[0]:.4f} at {budget} evaluations ({source})"


def test_jmetal_hypervolume_form():
    bench = _benchmark_module()
    reference = np.array([[0.0, 1.0], [1.0, 0.0]])
    assert bench.jmetal_hv(np.array([[0.5, 0.5]]), reference) == pytest.approx(0.25)
    assert bench.jmetal_hv(np.array([[-1.0, 2.0]]), reference) == 0.0  # clipped into [0, 1] as jMetal's inversion
    assert bench.jmetal_hv(np.array([[0.0, 0.0]]), reference) == pytest.approx(1.0)


@pytest.mark.slow
def test_validation_table_runs_and_states_its_tolerances(tmp_path):
    bench = _benchmark_module()
    out = tmp_path / "validation.md"
    assert bench.main(["--seeds", "2", "--out", str(out)]) == 0
    text = out.read_text()
    for heading in ("## Published figures beside ours", "## At the literature budget", "## At the paper's budget",
                    "## Findings"):
        assert heading in text
    assert "Tolerances, set before the runs" in text and "NSGAIIBuilderIT.java" in text
