"""Standard multi-objective test problems from pymoo (ZDT1-3, DTLZ2 with two or more objectives, constrained
BNH and SRN) as :class:`harness.api.MOProblem` objects, with their true Pareto fronts, and two problems made
to catch plugin bugs: :class:`Rebox` (a problem seen through another box, for example one with negative lower
bounds) and :class:`AllInfeasible` (no feasible point at all).

The framework's conformance suite (:mod:`harness.testing`) tests optimizers on them; the validation benchmark
problem (``problem=zdt1`` ...) scores runs against them; ``problem=pymoo`` sees any of pymoo's problems through
:class:`PymooProblem` too.
"""

from __future__ import annotations

import numpy as np

from harness.api import MOProblem
from harness.indicators.dominance import nondominated_mask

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
    """A pymoo problem seen through the harness contract (``max_evals``: the task's budget per call)."""

    def __init__(self, pymoo_problem, max_evals: int | None = None, front: np.ndarray | None = None):
        self.pymoo_problem = pymoo_problem
        super().__init__(
            pymoo_problem.n_var, pymoo_problem.n_obj, pymoo_problem.n_ieq_constr, pymoo_problem.xl, pymoo_problem.xu,
            max_evals,
        )
        #: the reference front's objectives (``reference_front``); None: none known
        self.front = front

    def reference_front(self) -> np.ndarray | None:
        return self.front

    def has_reference_front(self) -> bool:
        return self.front is not None

    def evaluate(self, X):
        F, G = self.pymoo_problem.evaluate(np.atleast_2d(X), return_values_of=["F", "G"])
        if G is None or self.n_ieq == 0:
            G = np.zeros((len(F), 0))
        return np.asarray(F, dtype=float), np.asarray(G, dtype=float)


def standard_problem(name: str, n_var: int | None = None, max_evals: int | None = None, **kwargs) -> PymooProblem:
    """The named problem (``n_var`` and pymoo's keyword arguments override the standard size; DTLZ2 with
    ``n_obj = M`` has ``M + 9`` variables unless ``n_var`` says otherwise, k = 10 as in Deb et al.)."""
    from pymoo.problems import get_problem

    if name not in PROBLEMS:
        raise ValueError(f"unknown standard problem {name!r}; available: {', '.join(PROBLEMS)}")
    pymoo_name, defaults = PROBLEMS[name]
    options = {**defaults, **kwargs}
    if name == "dtlz2" and "n_obj" in kwargs:
        options["n_var"] = int(kwargs["n_obj"]) + 9
    if n_var is not None:
        options["n_var"] = int(n_var)
    return PymooProblem(get_problem(pymoo_name, **options), max_evals)


def true_front(name: str, n_points: int = 1000, problem: MOProblem | None = None) -> np.ndarray:
    """The true Pareto front of a named problem, about ``n_points`` points (a dense feasible filter for BNH/SRN;
    for DTLZ2 with three or more objectives the Das-Dennis directions nearest that count, on the unit sphere)."""
    problem = problem or standard_problem(name)
    if name == "dtlz2" and problem.n_obj == 2:
        # pymoo's DTLZ2 front needs reference directions; for two objectives it is the quarter circle
        angle = np.linspace(0.0, np.pi / 2, n_points)
        return np.column_stack([np.cos(angle), np.sin(angle)])
    if name == "dtlz2":
        from pymoo.util.ref_dirs import get_reference_directions
        from pymoo.util.reference_direction import get_partition_closest_to_points

        partitions = get_partition_closest_to_points(n_points, problem.n_obj)
        directions = get_reference_directions("das-dennis", problem.n_obj, n_partitions=partitions)
        return directions / np.linalg.norm(directions, axis=1, keepdims=True)
    if name in ("bnh", "srn"):
        return dense_front(problem, n_points)
    if name == "zdt3":
        # ZDT3's front is disconnected; pymoo names its size argument differently here
        return np.asarray(problem.pymoo_problem.pareto_front(n_points=n_points), dtype=float)
    return np.asarray(problem.pymoo_problem.pareto_front(n_pareto_points=n_points), dtype=float)


def dense_front(problem: MOProblem, n_per_axis: int) -> np.ndarray:
    """Non-dominated feasible points of a dense grid (``n_per_axis`` points an axis) over a small problem's box."""
    axes = [np.linspace(lo, hi, n_per_axis) for lo, hi in zip(problem.xl, problem.xu)]
    X = np.column_stack([a.ravel() for a in np.meshgrid(*axes)])
    F, G = problem.evaluate(X)
    F = F[np.all(G <= 0, axis=1) & np.isfinite(F).all(axis=1)]
    return F[nondominated_mask(F)]


class Rebox(MOProblem):
    """``problem`` seen through the box ``[xl, xu]``: ``x`` maps affinely onto the problem's own box, so the
    objectives, constraints and true front are unchanged. A box with negative lower bounds and unequal widths
    catches optimizers that assume ``xl = 0`` or a common width."""

    def __init__(self, problem: MOProblem, xl, xu, max_evals: int | None = None):
        super().__init__(problem.n_var, problem.n_obj, problem.n_ieq, xl, xu, max_evals)
        if np.any(self.xu <= self.xl):
            raise ValueError("Rebox needs xl < xu in every variable")
        self.inner = problem

    def evaluate(self, X):
        unit = (np.atleast_2d(X) - self.xl) / (self.xu - self.xl)
        return self.inner.evaluate(self.inner.xl + unit * (self.inner.xu - self.inner.xl))


def negative_box(n_var: int) -> tuple[np.ndarray, np.ndarray]:
    """A box with every lower bound negative and widths 1, 2, 4, 1, ...: ``[-(j + 1), -(j + 1) + 2^(j mod 3)]``."""
    xl = -(np.arange(n_var) + 1.0)
    return xl, xl + 2.0 ** (np.arange(n_var) % 3)


class AllInfeasible(MOProblem):
    """Two ZDT1-like objectives on ``[0, 1]^n_var`` under one constraint no point satisfies:
    ``G = 0.1 + sum_j (x_j - 0.3)^2 > 0``. The least-violating point is ``x = 0.3`` (violation 0.1); an
    optimizer should return its least-violating members rather than fail or return nothing."""

    least_violation = 0.1

    def __init__(self, n_var: int = 5, max_evals: int | None = None):
        super().__init__(n_var, 2, 1, np.zeros(n_var), np.ones(n_var), max_evals)

    def evaluate(self, X):
        X = np.atleast_2d(X)
        f1 = X[:, 0]
        g = 1.0 + 9.0 * X[:, 1:].mean(axis=1) if X.shape[1] > 1 else np.ones(len(X))
        F = np.column_stack([f1, g * (1.0 - np.sqrt(np.clip(f1 / g, 0.0, None)))])
        G = (self.least_violation + ((X - 0.3) ** 2).sum(axis=1))[:, None]
        return F, G
