"""The evaluation budget belongs to the task: the schedule, the refusal at the framework's boundary, and every
bundled optimizer spending exactly the budget (and its own settings without one)."""

from __future__ import annotations

import numpy as np
import pytest

from harness.api import Front, MOProblem
from harness.budget import batch_sizes
from harness.running.measure import CountingProblem, MeasuredOptimizer, PluginError
from harness.indicators.standard_problems import standard_problem
from optimizers.moaoa import MOAOA
from optimizers.mopso import MOPSO
from optimizers.ncmogwo import NCMOGWO
from optimizers.pymoo_adapter import PymooAlgorithm
from optimizers.sqp import SQP
from problems.bearing_only.step_problem import StepProblem, StepSettings

OPTIMIZERS = {
    "ncmogwo": NCMOGWO, "mopso": MOPSO, "moaoa": MOAOA, "sqp": SQP,
    "nsga2": lambda: PymooAlgorithm("nsga2"), "smsemoa": lambda: PymooAlgorithm("smsemoa"),
    "nsga3": lambda: PymooAlgorithm("nsga3"),
}


def test_batch_sizes_pay_for_the_budget_exactly():
    assert batch_sizes(100, 10, None) == [100] * 11
    assert batch_sizes(100, 3, 1100) == [100] * 11  # n_iter is the budget's to decide
    assert batch_sizes(100, 10, 1037) == [100] * 10 + [37]
    assert batch_sizes(100, 10, 40) == [40]
    for budget in (1, 99, 100, 101, 5185):
        assert sum(batch_sizes(100, 10, budget)) == budget


def test_max_evals_is_validated():
    standard_problem("zdt1", max_evals=5)
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="max_evals"):
            standard_problem("zdt1", max_evals=bad)


class Overspending:
    """Evaluates three times its budget, in three batches; optionally swallows the refusal."""

    def __init__(self, swallow: bool = False):
        self.swallow = swallow

    def minimize(self, problem, rng):
        X = problem.xl + rng.random((problem.max_evals, problem.n_var)) * (problem.xu - problem.xl)
        answer = Front.from_evaluation(problem, X)
        for _ in range(2):
            try:
                problem.evaluate(X)
            except Exception:
                if not self.swallow:
                    raise
        return answer


@pytest.mark.parametrize("swallow", [False, True])
def test_evaluations_past_the_budget_are_refused_in_one_line_naming_it(swallow):
    measured = MeasuredOptimizer(Overspending(swallow), np.random.default_rng(0), name="greedy")
    with pytest.raises(PluginError) as err:
        measured.minimize(standard_problem("zdt1", max_evals=50))
    assert str(err.value) == (
        "optimizer 'greedy' exceeded the evaluation budget of 50 per call (max_evals): asked for 50 more after 50"
    )


def test_the_refused_batch_is_not_evaluated():
    counted = CountingProblem(standard_problem("zdt1", max_evals=10))
    counted.evaluate(np.zeros((8, 30)))
    with pytest.raises(PluginError):
        counted.evaluate(np.zeros((3, 30)))
    assert counted.n_evals == 8


def _step_problem(max_evals):
    settings = StepSettings(5.0, 30.0, -np.radians(15), np.radians(15), 0.01, 0.2, None, 50.0, 0.1, max_evals=max_evals)
    return StepProblem(settings, 120.0, 80.0, 0.5, 500.0, 500.0)


PROBLEMS = {
    "zdt1": lambda budget: standard_problem("zdt1", n_var=10, max_evals=budget),
    "bnh": lambda budget: standard_problem("bnh", max_evals=budget),
    "step": _step_problem,
}


@pytest.mark.parametrize("name", list(OPTIMIZERS))
@pytest.mark.parametrize("problem", list(PROBLEMS))
def test_every_bundled_optimizer_spends_exactly_the_budget(name, problem):
    for budget in (1100, 1037, 250, 7):
        measured = MeasuredOptimizer(OPTIMIZERS[name](), np.random.default_rng(budget))
        front = measured.minimize(PROBLEMS[problem](budget))
        assert measured.n_evals == budget, f"{name} on {problem} spent {measured.n_evals} of {budget}"
        assert len(front) >= 1


@pytest.mark.parametrize("name", ["ncmogwo", "moaoa", "nsga2"])
def test_without_a_budget_the_own_settings_decide(name):
    optimizer = {"ncmogwo": NCMOGWO, "moaoa": MOAOA, "nsga2": lambda **k: PymooAlgorithm("nsga2", **k)}[name]
    measured = MeasuredOptimizer(optimizer(pop_size=20, n_iter=7), np.random.default_rng(0))
    measured.minimize(standard_problem("zdt1", n_var=10))
    assert measured.n_evals == 20 * 8


class Recording(MOProblem):
    """ZDT1 (10 variables) that records the size of every evaluate call."""

    def __init__(self, max_evals):
        self.inner = standard_problem("zdt1", n_var=10)
        super().__init__(10, 2, 0, self.inner.xl, self.inner.xu, max_evals)
        self.batches: list[int] = []

    def evaluate(self, X):
        self.batches.append(len(X))
        return self.inner.evaluate(X)


def test_mopso_mutants_count_against_the_budget_and_shorten_the_run():
    problem = Recording(1100)
    MeasuredOptimizer(MOPSO(), np.random.default_rng(0)).minimize(problem)
    swarm = [b for b in problem.batches[1:] if b == 100]
    assert sum(problem.batches) == 1100
    assert len(swarm) < 10  # the mutants took what ten swarm iterations would have needed


def test_the_last_batch_is_truncated_for_population_optimizers():
    for optimizer in (NCMOGWO(), MOAOA()):
        problem = Recording(1037)
        MeasuredOptimizer(optimizer, np.random.default_rng(0)).minimize(problem)
        assert problem.batches == [100] * 10 + [37]


def test_sqp_stops_mid_subproblem_at_the_budget_and_uses_a_larger_one():
    fronts = {}
    for budget in (300, 3000):
        measured = MeasuredOptimizer(SQP(), np.random.default_rng(0))
        fronts[budget] = measured.minimize(standard_problem("zdt1", n_var=10, max_evals=budget))
        assert measured.n_evals == budget
    assert len(fronts[3000]) > len(fronts[300])  # the leftover budget buys further sweeps
