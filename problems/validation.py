"""Standard test problems (ZDT1-3, two-objective DTLZ2, constrained BNH and SRN) from pymoo.

A static benchmark problem calls the optimizer once and scores its front against the true Pareto front.
"""

from __future__ import annotations

import numpy as np
from pymoo.problems import get_problem

from harness.api import MOProblem, NullProgress, RunResult
from harness.metrics import front_quality

#: name -> (pymoo name, keyword arguments); a true front is known analytically for all but the constrained ones
PROBLEMS = {
    "zdt1": ("zdt1", {}),
    "zdt2": ("zdt2", {}),
    "zdt3": ("zdt3", {}),
    "dtlz2": ("dtlz2", {"n_var": 11, "n_obj": 2}),
    "bnh": ("bnh", {}),
    "srn": ("srn", {}),
}


class PymooProblem(MOProblem):
    """A pymoo problem seen through the harness contract."""

    def __init__(self, pymoo_problem):
        self.pymoo_problem = pymoo_problem
        super().__init__(
            pymoo_problem.n_var, pymoo_problem.n_obj, pymoo_problem.n_ieq_constr, pymoo_problem.xl, pymoo_problem.xu
        )

    def evaluate(self, X):
        F, G = self.pymoo_problem.evaluate(np.atleast_2d(X), return_values_of=["F", "G"])
        if G is None or self.n_ieq == 0:
            G = np.zeros((len(F), 0))
        return np.asarray(F, dtype=float), np.asarray(G, dtype=float)


def true_front(name: str, n_points: int = 1000) -> np.ndarray:
    """The true Pareto front of a named problem, ``n_points`` points (or a dense feasible filter for BNH/SRN)."""
    pymoo_name, kwargs = PROBLEMS[name]
    problem = get_problem(pymoo_name, **kwargs)
    if name == "dtlz2":
        # pymoo's DTLZ2 front needs reference directions; for two objectives it is the quarter circle
        angle = np.linspace(0.0, np.pi / 2, n_points)
        return np.column_stack([np.cos(angle), np.sin(angle)])
    if name in ("bnh", "srn"):
        return _dense_front(PymooProblem(problem), n_points)
    if name == "zdt3":
        # ZDT3's front is disconnected; pymoo names its size argument differently here
        return np.asarray(problem.pareto_front(n_points=n_points), dtype=float)
    return np.asarray(problem.pareto_front(n_pareto_points=n_points), dtype=float)


def _dense_front(problem: MOProblem, n_per_axis: int) -> np.ndarray:
    """Non-dominated feasible points of a dense grid over a two-variable problem's box."""
    from harness.dominance import nondominated_mask

    axes = [np.linspace(lo, hi, n_per_axis) for lo, hi in zip(problem.xl, problem.xu)]
    X = np.column_stack([a.ravel() for a in np.meshgrid(*axes)])
    F, G = problem.evaluate(X)
    F = F[np.all(G <= 0, axis=1)]
    return F[nondominated_mask(F)]


class ValidationProblem:
    """A static benchmark: one ``minimize`` call on a pymoo test problem, scored against its true front.

    Parameters
    ----------
    name : one of ``zdt1, zdt2, zdt3, dtlz2, bnh, srn``.
    n_var : number of decision variables; ``None`` keeps the problem's standard size.
    n_front_points : size of the true front the indicators are computed against.
    """

    def __init__(self, name: str, n_var: int | None = None, n_front_points: int = 1000):
        if name not in PROBLEMS:
            raise ValueError(f"name: unknown validation problem {name!r}; available: {', '.join(PROBLEMS)}")
        if n_front_points < 2:
            raise ValueError(f"n_front_points: must be >= 2, got {n_front_points}")
        pymoo_name, kwargs = PROBLEMS[name]
        if n_var is not None:
            kwargs = {**kwargs, "n_var": int(n_var)}
        self.name = name
        self.problem = PymooProblem(get_problem(pymoo_name, **kwargs))
        self.reference_front = true_front(name, n_front_points)

    def run(self, optimizer, rng: np.random.Generator, progress=NullProgress()) -> RunResult:
        front = optimizer.minimize(self.problem)
        feasible = front.violation <= 0
        metrics = {"n_front": float(len(front)), "n_feasible": float(feasible.sum())}
        if feasible.any():
            metrics.update(front_quality(front.F[feasible], self.reference_front))
        else:
            metrics.update(dict.fromkeys(["gd", "igd", "gd_mean", "igd_mean", "igd_plus", "hv", "hv_ratio"], np.nan))
        return RunResult(metrics=metrics)
