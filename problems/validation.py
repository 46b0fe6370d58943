"""The validation benchmark problems (``problem=zdt1``, ``zdt2``, ``zdt3``, ``dtlz2``, ``bnh``, ``srn``): one
``minimize`` call on a standard test problem (:mod:`harness.indicators.standard_problems`), scored against its true front.
"""

from __future__ import annotations

import numpy as np

from harness.api import MetricInfo, NullProgress, RunResult
from harness.checks import require
from harness.indicators.metrics import INDICATOR_INFO, front_quality
from harness.indicators.standard_problems import PROBLEMS, standard_problem, true_front


class ValidationProblem:
    """A static benchmark: one ``minimize`` call on a pymoo test problem, scored against its true front.

    Parameters
    ----------
    name : one of ``zdt1, zdt2, zdt3, dtlz2, bnh, srn``.
    n_var : number of decision variables; ``None`` keeps the problem's standard size.
    n_front_points : size of the true front the indicators are computed against.
    n_obj : number of objectives (DTLZ2 only: 2 or more); ``None`` keeps the standard count.
    max_evals : the evaluation budget of the run's one ``minimize`` call; ``None`` leaves it to the
        optimizer's own settings.
    """

    #: the behaviour's version (harness.api.BenchmarkProblem.version)
    version = "1"
    metric_info = {
        **INDICATOR_INFO,
        "igd": MetricInfo("min", headline=True, label="IGD", description=INDICATOR_INFO["igd"].description),
        "igd_mean": MetricInfo("min", headline=True, label="IGD (mean)", description=INDICATOR_INFO["igd_mean"].description),
        "hv": MetricInfo("max", headline=True, label="HV", description=INDICATOR_INFO["hv"].description),
        "n_front": MetricInfo(None, "points", label="front size", description="size of the returned front"),
        "n_feasible": MetricInfo(None, "points", label="feasible points", description="feasible members of the returned front"),
    }

    def __init__(
        self,
        name: str,
        n_var: int | None = None,
        n_front_points: int = 1000,
        n_obj: int | None = None,
        max_evals: int | None = None,
    ):
        require(name in PROBLEMS, "name", f"unknown validation problem {name!r}; available: {', '.join(PROBLEMS)}")
        require(n_var is None or n_var >= 1, "n_var", f"must be >= 1 or null, got {n_var}")
        require(n_front_points >= 2, "n_front_points", f"must be >= 2, got {n_front_points}")
        require(n_obj is None or (name == "dtlz2" and n_obj >= 2), "n_obj", f"only DTLZ2 takes n_obj >= 2, got {n_obj}")
        require(max_evals is None or max_evals >= 1, "max_evals", f"must be >= 1 or null, got {max_evals}")
        self.name = name
        self.problem = standard_problem(name, n_var, max_evals=max_evals, **({"n_obj": n_obj} if n_obj else {}))
        self.reference_front = true_front(name, n_front_points, self.problem)
        self.problem.front = self.reference_front

    def run(self, optimizer, rng: np.random.Generator, progress=NullProgress()) -> RunResult:
        front = optimizer.minimize(self.problem)
        feasible = front.violation <= 0
        metrics = {"n_front": float(len(front)), "n_feasible": float(feasible.sum())}
        if feasible.any() and self.reference_front is not None:  # None: no front known (problem=pymoo)
            metrics.update(front_quality(front.F[feasible], self.reference_front))
        else:
            metrics.update(dict.fromkeys(INDICATOR_INFO, np.nan))
        return RunResult(metrics=metrics)
