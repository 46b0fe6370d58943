"""The conformance suite for optimizer plugins, as scikit-learn's ``check_estimator`` and
``parametrize_with_checks``.

One pytest case per check, in a plugin's own tests::

    from harness.testing import parametrize_with_checks

    @parametrize_with_checks({"mine": MyOptimizer()})
    def test_conformance(optimizer, check):
        check(optimizer)

or every check at once, every failure reported (not only the first)::

    from harness.testing import check_optimizer
    check_optimizer(MyOptimizer())

A check raises ``AssertionError`` whose message starts with its name in brackets (``[budget] ...``) and
returns what it measured. A check an optimizer fails by design (faithful to its reference, say) is listed in
``expected_failed_checks`` (name -> reason, as scikit-learn's argument of that name): ``check_optimizer``
then reports it without failing, and ``parametrize_with_checks`` marks the case as a strict expected failure,
so that the list stays true (a listed check that passes fails the test). Without the argument, the
optimizer's own declaration is used: an ``expected_failed_checks`` attribute or property (name -> reason), as
the bundled NCMOGWOA, MOAOA and the pymoo adapter declare theirs.

The checks (:data:`CHECKS`), on the standard problems of :mod:`harness.indicators.standard_problems`. Budgets are the
task's, set on the problem (``max_evals``), as every comparison sets them: :data:`BUDGET` evaluations (the
paper's 100 x (10 + 1)) or five times that where convergence is judged. Thresholds are stated beside them.

- ``interface``: the optimizer has ``minimize(problem, rng)``.
- ``front``: on ZDT1 (10 variables) and the constrained BNH the answer is a :class:`harness.Front` of the
  right shapes, finite, inside the bounds, with ``F`` and ``G`` equal to what the problem gives for ``X``
  (no made-up values), its feasible members mutually non-dominated.
- ``feasible``: on BNH, if the optimizer evaluated a feasible point, its front holds a feasible member.
- ``evaluated_in_bounds``: every point the optimizer *evaluated* (not only those it returned) lies in the box,
  on ZDT1, BNH and the negative box below.
- ``budget``: on ZDT1 with budgets of 1037 and 5 x 1037 evaluations (not multiples of a population of 100),
  the optimizer never asks for more than the budget (the runner would refuse it) and spends at least
  :data:`BUDGET_SPENT` of it: the budget, not the optimizer's own settings, decides when it stops.
- ``more_budget``: on ZDT1 (10 variables) and two-objective DTLZ2, the median IGD over three seeds at 5 x
  :data:`BUDGET` is at most :data:`MORE_BUDGET_SLACK` times that at :data:`BUDGET` (no worse with more
  budget; the slack absorbs seed noise and the floor an archive's size sets).
- ``spread``: on ZDT1 and ZDT2 (10 variables) at 5 x :data:`BUDGET`, the front (median over three seeds)
  spans at least :data:`MIN_EXTENT` of the true front's extent in every objective: not degenerate.
- ``negative_bounds``: on ZDT1 seen through a box with every lower bound negative and widths 1, 2 and 4
  (:func:`harness.indicators.standard_problems.negative_box`), the front is valid and its IGD at most
  :data:`QUALITY_RATIO` times that of random search: the optimizer does not assume ``xl = 0`` or a unit box.
- ``infeasible``: on a problem no point satisfies (:class:`harness.indicators.standard_problems.AllInfeasible`), the
  optimizer returns a valid front holding the least-violating point it evaluated.
- ``three_objectives``: on three-objective DTLZ2 (12 variables) at 5 x :data:`BUDGET`, the front is valid and
  its GD (mean distance of its members to the true front) at most :data:`QUALITY_RATIO` times that of random
  search's non-dominated set at the same evaluations (GD, not IGD: it judges convergence without rewarding
  the number of points, which an archive caps).
- ``determinism``: the same seed gives bit-identical fronts; different seeds give different ones.
- ``no_state``: calls in between (another seed; DTLZ2, another problem size) do not change what a seed gives.
- ``quality``: on ZDT1 (10 variables) at :data:`BUDGET`, the front's IGD is at most :data:`QUALITY_RATIO` times
  that of uniform random search spending the same number of evaluations.
- ``warm_start``: for an optimizer that declares ``supports_warm_start = True`` (none other is called with
  the keyword, and the check passes for it at once): handed a front as the framework hands it
  (:func:`harness.running.measure.carried_front`: another seed's ZDT1 front moved into the negative box, and a front of
  more members than a population holds), a call stays within the budget, spends at least
  :data:`BUDGET_SPENT` of it, evaluates only points in the box and returns a valid front; the same seed and
  front give the same answer, and the answer is not the cold call's of that seed (the seeds are used).

IGD and GD are the mean forms (pymoo's and moocore's). The whole suite runs each optimizer about thirty times,
mostly at 1100 evaluations.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from harness.api import Front, MOProblem
from harness.budget import BudgetExceeded
from harness.indicators.dominance import nondominated_mask
from harness.running.measure import CountingProblem, PluginError, carried_front, check_front, supports_warm_start
from harness.indicators.metrics import gd_mean, igd_mean
from harness.indicators.standard_problems import AllInfeasible, Rebox, negative_box, standard_problem, true_front

#: the task's budget in the checks: the paper's population 100 x (10 iterations + the initial population)
BUDGET = 1100
#: the least fraction of a budget an optimizer must spend (``budget``)
BUDGET_SPENT = 0.9
#: the largest accepted ratio of median IGD at 5 x BUDGET to that at BUDGET (``more_budget``)
MORE_BUDGET_SLACK = 1.25
#: the least extent of a front, per objective, as a fraction of the true front's (``spread``)
MIN_EXTENT = 0.5
#: the largest accepted ratio of an optimizer's indicator to random search's (``quality``, ``negative_bounds``,
#: ``three_objectives``)
QUALITY_RATIO = 0.5
SEEDS = (0, 1, 2)


class _Watch(CountingProblem):
    """Counts evaluations (refusing any past the budget) and remembers what was evaluated: rows outside the
    box, whether any was feasible, the least violation seen."""

    def __init__(self, problem: MOProblem, plugin: str):
        super().__init__(problem, plugin)
        self.n_outside = 0
        self.saw_feasible = False
        self.least_violation = np.inf

    def evaluate(self, X):
        F, G = super().evaluate(X)
        X = np.atleast_2d(np.asarray(X, dtype=float))
        self.n_outside += int(np.any((X < self.xl) | (X > self.xu), axis=1).sum())
        v = Front(X, F, G).violation
        if len(v):
            self.saw_feasible |= bool(np.any(v <= 0))
            self.least_violation = min(self.least_violation, float(v.min()))
        return F, G


def _name(optimizer) -> str:
    return type(optimizer).__name__


def _run(optimizer, problem: MOProblem, seed: int, check: str, warm_start: Front | None = None) -> tuple[Front, _Watch]:
    """One ``minimize`` call through the watching counter (``warm_start``: handed that front); an overspent
    budget fails ``check``."""
    watched = _Watch(problem, _name(optimizer))
    try:
        if warm_start is None:
            front = optimizer.minimize(watched, np.random.default_rng(seed))
        else:
            front = optimizer.minimize(watched, np.random.default_rng(seed), warm_start=warm_start)
    except BudgetExceeded as err:
        raise AssertionError(f"[{check}] {err}") from None
    if watched.over_budget is not None:  # refused, and the plugin caught the refusal
        raise AssertionError(f"[{check}] {watched.over_budget}")
    return front, watched


def _same(a: Front, b: Front) -> bool:
    return all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in ((a.X, b.X), (a.F, b.F), (a.G, b.G)))


def _valid_front(front, problem: MOProblem, name: str, check: str, where: str) -> Front:
    """``front`` as a valid answer to ``problem`` (shapes, finite, bounds, true values, non-dominated)."""
    try:
        check_front(front, problem, name)
    except PluginError as err:
        raise AssertionError(f"[{check}] on {where}: {err}") from None
    F, G = problem.evaluate(np.asarray(front.X, dtype=float))
    if not (np.allclose(F, front.F, rtol=1e-9, atol=1e-12) and np.allclose(G, front.G, rtol=1e-9, atol=1e-12)):
        raise AssertionError(f"[{check}] on {where}: {name} returned F or G that differ from problem.evaluate(X)")
    feasible = front.violation <= 0
    if feasible.sum() > 1 and not nondominated_mask(front.F[feasible], keep_duplicates=True).all():
        raise AssertionError(f"[{check}] on {where}: {name} returned feasible members that dominate each other")
    return front


def random_search_front(problem: MOProblem, n_evals: int, seed: int) -> np.ndarray:
    """Objectives of the non-dominated set of ``n_evals`` uniform random points: the yardstick of the checks
    ``quality``, ``negative_bounds`` and ``three_objectives``."""
    rng = np.random.default_rng([seed, 7919])
    X = problem.xl + rng.random((max(n_evals, 1), problem.n_var)) * (problem.xu - problem.xl)
    F, _ = problem.evaluate(X)
    return F[nondominated_mask(F)]


def _zdt(name: str = "zdt1", max_evals: int | None = BUDGET) -> MOProblem:
    return standard_problem(name, n_var=10, max_evals=max_evals)


def _negative_zdt1(max_evals: int | None = BUDGET) -> MOProblem:
    return Rebox(_zdt("zdt1", None), *negative_box(10), max_evals=max_evals)


# ------------------------------------------------------------------------------------------------ checks
def check_interface(optimizer) -> dict:
    if not callable(getattr(optimizer, "minimize", None)):
        raise AssertionError(f"[interface] {_name(optimizer)} has no minimize(problem, rng) method")
    return {}


def check_front_valid(optimizer) -> dict:
    name = _name(optimizer)
    measured = {}
    for label, problem in (("ZDT1", _zdt()), ("BNH", standard_problem("bnh", max_evals=BUDGET))):
        front, watched = _run(optimizer, problem, SEEDS[0], "front")
        _valid_front(front, problem, name, "front", label)
        if watched.n_evals == 0:
            raise AssertionError(f"[front] on {label}: {name} returned a front without evaluating the problem")
        measured[f"n_front_{label.lower()}"] = float(len(front))
    return measured


def check_feasible(optimizer) -> dict:
    problem = standard_problem("bnh", max_evals=BUDGET)
    front, watched = _run(optimizer, problem, SEEDS[0], "feasible")
    if watched.saw_feasible and not np.any(front.violation <= 0):
        raise AssertionError(f"[feasible] {_name(optimizer)} evaluated feasible points on BNH but returned none")
    return {}


def check_evaluated_in_bounds(optimizer) -> dict:
    problems = {"ZDT1": _zdt(), "BNH": standard_problem("bnh", max_evals=BUDGET), "the negative box": _negative_zdt1()}
    for label, problem in problems.items():
        _, watched = _run(optimizer, problem, SEEDS[0], "evaluated_in_bounds")
        if watched.n_outside:
            raise AssertionError(
                f"[evaluated_in_bounds] on {label}: {_name(optimizer)} evaluated {watched.n_outside} of "
                f"{watched.n_evals} points outside the bounds"
            )
    return {}


def check_budget(optimizer) -> dict:
    measured = {}
    for budget in (1037, 5 * 1037):
        _, watched = _run(optimizer, _zdt(max_evals=budget), SEEDS[0], "budget")
        if watched.n_evals < BUDGET_SPENT * budget:
            raise AssertionError(
                f"[budget] {_name(optimizer)} spent {watched.n_evals} of a budget of {budget} evaluations "
                f"(problem.max_evals; at least {BUDGET_SPENT:.0%} expected): the task's budget, not the "
                "optimizer's own settings, decides when it stops"
            )
        measured[f"n_evals_at_{budget}"] = float(watched.n_evals)
    return measured


def _median_igd(optimizer, problem_name: str, budget: int, check: str) -> tuple[float, np.ndarray]:
    """The median IGD (mean form) over :data:`SEEDS`, and the true front it is measured against."""
    problem = _zdt(problem_name, budget) if problem_name.startswith("zdt") else standard_problem(problem_name, max_evals=budget)
    reference = true_front(problem_name, problem=problem)
    igd = float(np.median([igd_mean(_run(optimizer, problem, seed, check)[0].F, reference) for seed in SEEDS]))
    return igd, reference


def _where(problem_name: str) -> str:
    return "ZDT1 with 10 variables (problem=zdt1 has 30)" if problem_name == "zdt1" else "DTLZ2 with 2 objectives"


def check_more_budget(optimizer) -> dict:
    measured = {}
    for problem_name in ("zdt1", "dtlz2"):
        at_budget, _ = _median_igd(optimizer, problem_name, BUDGET, "more_budget")
        at_five, reference = _median_igd(optimizer, problem_name, 5 * BUDGET, "more_budget")
        if not at_five <= MORE_BUDGET_SLACK * at_budget:
            raise AssertionError(
                f"[more_budget] {_name(optimizer)} on {_where(problem_name)}: median over seeds {list(SEEDS)} of "
                f"{_form('IGD', reference)} {at_five:.4g} at "
                f"{5 * BUDGET} evaluations is worse than {MORE_BUDGET_SLACK} x its {at_budget:.4g} at {BUDGET}"
            )
        measured[f"igd_{problem_name}_x5_over_x1"] = at_five / at_budget
    return measured


def check_spread(optimizer) -> dict:
    measured = {}
    for problem_name in ("zdt1", "zdt2"):
        problem = _zdt(problem_name, 5 * BUDGET)
        true_extent = np.ptp(true_front(problem_name, problem=problem), axis=0)
        extents = []
        for seed in SEEDS:
            front, _ = _run(optimizer, problem, seed, "spread")
            extents.append(float((np.ptp(front.F, axis=0) / true_extent).min()))
        extent = float(np.median(extents))
        if not extent >= MIN_EXTENT:
            raise AssertionError(
                f"[spread] {_name(optimizer)} on {problem_name.upper()} ({5 * BUDGET} evaluations): the front spans "
                f"{extent:.0%} of the true front's extent in its narrowest objective (median of {len(SEEDS)} seeds), "
                f"less than {MIN_EXTENT:.0%}: a degenerate front"
            )
        measured[f"extent_{problem_name}"] = extent
    return measured


def _form(label: str, reference) -> str:
    """What the checks' indicator is, for the messages: the mean form against the true front of ``reference``
    points (a run's ``igd_mean`` / ``gd_mean``, not its ``igd`` / ``gd``, Van Veldhuizen's sqrt(sum d^2) / n)."""
    return (f"{label} (mean form, pymoo's: a run's {label.lower()}_mean, not its {label.lower()}; against "
            f"{len(reference)} true-front points)")


def _against_random_search(optimizer, problem: MOProblem, reference, check: str, where: str, gd: bool = False):
    """One run on ``problem``: a valid front whose IGD (GD with ``gd``) is at most :data:`QUALITY_RATIO` times
    that of random search's non-dominated set at the same evaluations. Returns (ours, random's, evaluations)."""
    name = _name(optimizer)
    front, watched = _run(optimizer, problem, SEEDS[0], check)
    _valid_front(front, problem, name, check, where)
    indicator, label = (gd_mean, "GD") if gd else (igd_mean, "IGD")
    obtained = indicator(front.F, reference)
    random = indicator(random_search_front(problem, watched.n_evals, SEEDS[0]), reference)
    if not obtained <= QUALITY_RATIO * random:
        raise AssertionError(
            f"[{check}] {name} on {where} ({watched.n_evals} evaluations, seed {SEEDS[0]}): {_form(label, reference)} "
            f"{obtained:.4g} is not below {QUALITY_RATIO} x that of uniform random search's non-dominated set "
            f"({random:.4g}) at the same evaluations"
        )
    return obtained, random, watched.n_evals


def check_negative_bounds(optimizer) -> dict:
    problem = _negative_zdt1()
    where = f"ZDT1 in the box {_box(problem)}"
    obtained, _, _ = _against_random_search(optimizer, problem, true_front("zdt1", problem=problem.inner),
                                            "negative_bounds", where)
    return {"igd_negative_box": obtained}


def _box(problem: MOProblem) -> str:
    return "[" + ", ".join(f"[{lo:g}, {hi:g}]" for lo, hi in list(zip(problem.xl, problem.xu))[:3]) + ", ...]"


def check_infeasible(optimizer) -> dict:
    problem = AllInfeasible(max_evals=BUDGET)
    front, watched = _run(optimizer, problem, SEEDS[0], "infeasible")
    _valid_front(front, problem, _name(optimizer), "infeasible", "an all-infeasible problem")
    best, returned = watched.least_violation, float(front.violation.min())
    if not returned <= best * (1 + 1e-9):
        raise AssertionError(
            f"[infeasible] {_name(optimizer)} on a problem without feasible points returned violation {returned:.6g} at "
            f"best, but evaluated a point of violation {best:.6g}: the least-violating member must be returned"
        )
    return {"least_violation": returned}


def check_three_objectives(optimizer) -> dict:
    problem = standard_problem("dtlz2", n_obj=3, max_evals=5 * BUDGET)
    obtained, _, _ = _against_random_search(optimizer, problem, true_front("dtlz2", problem=problem),
                                            "three_objectives", "DTLZ2 with 3 objectives", gd=True)
    return {"gd_dtlz2_3": obtained}


def check_determinism(optimizer) -> dict:
    problem = _zdt()
    first, _ = _run(optimizer, problem, SEEDS[0], "determinism")
    again, _ = _run(optimizer, problem, SEEDS[0], "determinism")
    if not _same(first, again):
        raise AssertionError(f"[determinism] {_name(optimizer)}: the same seed gave different fronts")
    other, _ = _run(optimizer, problem, SEEDS[1], "determinism")
    if _same(first, other):
        raise AssertionError(f"[determinism] {_name(optimizer)}: seeds {SEEDS[0]} and {SEEDS[1]} gave identical fronts")
    return {}


def check_no_state(optimizer) -> dict:
    problem = _zdt()
    first, _ = _run(optimizer, problem, SEEDS[0], "no_state")
    _run(optimizer, problem, SEEDS[1], "no_state")
    _run(optimizer, standard_problem("dtlz2", max_evals=BUDGET), SEEDS[2], "no_state")
    after, _ = _run(optimizer, problem, SEEDS[0], "no_state")
    if not _same(first, after):
        raise AssertionError(f"[no_state] {_name(optimizer)}: a seed's front changed after calls with other seeds or problems")
    return {}


def check_quality(optimizer) -> dict:
    problem = _zdt()
    obtained, random, n_evals = _against_random_search(optimizer, problem, true_front("zdt1", problem=problem),
                                                       "quality", _where("zdt1"))
    return {"n_evals": float(n_evals), "igd_zdt1": obtained, "igd_random_search": random}


def check_warm_start(optimizer) -> dict:
    if not supports_warm_start(optimizer):
        return {}
    name = _name(optimizer)
    zdt1, moved = _zdt(), _negative_zdt1()
    previous, _ = _run(optimizer, zdt1, SEEDS[1], "warm_start")
    rng = np.random.default_rng([SEEDS[1], 104729])
    many = rng.random((3 * BUDGET // 10, zdt1.n_var))  # more members than a population of 100 holds
    crowd = Front(many, *zdt1.evaluate(many))
    cold, _ = _run(optimizer, zdt1, SEEDS[0], "warm_start")
    measured = {}
    for label, problem, given in (("ZDT1 seeded with another seed's front", zdt1, carried_front(previous, zdt1)),
                                  ("the negative box seeded with ZDT1's front", moved, carried_front(previous, moved)),
                                  (f"ZDT1 seeded with {len(crowd)} points", zdt1, carried_front(crowd, zdt1))):
        front, watched = _run(optimizer, problem, SEEDS[0], "warm_start", warm_start=given)
        _valid_front(front, problem, name, "warm_start", label)
        if watched.n_outside:
            raise AssertionError(f"[warm_start] on {label}: {name} evaluated {watched.n_outside} of "
                                 f"{watched.n_evals} points outside the bounds")
        if watched.n_evals < BUDGET_SPENT * BUDGET:
            raise AssertionError(f"[warm_start] on {label}: {name} spent {watched.n_evals} of a budget of {BUDGET} "
                                 f"evaluations (at least {BUDGET_SPENT:.0%} expected)")
        again, _ = _run(optimizer, problem, SEEDS[0], "warm_start", warm_start=given)
        if not _same(front, again):
            raise AssertionError(f"[warm_start] on {label}: {name} gave different fronts for the same seed and front")
        if problem is zdt1 and _same(front, cold):
            raise AssertionError(f"[warm_start] on {label}: {name} declares supports_warm_start but its answer is "
                                 "the cold call's of the same seed: the front handed in is not used")
        measured.setdefault("warm_evals", float(watched.n_evals))
    return measured


@dataclass(frozen=True)
class Check:
    """One conformance check: ``check(optimizer)`` raises ``AssertionError`` or returns what it measured."""

    name: str
    function: Callable[[object], dict]

    def __call__(self, optimizer) -> dict:
        return self.function(optimizer)

    def __repr__(self) -> str:
        return self.name


CHECKS: tuple[Check, ...] = tuple(
    Check(name, function)
    for name, function in (
        ("interface", check_interface),
        ("front", check_front_valid),
        ("feasible", check_feasible),
        ("evaluated_in_bounds", check_evaluated_in_bounds),
        ("budget", check_budget),
        ("more_budget", check_more_budget),
        ("spread", check_spread),
        ("negative_bounds", check_negative_bounds),
        ("infeasible", check_infeasible),
        ("three_objectives", check_three_objectives),
        ("determinism", check_determinism),
        ("no_state", check_no_state),
        ("quality", check_quality),
        ("warm_start", check_warm_start),
    )
)
CHECK_NAMES = tuple(check.name for check in CHECKS)


def _expected(expected_failed_checks, optimizer) -> dict[str, str]:
    """The expected failures given, or else those the optimizer declares (``expected_failed_checks``)."""
    if expected_failed_checks is None:
        expected_failed_checks = getattr(optimizer, "expected_failed_checks", None)
    expected = expected_failed_checks(optimizer) if callable(expected_failed_checks) else (expected_failed_checks or {})
    unknown = set(expected) - set(CHECK_NAMES)
    if unknown:
        raise ValueError(f"unknown checks in expected_failed_checks: {', '.join(sorted(unknown))} (known: {', '.join(CHECK_NAMES)})")
    return dict(expected)


def check_optimizer(optimizer, expected_failed_checks: Mapping[str, str] | None = None) -> dict[str, float]:
    """Run every check on ``optimizer``; raise one ``AssertionError`` listing every failed check.

    ``expected_failed_checks`` maps check names to the reason the optimizer fails them by design; those are
    run and reported (under ``"expected_failures"`` in the answer) but do not fail. A check that raises
    something other than ``AssertionError`` fails with that error's first line. Returns what the checks
    measured.
    """
    expected = _expected(expected_failed_checks, optimizer)
    measured: dict = {}
    failures, expected_failures, unexpected_passes = [], {}, []
    for check in CHECKS:
        try:
            measured.update(check(optimizer))
        except Exception as err:
            message = str(err) if isinstance(err, AssertionError) else f"[{check.name}] raised {type(err).__name__}: {err}"
            message = message.splitlines()[0] if message else f"[{check.name}] failed"
            if check.name in expected:
                expected_failures[check.name] = message
            else:
                failures.append(message)
        else:
            if check.name in expected:
                unexpected_passes.append(check.name)
    if failures:
        raise AssertionError(
            f"{len(failures)} of {len(CHECKS)} conformance checks failed for {_name(optimizer)}:\n" + "\n".join(failures)
        )
    measured["expected_failures"] = expected_failures
    measured["unexpected_passes"] = unexpected_passes
    return measured


def parametrize_with_checks(
    optimizers: Mapping[str, object] | Iterable[object],
    expected_failed_checks: Mapping[str, Mapping[str, str]] | Callable[[object], Mapping[str, str]] | None = None,
):
    """A ``pytest.mark.parametrize`` over ``(optimizer, check)``: one test case per optimizer and check.

    ``optimizers`` is a list, or a mapping from labels (the test ids) to optimizers. ``expected_failed_checks``
    is a mapping from those labels to ``{check name: reason}``, or a function of the optimizer giving that
    mapping; those cases are marked ``xfail(strict=True)`` with the reason.
    """
    import pytest

    labelled = dict(optimizers) if isinstance(optimizers, Mapping) else {_name(o): o for o in optimizers}
    params = []
    for label, optimizer in labelled.items():
        if callable(expected_failed_checks) or expected_failed_checks is None:
            expected = _expected(expected_failed_checks, optimizer)
        else:
            expected = _expected(expected_failed_checks.get(label), optimizer)
        for check in CHECKS:
            marks = [pytest.mark.xfail(strict=True, reason=expected[check.name])] if check.name in expected else []
            params.append(pytest.param(optimizer, check, id=f"{label}-{check.name}", marks=marks))
    return pytest.mark.parametrize("optimizer, check", params)
