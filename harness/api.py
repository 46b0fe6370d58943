"""The plugin contract: what problems, optimizers and the framework exchange.

Third-party plugins are written against these names; keep them stable.

- :class:`MOProblem` is a vectorized multi-objective problem (the pymoo convention: minimise every
  objective, ``G <= 0`` is feasible).
- :class:`Front` is what an optimizer returns: its non-dominated set.
- :class:`Optimizer` is anything with ``minimize(problem: MOProblem, rng: numpy.random.Generator) -> Front``;
  one that also sets ``supports_warm_start = True`` takes ``minimize(problem, rng, warm_start=front)``, the
  previous call's answer in the same run (:class:`WarmStartOptimizer`).
- :class:`BenchmarkProblem` is what ``conf/problem/<name>.yaml`` builds: it has ``name`` and
  ``run(optimizer, rng, progress) -> RunResult``, where ``optimizer`` is the runner's :class:`MeasuredOptimizer`
  (``optimizer.minimize(problem) -> Front``, the rng already bound), so evaluation counting, timing and output
  checking happen in one place for every plugin. A benchmark problem may also *declare* what the framework
  needs to report on it (:class:`MetricInfo`, :class:`Figures`, :class:`Reference`, a study, a benchmark
  step); :func:`declarations` collects those into the plain dict every ``record.json`` carries, so that
  ``harness.report`` and ``harness.report.draw`` never import a problem.

This module imports numpy only: plugins that import the contract pay for nothing else.
"""

from __future__ import annotations

import abc
import importlib
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from harness.budget import validated_budget

if TYPE_CHECKING:  # pandas is imported by whoever builds the tables, not by the contract
    import pandas as pd

DIRECTIONS = ("min", "max", None)


def validated_bounds(n_var: int, xl, xu) -> tuple[np.ndarray, np.ndarray]:
    """``xl, xu`` as float arrays of ``n_var`` finite entries with ``xl <= xu``; ValueError naming the fault."""
    xl = np.asarray(xl, dtype=float).reshape(-1)
    xu = np.asarray(xu, dtype=float).reshape(-1)
    if xl.shape != (n_var,) or xu.shape != (n_var,):
        raise ValueError(f"xl and xu must have {n_var} entries, got {xl.size} and {xu.size}")
    if not (np.all(np.isfinite(xl)) and np.all(np.isfinite(xu))):
        raise ValueError("xl and xu must be finite")
    bad = np.flatnonzero(xl > xu)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"empty bounds: xl[{i}] = {xl[i]:g} > xu[{i}] = {xu[i]:g}")
    return xl, xu


def violation(G: np.ndarray) -> np.ndarray:
    """Total constraint violation ``sum_q max(0, G_q)`` per row of ``G (n, n_ieq)``; 0 means feasible."""
    G = np.asarray(G, dtype=float)
    if G.ndim != 2 or G.shape[1] == 0:
        return np.zeros(len(G))
    positive = np.maximum(G, 0.0)
    if G.shape[1] == 2:  # the common case, without a reduction along a short axis (same sum)
        return positive[:, 0] + positive[:, 1]
    return positive.sum(axis=1)


class MOProblem(abc.ABC):
    """A box-bounded multi-objective problem evaluated on a whole population at once.

    Subclasses set the sizes and bounds through ``__init__`` and implement :meth:`evaluate`.

    ``max_evals`` is the task's evaluation budget for one ``minimize`` call (rows of ``X``), or ``None`` when
    the optimizer's own settings decide. The runner refuses evaluations past it (:mod:`harness.budget`); an
    optimizer should spend it, and stop there.
    """

    #: the evaluation budget of one ``minimize`` call; ``None``: the optimizer's own settings decide
    max_evals: int | None = None

    def __init__(self, n_var: int, n_obj: int, n_ieq: int, xl, xu, max_evals: int | None = None):
        if n_var < 1 or n_obj < 1 or n_ieq < 0:
            raise ValueError(f"n_var and n_obj must be >= 1 and n_ieq >= 0, got {n_var}, {n_obj}, {n_ieq}")
        xl, xu = validated_bounds(n_var, xl, xu)
        self.n_var = int(n_var)
        self.n_obj = int(n_obj)
        self.n_ieq = int(n_ieq)
        self.xl = xl
        self.xu = xu
        self.max_evals = validated_budget(max_evals)

    @abc.abstractmethod
    def evaluate(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Objectives ``F (n, n_obj)`` and constraints ``G (n, n_ieq)`` of ``X (n, n_var)``."""

    def reference_front(self) -> np.ndarray | None:
        """Objectives ``(m, n_obj)`` of this call's reference Pareto front, or ``None`` (the default): no
        reference this call. The framework asks for it after the call, to score the call's anytime quality
        (:mod:`harness.indicators.anytime`); the plugin's view of the problem declares none."""
        return None

    def has_reference_front(self) -> bool:
        """Whether :meth:`reference_front` may give a front this call (asked before the call, so that the
        framework keeps the call's evaluated rows only then; it must be cheap). Default: whether the class
        overrides :meth:`reference_front`."""
        return type(self).reference_front is not MOProblem.reference_front


@dataclass
class Front:
    """An optimizer's answer: decision vectors, objectives and constraints of its non-dominated set."""

    X: np.ndarray
    F: np.ndarray
    G: np.ndarray

    @classmethod
    def from_evaluation(cls, problem: MOProblem, X: np.ndarray) -> "Front":
        """Evaluate ``X`` on ``problem`` and wrap the result (counts as evaluations)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        F, G = problem.evaluate(X)
        return cls(X, F, G)

    def __len__(self) -> int:
        return len(self.X)

    @property
    def violation(self) -> np.ndarray:
        """Total constraint violation per member (0 means feasible); see :func:`violation`."""
        return violation(self.G)


@dataclass
class RunResult:
    """What one benchmark run produces.

    ``metrics`` is a flat name -> number mapping of results (``record.json``'s ``metrics``: the same seed
    and config give the same values); ``timings`` are seconds the problem measured for its own phases
    (``record.json``'s ``timings``, beside the runner's optimizer time); ``trace`` is an optional per-step
    table (``trace.csv``); ``tables`` are further named tables written as ``<name>.csv`` beside the record.
    """

    metrics: dict[str, float]
    trace: "pd.DataFrame | None" = None
    tables: "dict[str, pd.DataFrame]" = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)


@runtime_checkable
class Optimizer(Protocol):
    """Anything with this method is an optimizer plugin."""

    def minimize(self, problem: MOProblem, rng: np.random.Generator) -> Front: ...


class WarmStartOptimizer(Protocol):
    """An optimizer that can carry what one call found into the next call of the same run: the capability is
    declared with the class attribute ``supports_warm_start = True``.

    With ``warm_start=true`` in the config, every call of a run after the first is made as
    ``minimize(problem, rng, warm_start=front)``: ``front`` is what the previous call returned, its ``X``
    clipped into this problem's box, its ``F`` and ``G`` those of the previous call's problem (a closed loop's
    problem changes between calls: evaluate the seeds on this one, which counts against ``max_evals``). The
    first call, and every call with warm starts off, is made without the keyword, so an optimizer without
    the capability never sees it (asking a run of one for warm starts is a config error). The memory is the
    framework's (:class:`harness.running.measure.MeasuredOptimizer`), so the plugin keeps no state between calls,
    and the budget stays the task's: seeding changes where the search starts, not what it may spend.
    """

    supports_warm_start: bool

    def minimize(self, problem: MOProblem, rng: np.random.Generator, warm_start: Front | None = None) -> Front: ...


class Progress(Protocol):
    """Progress reporting a long run may use; the runner passes a no-op when nobody watches."""

    def start(self, total: int) -> None: ...

    def advance(self, **info: float) -> None: ...

    def close(self) -> None: ...


class NullProgress:
    """A :class:`Progress` that shows nothing."""

    def start(self, total: int) -> None:
        pass

    def advance(self, **info: float) -> None:
        pass

    def close(self) -> None:
        pass


class MeasuredOptimizer(Protocol):
    """What a benchmark problem's ``run`` is given: the plugin bound to its stream, measured by the runner."""

    def minimize(self, problem: MOProblem) -> Front: ...


# ----------------------------------------------------------------------------------------- declarations
@dataclass(frozen=True)
class MetricInfo:
    """What the framework needs to know of a metric: which way is better, its unit, whether it is a
    headline metric (shown on the job line and in the default tables), what it is, and optionally a short
    readable ``label`` for table headers (``"pos. RMSE"``; empty: derived from the metric's name)."""

    direction: str | None = None  # "min", "max" or None (neither is better)
    unit: str = ""
    headline: bool = False
    description: str = ""
    label: str = ""

    def __post_init__(self):
        if self.direction not in DIRECTIONS:
            raise ValueError(f"direction must be 'min', 'max' or None, got {self.direction!r}")


@dataclass(frozen=True)
class Figures:
    """Drawing functions a problem names as ``"module:function"`` strings (imported only when drawing).

    - ``run``: ``f(run_dir: Path, out_dir: Path, record: dict, formats: tuple[str, ...]) -> list[Path]`` for
      one run;
    - ``sweep``: ``f(arms: list[harness.results.arms.Arm], out_dir: Path, settings: dict) -> list[Path]`` for a sweep
      (the framework draws the box plots of the metrics itself).
    """

    run: str | None = None
    sweep: str | None = None


@dataclass(frozen=True)
class Reference:
    """Reported values to show beside ours (``harness.report --reference NAME``): a long table with the
    columns ``group, metric, statistic, value`` (and any others, which ``where`` may filter on), shipped as
    the package resource ``package/resource``."""

    package: str
    resource: str
    where: dict[str, Any] = field(default_factory=dict)
    description: str = ""


@dataclass(frozen=True)
class ErrorCurve:
    """A trace column that is an estimation error over time, for the Monte Carlo statistics of a sweep
    (:mod:`harness.results.montecarlo`): the RMSE(t) curve over an arm's runs, its summaries, and its ratio to a bound.

    ``metric`` is the per-run metric that is this column's RMS over time (its ``per_run`` statistic);
    ``bound`` a trace column with a lower bound on the RMSE at each time; ``bound_holds`` whether that bound is a
    bound in this configuration (only then is RMSE / bound reported as an efficiency).
    """

    metric: str
    bound: str | None = None
    bound_holds: bool = False
    unit: str = ""


#: the storage types an archived column may have (:class:`ArchiveColumn`)
ARCHIVE_DTYPES = ("float16", "float32", "float64", "int32", "int64", "bool", "category")


@dataclass(frozen=True)
class ArchiveColumn:
    """How the archive (:mod:`harness.results.archive`) keeps one column of a run's table: its storage type (one of
    :data:`ARCHIVE_DTYPES`; a narrower float where that loses nothing the tables show) and ``every``: keep every
    ``every``-th row only (the others are read back as missing), for curves that only figures draw."""

    dtype: str = "float32"
    every: int = 1

    def __post_init__(self):
        if self.dtype not in ARCHIVE_DTYPES:
            raise ValueError(f"dtype must be one of {', '.join(ARCHIVE_DTYPES)}, got {self.dtype!r}")
        if not (isinstance(self.every, int) and self.every >= 1):
            raise ValueError(f"every must be a positive integer, got {self.every!r}")


class BenchmarkProblem(Protocol):
    """What ``conf/problem/<name>.yaml`` builds. Only ``name`` and ``run`` are required; the class attributes
    below are optional declarations read by :func:`declarations`.

    - ``metric_info: dict[str, MetricInfo]``: direction, unit and headline of the metrics ``run`` reports;
    - ``figures: Figures``: the problem's own run and sweep figures;
    - ``references: dict[str, Reference]``: named tables of reported values;
    - ``error_curves: dict[str, ErrorCurve]``: trace columns that are errors over time (Monte Carlo statistics);
    - ``study: str``: ``"module:function"`` of a study's command line, ``main(argv) -> int``
      (``python -m harness.reproduce`` runs it);
    - ``claims: str``: ``"module:function"`` of ``claims(records: list[dict], results_dir: Path) -> list[dict]``,
      the study's claims judged on a results folder, one dict per claim with ``claim``, ``verdict``
      (``holds``, ``does not hold``, ``not judged``) and ``evidence`` (and any further columns); an empty list
      where the folder holds none of the study's experiments (``python -m harness.report --html`` shows them);
    - ``benchmark_steps(optimizer, n_states) -> list[MOProblem]``: representative per-call problems for
      ``python -m harness.bench`` (a closed loop's step problems at states along an episode);
    - ``archive: dict[str, dict[str, ArchiveColumn]]``: per run table (``trace`` or a name of ``RunResult.tables``)
      the columns :mod:`harness.results.archive` keeps of every archived run (none: the record alone);
    - ``version: str``: the version of the problem's behaviour, changed whenever its dynamics, noise streams or
      metrics change, so that archived runs (:mod:`harness.results.archive`) made by another version are refused.
    """

    name: str

    def run(self, optimizer: MeasuredOptimizer, rng: np.random.Generator, progress: Progress) -> RunResult: ...


#: metrics the runner adds to every record (evaluations are counted at the framework's boundary)
FRAMEWORK_METRICS: dict[str, MetricInfo] = {
    "n_evals": MetricInfo(None, "evaluations", description="objective evaluations in the run"),
    "n_optimizer_calls": MetricInfo(None, "calls", description="optimizer calls in the run"),
    # a headline: tables and job lines show that every arm spent the task's budget (per control step on a
    # closed loop)
    "evals_per_call": MetricInfo(
        None, "evaluations", headline=True, description="evaluations per optimizer call (the task's budget if set)"
    ),
}


class DeclarationError(RuntimeError):
    """A declared ``"module:function"`` cannot be loaded; ``str()`` is one line naming it."""


def load_declared(target: str):
    """The function a declared ``"module:function"`` string names (imported on demand)."""
    module, _, function = target.partition(":")
    try:
        return getattr(importlib.import_module(module), function)
    except (ImportError, AttributeError) as err:
        raise DeclarationError(f"cannot load {target!r}: {err}") from None


def declarations(problem) -> dict[str, Any]:
    """The problem's declarations as a JSON-ready dict (written into every ``record.json``).

    Keys: ``metrics`` (name -> :class:`MetricInfo` fields, the framework's own included), ``figures``,
    ``references``, ``error_curves``, ``study``, ``claims``, ``version``,
    ``archive``; absent declarations are empty.
    """
    own = getattr(problem, "metric_info", None) or {}
    # the problem's own metrics first: its headline results lead the tables, the framework's counts follow
    metrics = {**own, **{name: info for name, info in FRAMEWORK_METRICS.items() if name not in own}}
    figures = getattr(problem, "figures", None) or Figures()
    references = getattr(problem, "references", None) or {}
    curves = getattr(problem, "error_curves", None) or {}
    return {
        "metrics": {name: asdict(info) for name, info in metrics.items()},
        "figures": asdict(figures),
        "references": {name: asdict(ref) for name, ref in references.items()},
        "error_curves": {name: asdict(curve) for name, curve in curves.items()},
        "study": getattr(problem, "study", None),
        "claims": getattr(problem, "claims", None),
        "version": getattr(problem, "version", None),
        "archive": archive_declaration(problem),
    }


def archive_declaration(problem) -> dict[str, dict[str, dict]]:
    """The problem's ``archive`` declaration (a class or an instance) as a JSON-ready dict."""
    return {
        table: {column: asdict(spec) for column, spec in columns.items()}
        for table, columns in (getattr(problem, "archive", None) or {}).items()
    }
