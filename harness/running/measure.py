"""What the runner puts between a problem and an optimizer plugin: counting, timing and checking.

Every ``MOProblem`` handed to a plugin is wrapped in a :class:`CountingProblem`, which counts its evaluations
and refuses those past the task's budget (``max_evals``), and every ``Front`` it returns is checked by
:func:`check_front`, so evaluation counts, budgets, optimizer time and plugin errors are measured in one
place, the same way for every plugin and every benchmark problem.

Warm starts: with ``warm_start=True`` the boundary keeps the front each call returned and hands it to the
run's next call (:func:`carried_front`) as ``minimize(problem, rng, warm_start=front)``, to plugins that
declare the capability only (:func:`supports_warm_start`); the memory is the framework's, one per run.
"""

from __future__ import annotations

import time

import numpy as np

from harness.api import Front, MOProblem
from harness.budget import BudgetExceeded


class PluginError(RuntimeError):
    """An optimizer plugin returned something that breaks the contract."""


class OverBudget(PluginError, BudgetExceeded):
    """A plugin asked for evaluations past the task's budget (``str()``: one line naming plugin and budget)."""


class CountingProblem(MOProblem):
    """A view of ``problem`` that counts the rows it evaluates (one row = one evaluation) and refuses any
    evaluation past ``problem.max_evals``: the whole batch that would overspend is refused, unevaluated.

    ``plugin`` names the optimizer in the refusal. A refusal is remembered (``over_budget``), so that a plugin
    which catches the exception still fails its call (:class:`MeasuredOptimizer` raises it again).
    """

    def __init__(self, problem: MOProblem, plugin: str = "optimizer"):
        # the wrapped problem was validated when it was built; copy its fields instead of re-validating
        self.inner = problem
        self.n_var, self.n_obj, self.n_ieq = problem.n_var, problem.n_obj, problem.n_ieq
        self.xl, self.xu = problem.xl, problem.xu
        self.max_evals = problem.max_evals
        self.plugin = plugin
        self.n_evals = 0
        self.over_budget: OverBudget | None = None
        #: where the evaluated rows go for the call's anytime quality (harness.indicators.anytime.CallLog); None: nowhere
        self.log = None

    def evaluate(self, X):
        X = np.asarray(X, dtype=float)
        if X.ndim == 1:
            X = X[None, :]
        if self.max_evals is not None and self.n_evals + len(X) > self.max_evals:
            self.over_budget = OverBudget(
                f"optimizer {self.plugin!r} exceeded the evaluation budget of {self.max_evals} per call "
                f"(max_evals): asked for {len(X)} more after {self.n_evals}"
            )
            raise self.over_budget
        self.n_evals += len(X)
        F, G = self.inner.evaluate(X)
        if self.log is not None:
            self.log.append(F, G)
        return F, G

    def __getattr__(self, name):
        # problem-specific attributes (for example a reference front) stay reachable through the wrapper
        return getattr(self.inner, name)


def check_front(front, problem: MOProblem, plugin: str, atol: float = 1e-9) -> Front:
    """Raise :class:`PluginError` naming ``plugin`` unless ``front`` is a valid answer to ``problem``."""
    if not isinstance(front, Front):
        raise PluginError(f"optimizer {plugin!r} returned {type(front).__name__}, expected harness.Front")
    X, F, G = (np.asarray(a) for a in (front.X, front.F, front.G))
    n = len(X)
    expected = {"X": (n, problem.n_var), "F": (n, problem.n_obj), "G": (n, problem.n_ieq)}
    for label, arr in zip("XFG", (X, F, G)):
        if arr.shape != expected[label]:
            raise PluginError(
                f"optimizer {plugin!r} returned {label} of shape {arr.shape}, expected {expected[label]}"
            )
        if not np.all(np.isfinite(arr)):
            raise PluginError(f"optimizer {plugin!r} returned non-finite values (NaN or inf) in {label}")
    if n == 0:
        raise PluginError(f"optimizer {plugin!r} returned an empty front")
    outside = np.any((X < problem.xl - atol) | (X > problem.xu + atol), axis=1)
    if outside.any():
        raise PluginError(f"optimizer {plugin!r} returned {int(outside.sum())} of {n} points outside the bounds")
    return front


def supports_warm_start(optimizer) -> bool:
    """Whether ``optimizer`` declares the warm-start capability (a ``supports_warm_start = True`` attribute)."""
    return getattr(optimizer, "supports_warm_start", False) is True


def carried_front(previous: Front | None, problem: MOProblem) -> Front | None:
    """What the next call on ``problem`` is handed of the ``previous`` call's answer: its members with ``X``
    clipped into ``problem``'s box (the box may move between calls), ``F`` and ``G`` as the previous problem
    gave them (a plugin that needs this problem's values evaluates the seeds, which counts); ``None`` when
    there is no previous answer or its decision vectors have another length."""
    if previous is None or np.shape(previous.X)[1:] != (problem.n_var,):
        return None
    X = np.clip(np.asarray(previous.X, dtype=float), problem.xl, problem.xu)
    return Front(X, np.array(previous.F, dtype=float), np.array(previous.G, dtype=float))


class MeasuredOptimizer:
    """An optimizer plugin bound to its random stream, with per-call time and evaluation counts.

    Benchmark problems call ``minimize(problem)``; the plugin sees ``minimize(counted_problem, rng)``, and
    with ``warm_start`` (for plugins that declare it) from the second call on
    ``minimize(counted_problem, rng, warm_start=front)``, ``front`` the previous call's (:func:`carried_front`).
    """

    def __init__(self, optimizer, rng: np.random.Generator, name: str | None = None, warm_start: bool = False,
                 anytime=None):
        self.optimizer = optimizer
        self.rng = rng
        self.name = name or type(optimizer).__name__
        if warm_start and not supports_warm_start(optimizer):
            raise PluginError(f"optimizer {self.name!r} does not support warm starts (no supports_warm_start = True)")
        self.warm_start = bool(warm_start)
        self.previous: Front | None = None  # the last call's answer, kept only with warm starts on
        #: a harness.running.anytime.AnytimeRecorder that keeps every call's evaluated rows; None: no anytime quality
        self.anytime = anytime
        self.call_seconds: list[float] = []
        self.call_evals: list[int] = []

    def minimize(self, problem: MOProblem) -> Front:
        counted = CountingProblem(problem, self.name)
        seeds = carried_front(self.previous, problem)
        if self.anytime is not None:
            counted.log = self.anytime.begin(problem)
        start = time.perf_counter()
        try:
            if seeds is None:
                front = self.optimizer.minimize(counted, self.rng)
            else:
                front = self.optimizer.minimize(counted, self.rng, warm_start=seeds)
        except Exception:
            # the refusal, not whatever a plugin made of it (a library may wrap or swallow the exception)
            if counted.over_budget is not None:
                raise counted.over_budget from None
            raise
        if counted.over_budget is not None:
            raise counted.over_budget
        self.call_seconds.append(time.perf_counter() - start)
        self.call_evals.append(counted.n_evals)
        if self.anytime is not None:
            self.anytime.end(counted.n_evals)
        checked = check_front(front, problem, self.name)
        if self.warm_start:
            self.previous = checked
        return checked

    @property
    def n_calls(self) -> int:
        return len(self.call_seconds)

    @property
    def n_evals(self) -> int:
        return int(sum(self.call_evals))

    @property
    def seconds(self) -> float:
        """Optimizer time so far, summed over the calls (s)."""
        return float(sum(self.call_seconds))

    def metrics(self) -> dict[str, float]:
        """What every run reports of the optimizer's effort (the same for the same seed and config)."""
        return {
            "n_evals": float(self.n_evals),
            "n_optimizer_calls": float(self.n_calls),
            "evals_per_call": float(self.n_evals / max(self.n_calls, 1)),
        }

    def timings(self) -> dict[str, float]:
        """Optimizer time: the total (s) and the per-call median and 95th percentile (ms)."""
        seconds = np.asarray(self.call_seconds) if self.call_seconds else np.zeros(1)
        return {
            "optimizer_s": float(seconds.sum()),
            "optimizer_ms_median": float(np.median(seconds) * 1e3),
            "optimizer_ms_p95": float(np.percentile(seconds, 95) * 1e3),
        }
