"""MOAOA: the Arithmetic Optimization Algorithm with a MOGWO-style archive.

AOA (Abualigah, Diabat, Mirjalili, Abd Elaziz, Gandomi, *Comput. Methods Appl. Mech. Eng.* 376, 2021)
moves every solution, dimension by dimension, around a best solution ``L`` with one of four arithmetic
operators. With the *math optimizer accelerated* schedule ``MOA(t) = 0.2 + 0.8 t / T`` and the *math
optimizer probability* ``MOP(t) = 1 - t^(1/alpha) / T^(1/alpha)`` (``t = 1 .. T``), and the scaled span
``s_j = mu (ub_j - lb_j) + lb_j``, each coordinate becomes

- with probability ``MOA``: ``L_j / (MOP + eps) * s_j`` (division, if ``r2 > 0.5``) or ``L_j * MOP * s_j``
  (multiplication),
- otherwise: ``L_j - MOP * s_j`` (subtraction, if ``r3 > 0.5``) or ``L_j + MOP * s_j`` (addition),

then is clipped to the box. The multi-objective form follows the archive-based MAOA code (Khodadadi et
al. 2022, ``MAOA.m``): ``L`` is one leader per solution drawn from a MOGWO archive (roulette over
occupied cells with weight ``n_c ** -beta``), the archive is MOGWO's (non-dominated archive + population,
deletion with weight ``n_c ** gamma``, grid rebuilt after deletion: :class:`optimizers.archive.GridArchive`).
Defaults: ``alpha = 5``, ``mu = 0.499`` (AOA's code), the paper's common parameters (Table 4:
``pop_size = 100``, ``n_iter = 10``, archive 50, ``beta = gamma = 2``), the MOGWO grid of Table 1
(``n_grid = 30``, inflation 0.1).

Cost: ``pop_size * (n_iter + 1)`` evaluations, one ``evaluate`` call per iteration. When the task sets a
budget (``problem.max_evals``) it is spent exactly and ``n_iter`` is not used: as many iterations as it pays
for, the last batch truncated (:func:`harness.budget.batch_sizes`), with ``T`` that number of iterations.

Warm start (``warm_start=true``, our addition, not the paper's): the initial population takes up to half its
size in seeds from the previous call's front (:mod:`optimizers.warm_start`), evaluated within the same budget.

Readings and places where the code was followed over the prose:

- The span ``s = mu (ub - lb) + lb`` is AOA's released code (``(UB-LB)*Mu+LB``), kept as the default
  (``span="aoa"``). It is an offset from the lower bound, not a width: for a variable whose box is symmetric
  about zero it is almost nothing (the step problem's turn rate in [-0.2618, 0.2618] rad/s gets
  ``s = -5.2e-4`` rad/s), and for a box of negative bounds it can be negative. ``span="relative"`` reads it
  as the width ``s = mu (ub - lb)``; docs/optimizers.md gives its measured effect on the step problem
  (``benchmarks/moaoa_span.py``).
- ``mu = 0.499`` as the AOA code gives (docs/optimizers.md, "MOAOA"); MAOA's code uses 0.1 (and ``beta = 4``; Table 4
  gives 2, used here).
- As in AOA's code, a solution's new position depends only on its leader (the previous position is not
  used), and every coordinate draws its own ``r1, r2, r3``; the leader is drawn once per solution.
- MAOA's code evaluates the solution inside the per-dimension loop (``nVar`` evaluations of which only the
  last counts); here each solution is evaluated once, after all its coordinates moved.
- Constraints: neither AOA nor MAOA handles them in the optimizer (MAOA's test problems add a penalty
  inside the objective). Here the penalty of Peng et al. eq. 41-43, ``rho = p_f sum_q max(0, G_q)`` with
  ``p_f = 1000``, is added to every objective before the archive compares, as for NCMOGWOA; the returned
  ``Front`` carries the problem's own ``F`` and ``G``.
- Exact duplicate positions are archived once (see :mod:`optimizers.archive`). Late in a run, with
  ``MOP`` near 0, the subtraction and addition operators return the leader itself; these copies are
  therefore evaluated (and counted) but add nothing to the archive.
"""

from __future__ import annotations

import numpy as np

from harness.api import Front, MOProblem
from harness.budget import batch_sizes
from harness.checks import require, require_probability
from optimizers.archive import GridArchive, Tables, inverse_power_weight, log_weights
from optimizers.warm_start import initial_population

SPANS = ("aoa", "relative")
_EPS = np.finfo(float).eps  # MATLAB's eps, keeps the division operator finite when MOP = 0


class MOAOA:
    """Archive-based multi-objective AOA.

    Parameters
    ----------
    pop_size : solutions per iteration (>= 3).
    n_iter : iterations ``T`` after the initial population.
    archive_size : archive capacity (>= 3).
    alpha : exponent of the MOP schedule (> 0).
    mu : control parameter of the scaled span ``s = mu (ub - lb) + lb``.
    span : ``"aoa"`` (default, AOA's released code: ``s = mu (ub - lb) + lb``) or ``"relative"``
        (``s = mu (ub - lb)``, relative to the box alone; see the readings above).
    moa_min, moa_max : range of the MOA schedule, probabilities in [0, 1].
    n_grid : grid cells per objective, the two unbounded end cells included (>= 3).
    grid_alpha : grid inflation, fraction of the archive's range added on each side.
    beta : leader selection pressure (weight ``n_c ** -beta``).
    gamma : deletion pressure (weight ``n_c ** gamma``).
    penalty : ``p_f``, the penalty per unit of total inequality violation, in objective units.
    """

    def __init__(
        self,
        pop_size: int = 100,
        n_iter: int = 10,
        archive_size: int = 50,
        alpha: float = 5.0,
        mu: float = 0.499,
        span: str = "aoa",
        moa_min: float = 0.2,
        moa_max: float = 1.0,
        n_grid: int = 30,
        grid_alpha: float = 0.1,
        beta: float = 2.0,
        gamma: float = 2.0,
        penalty: float = 1000.0,
    ):
        require(pop_size >= 3, "pop_size", f"must be >= 3, got {pop_size}")
        require(n_iter >= 1, "n_iter", f"must be >= 1, got {n_iter}")
        require(archive_size >= 3, "archive_size", f"must be >= 3, got {archive_size}")
        require(alpha > 0, "alpha", f"must be > 0, got {alpha}")
        require(np.isfinite(mu), "mu", f"must be finite, got {mu}")
        require(span in SPANS, "span", f"must be one of {', '.join(SPANS)}, got {span!r}")
        require_probability(moa_min, "moa_min")
        require_probability(moa_max, "moa_max")
        require(moa_min <= moa_max, "moa_max", f"must be >= moa_min ({moa_min:g}), got {moa_max:g}")
        require(n_grid >= 3, "n_grid", f"must be >= 3 (two unbounded end cells and one inside), got {n_grid}")
        require(grid_alpha >= 0, "grid_alpha", f"must be >= 0, got {grid_alpha}")
        require(beta >= 0, "beta", f"must be >= 0, got {beta}")
        require(gamma >= 0, "gamma", f"must be >= 0, got {gamma}")
        require(penalty >= 0, "penalty", f"must be >= 0, got {penalty}")
        self.pop_size = int(pop_size)
        self.n_iter = int(n_iter)
        self.archive_size = int(archive_size)
        self.alpha = float(alpha)
        self.mu = float(mu)
        self.span = span
        self.moa_min = float(moa_min)
        self.moa_max = float(moa_max)
        self.n_grid = int(n_grid)
        self.grid_alpha = float(grid_alpha)
        self.beta = float(beta)
        self.gamma = float(gamma)
        self.penalty = float(penalty)

    @property
    def expected_failed_checks(self) -> dict[str, str]:
        """The conformance checks (:mod:`harness.testing`) this faithful AOA fails by design, with the cause."""
        failures = {
            "three_objectives": "AOA's operators scale the leader's coordinates, sending them toward 0 and the "
            "bounds as MOP falls; DTLZ2's optimum has x_M = 0.5 (two-objective DTLZ2 in docs/validation.md too)",
        }
        if self.span == "aoa":
            failures["negative_bounds"] = (
                "AOA's span s = mu (ub - lb) + lb is an offset from the lower bound, not a width: in a box with "
                "negative lower bounds it is negative or near zero (span='relative' passes)"
            )
        return failures

    #: the initial population takes seeds from the previous call's front (optimizers.warm_start)
    supports_warm_start = True

    def minimize(self, problem: MOProblem, rng: np.random.Generator, warm_start: Front | None = None) -> Front:
        sizes = batch_sizes(self.pop_size, self.n_iter, problem.max_evals)
        n, d, T = sizes[0], problem.n_var, len(sizes) - 1
        xl, xu = problem.xl, problem.xu
        span = self.mu * (xu - xl) + (xl if self.span == "aoa" else 0.0)  # AOA's ((UB - LB) * Mu + LB)
        leader_weights = Tables(log_weights, inverse_power_weight(self.beta))

        X = initial_population(rng, n, xl, xu, warm_start)
        F, G = problem.evaluate(X)
        archive = GridArchive(self.archive_size, self.n_grid, self.grid_alpha, self.gamma, self.penalty)
        archive.start(X, F, G)
        from optimizers.moaoa_kernels import aoa_positions as move  # numba, loaded on the first call

        for t in range(1, T + 1):
            n = sizes[t]  # the budget's last batch may be smaller
            mop = 1.0 - t ** (1.0 / self.alpha) / T ** (1.0 / self.alpha)
            moa = self.moa_min + t * (self.moa_max - self.moa_min) / T
            log_w = leader_weights.up_to(len(archive.cells))
            # the leaders' uniforms (1, 2, n), then r1, r2, r3 (3, n, d), as the per-solution loop draws them
            r = rng.random(2 * n + 3 * n * d)
            X = move(archive.X, archive.cells, log_w, n, r, mop, moa, span, _EPS, xl, xu)
            F, G = problem.evaluate(X)
            archive.update(X, F, G, rng)

        return Front(archive.X.copy(), archive.F.copy(), archive.G.copy())
