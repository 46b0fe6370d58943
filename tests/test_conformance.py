"""The conformance suite catches plugins that break the contract, each with the check named, reports every
failure at once, and turns expected failures into strict xfails."""

from __future__ import annotations

import numpy as np
import pytest

from harness import Front
from harness.indicators.dominance import constrained_nondominated_mask
from harness.testing import CHECK_NAMES, CHECKS, check_optimizer, parametrize_with_checks
from optimizers.mopso import MOPSO
from optimizers.nsga2 import NSGA2

CHECK = {check.name: check for check in CHECKS}


class Wrapping:
    """Delegates to MOPSO (fast, and it passes every check) and then breaks the answer, or the way it spends
    the budget, in one way or more."""

    def __init__(self, *breakages):
        self.inner = MOPSO()
        self.breakages = breakages
        self.calls = 0

    def minimize(self, problem, rng):
        self.calls += 1
        front = None
        for breakage in self.breakages:
            front = breakage(self, front, problem, rng)
        return front if front is not None else self.inner.minimize(problem, rng)


def _random(problem, rng, n):
    X = problem.xl + rng.random((n, problem.n_var)) * (problem.xu - problem.xl)
    F, G = problem.evaluate(X)
    keep = constrained_nondominated_mask(F, G)
    return Front(X[keep], F[keep], G[keep])


def _answer(self, front, problem, rng):
    return front if front is not None else self.inner.minimize(problem, rng)


def nan_objectives(self, front, problem, rng):
    front = _answer(self, front, problem, rng)
    F = front.F.copy()
    F[0, 0] = np.nan
    return Front(front.X, F, front.G)


def wrong_shape(self, front, problem, rng):
    front = _answer(self, front, problem, rng)
    return Front(front.X, front.F[:, :1], front.G)


def outside_bounds(self, front, problem, rng):
    front = _answer(self, front, problem, rng)
    X = front.X.copy()
    X[0] = problem.xu + 1.0
    return Front(X, *problem.evaluate(X))


def made_up_objectives(self, front, problem, rng):
    front = _answer(self, front, problem, rng)
    return Front(front.X, front.F - 1.0, front.G)


def dominated_members(self, front, problem, rng):
    front = _answer(self, front, problem, rng)
    X = np.vstack([front.X, problem.xu])
    return Front(X, *problem.evaluate(X))


def unseeded(self, front, problem, rng):
    return self.inner.minimize(problem, np.random.default_rng())


def ignores_seed(self, front, problem, rng):
    return self.inner.minimize(problem, np.random.default_rng(0))


def stateful(self, front, problem, rng):
    return self.inner.minimize(problem, np.random.default_rng([self.calls, int(rng.integers(1000))]))


def no_effort(self, front, problem, rng):
    return _random(problem, rng, 3)


def overspends(self, front, problem, rng):
    """Three times the budget."""
    for _ in range(3):
        front = _random(problem, rng, problem.max_evals or 100)
    return front


def ignores_the_budget(self, front, problem, rng):
    """Always 1000 evaluations, whatever the task's budget (and refused where that is less)."""
    return _random(problem, rng, 1000)


def evaluates_outside(self, front, problem, rng):
    problem.evaluate(problem.xu[None, :] + 1.0)
    return _answer(self, front, problem, rng)


def assumes_unit_box(self, front, problem, rng):
    """Samples in [0, 1]^n and clips: right on ZDT1, wrong in any other box."""
    X = np.clip(rng.random((problem.max_evals or 100, problem.n_var)), problem.xl, problem.xu)
    F, G = problem.evaluate(X)
    keep = constrained_nondominated_mask(F, G)
    return Front(X[keep], F[keep], G[keep])


def worse_with_more_budget(self, front, problem, rng):
    """Spends the budget, but the larger it is the fewer evaluations its answer uses."""
    budget = problem.max_evals or 1100
    useful = max(2, 1100 * 200 // budget)
    answer = _random(problem, rng, useful)
    _random(problem, rng, budget - useful)
    return answer


def collapses(self, front, problem, rng):
    """Keeps only the member best in the first objective: a degenerate front."""
    front = _answer(self, front, problem, rng)
    best = int(np.argmin(front.F[:, 0]))
    return Front(front.X[best : best + 1], front.F[best : best + 1], front.G[best : best + 1])


def loses_the_least_violating(self, front, problem, rng):
    """With no feasible point, returns the most violating one it saw."""
    front = _answer(self, front, problem, rng)
    if np.any(front.violation <= 0):
        return front
    X = problem.xl + rng.random((20, problem.n_var)) * (problem.xu - problem.xl)
    F, G = problem.evaluate(X)
    worst = int(np.argmax(Front(X, F, G).violation))
    return Front(X[worst : worst + 1], F[worst : worst + 1], G[worst : worst + 1])


def two_objectives_only(self, front, problem, rng):
    if problem.n_obj != 2:
        raise ValueError("only two objectives are supported")
    return _answer(self, front, problem, rng)


@pytest.mark.parametrize(
    "breakage, check",
    [
        (nan_objectives, "front"),
        (wrong_shape, "front"),
        (outside_bounds, "front"),
        (made_up_objectives, "front"),
        (dominated_members, "front"),
        (unseeded, "determinism"),
        (ignores_seed, "determinism"),
        (stateful, "no_state"),
        (no_effort, "quality"),
        (overspends, "budget"),
        (ignores_the_budget, "budget"),
        (evaluates_outside, "evaluated_in_bounds"),
        (assumes_unit_box, "negative_bounds"),
        (worse_with_more_budget, "more_budget"),
        (collapses, "spread"),
        (loses_the_least_violating, "infeasible"),
    ],
)
def test_broken_plugins_are_caught_by_the_check_named(breakage, check):
    with pytest.raises(AssertionError) as err:
        CHECK[check](Wrapping(breakage))
    assert str(err.value).startswith(f"[{check}]")


def test_a_check_the_plugin_crashes_in_is_reported_as_that_check():
    with pytest.raises(AssertionError) as err:
        check_optimizer(Wrapping(two_objectives_only))
    assert err.value.args[0].splitlines()[1:] == [
        "[three_objectives] raised ValueError: only two objectives are supported"
    ]


def test_overspending_is_refused_with_the_budget_named():
    with pytest.raises(AssertionError, match=r"^\[budget\] optimizer 'Wrapping' exceeded the evaluation budget of 1037"):
        CHECK["budget"](Wrapping(overspends))


def test_check_optimizer_reports_every_failed_check_not_only_the_first():
    with pytest.raises(AssertionError) as err:
        check_optimizer(Wrapping(collapses, unseeded))
    message = str(err.value)
    failed = [line.split("]")[0].lstrip("[") for line in message.splitlines()[1:]]
    assert {"spread", "determinism"} <= set(failed)
    assert message.splitlines()[0].endswith(f"of {len(CHECKS)} conformance checks failed for Wrapping:")


def test_expected_failures_are_reported_without_failing_and_must_be_known_checks():
    # one member: the corner f1 = 0 that every seed finds, so determinism's "different seeds differ" fails too
    one_member = dict.fromkeys(("spread", "negative_bounds", "quality", "determinism"), "keeps one member by design")
    report = check_optimizer(Wrapping(collapses), expected_failed_checks=one_member)
    assert set(report["expected_failures"]) == set(one_member)
    assert report["expected_failures"]["spread"].startswith("[spread]")
    report = check_optimizer(MOPSO(), expected_failed_checks={"quality": "not really"})
    assert report["unexpected_passes"] == ["quality"]
    with pytest.raises(ValueError, match="unknown checks"):
        check_optimizer(MOPSO(), expected_failed_checks={"speed": "?"})


def test_parametrize_with_checks_gives_one_case_per_check_with_strict_expected_failures():
    mark = parametrize_with_checks({"a": NSGA2(), "b": NSGA2()}, expected_failed_checks={"b": {"spread": "why"}})
    assert mark.args[0] == "optimizer, check"
    params = mark.args[1]
    assert [p.id for p in params[: len(CHECKS)]] == [f"a-{name}" for name in CHECK_NAMES]
    (xfail,) = [p for p in params if p.marks]
    assert xfail.id == "b-spread"
    assert xfail.marks[0].kwargs == {"strict": True, "reason": "why"}


@parametrize_with_checks({"random_search_with_budget": Wrapping(no_effort)}, expected_failed_checks={
    "random_search_with_budget": {
        "quality": "three random points", "spread": "three random points",
        "negative_bounds": "three random points", "three_objectives": "three random points",
        "budget": "spends 3 evaluations",
    }
})
def test_the_helper_runs_as_a_plugin_author_would(optimizer, check):
    check(optimizer)
