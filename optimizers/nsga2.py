"""NSGA-II (Deb et al. 2002) as implemented by pymoo, behind the harness contract.

Constraint handling is pymoo's own (feasibility first, then rank and crowding). The generator passed in
seeds pymoo's own ``numpy.random.Generator`` (pymoo >= 0.6.2 keeps no global random state).
"""

from __future__ import annotations

import functools

import numpy as np

from harness.api import Front, MOProblem
from harness.checks import require


@functools.cache
def _as_pymoo():
    """The adapter class, made on first use: pymoo takes 0.3 s to import, which a config error naming this
    optimizer would otherwise pay (its schema is read from this module)."""
    from pymoo.core.problem import Problem

    class _AsPymoo(Problem):
        """A harness ``MOProblem`` seen through pymoo's vectorized ``Problem`` interface."""

        def __init__(self, problem: MOProblem):
            super().__init__(n_var=problem.n_var, n_obj=problem.n_obj, n_ieq_constr=problem.n_ieq, xl=problem.xl, xu=problem.xu)
            self.problem = problem

        def _evaluate(self, X, out, *args, **kwargs):
            F, G = self.problem.evaluate(X)
            out["F"] = F
            if self.problem.n_ieq:
                out["G"] = G

    return _AsPymoo


class NSGA2:
    """pymoo's NSGA-II with ``pop_size`` individuals for ``n_iter`` generations (``pop_size * n_iter`` evaluations)."""

    def __init__(self, pop_size: int = 100, n_iter: int = 10):
        require(pop_size >= 2, "pop_size", f"must be >= 2, got {pop_size}")
        require(n_iter >= 1, "n_iter", f"must be >= 1, got {n_iter}")
        self.pop_size = int(pop_size)
        self.n_iter = int(n_iter)

    def minimize(self, problem: MOProblem, rng: np.random.Generator) -> Front:
        from pymoo.algorithms.moo.nsga2 import NSGA2 as _PymooNSGA2
        from pymoo.optimize import minimize as pymoo_minimize

        algorithm = _PymooNSGA2(pop_size=self.pop_size)
        seed = int(rng.integers(2**31 - 1))
        result = pymoo_minimize(_as_pymoo()(problem), algorithm, ("n_gen", self.n_iter), seed=seed, verbose=False)
        opt = result.opt
        X, F = opt.get("X"), opt.get("F")
        G = opt.get("G") if problem.n_ieq else np.zeros((len(X), 0))
        return Front(np.asarray(X, dtype=float), np.asarray(F, dtype=float), np.asarray(G, dtype=float))
