"""NCMOGWOA: the Multi-Objective Grey Wolf Optimizer with a constraint penalty (Peng et al. 2024, sec. 4).

MOGWO (Mirjalili, Saremi, Mirjalili, Coelho, *Expert Syst. Appl.* 47, 2016) keeps an external archive of
non-dominated wolves on an adaptive hypercube grid. Every iteration each wolf draws three leaders from the
archive (roulette over occupied cells with weight ``n_c ** -beta``, then a uniform member; leaders 2 and 3
are drawn without the earlier leaders) and moves to the mean of ``L_k - A_k |C_k L_k - X|``, with
``A = 2 a r1 - a``, ``C = 2 r2`` and ``a = 2 - 2 t / T`` (``t = 1 .. T``). The archive takes the
non-dominated set of archive and pack; when over capacity, members are deleted one at a time by roulette
with weight ``n_c ** gamma``. Peng et al. add the penalty ``rho = p_f sum_q max(0, G_q)`` (eq. 41-43;
their equality term ``p_g sum |h|`` has nothing to act on, since the harness's problems have only
inequality constraints) to every objective before any comparison, so infeasible wolves rank behind
feasible ones. Defaults are the paper's Table 1 (``pop_size = 100``, ``n_iter = 10``, ``n_grid = 30``,
``alpha = 0.1``, ``beta = 4``, ``gamma = 2``, ``p_f = 1000``) and Table 4's archive of 50.

Cost: ``pop_size * (n_iter + 1)`` evaluations per call (the initial pack, then one pack per iteration),
one ``evaluate`` call per iteration. When the task sets a budget (``problem.max_evals``) it is spent
exactly and ``n_iter`` is not used: as many iterations as the budget pays for, the last pack truncated
to what is left (:func:`harness.budget.batch_sizes`), with ``T`` that number of iterations.

Warm start (``warm_start=true``, our addition, not the paper's): the initial pack takes up to half its
size in seeds from the previous call's front (:mod:`optimizers.warm_start`), evaluated within the same budget.

Where the MOGWO v1.0 reference code (``MOGWO.m`` and its helpers) and the prose differ, the code is
followed:

- Initial leaders: Algorithm 1 (line 6) picks "the three wolves with the lowest objective values"; the
  code draws every wolf's leaders by roulette from the start, as in every later iteration.
- Leader choice: Peng et al. (sec. 4.2.2) describe taking the least crowded cell and falling back to the
  second least crowded when it holds fewer than three; the code draws each leader by roulette over the
  occupied cells with weight ``n_c ** -beta`` and only excludes the earlier leaders' positions
  (``rep2``, ``rep3``), drawn independently for every wolf.
- ``A`` of the first leader is drawn per dimension, those of the second and third once per wolf
  (``A = 2 a rand() - a``); ``C`` is drawn per dimension for all three.
- The grid is rebuilt only after a deletion, not whenever a new member falls outside it (Algorithm 1
  lines 19-21); members outside fall into the unbounded end cells. The rebuilt grid's cells are first
  used at the next archive update (see :class:`optimizers.archive.GridArchive`).
- The archive keeps the non-dominated set of archive and pack and then trims, rather than the
  one-wolf-at-a-time admission of sec. 4.2.1; the initial archive is not trimmed before the first move.
- ``a = 2 - 2 t / T`` with ``t = 1 .. T``, so the last iteration moves with ``a = 0``.

Further readings: the penalised objectives are what the archive compares and grids; the returned
``Front`` carries the problem's own ``F`` and ``G`` (so a caller can still see infeasibility); exact
duplicate positions are not archived twice (see :mod:`optimizers.archive`); bounds by clipping.

"Nondominated sorting and a crowding distance mechanism": Peng et al.'s introduction (contribution 3) credits
NCMOGWOA with both, but their method section (4.2, Algorithm 1) and the MOGWO code describe neither NSGA-II's
ranked fronts nor its crowding distance. What the code does, as they describe: the archive keeps the
non-dominated set of archive and pack (the first front of a non-dominated sort, the only front MOGWO keeps),
and crowding is measured by the hypercube grid's cell counts (leaders from sparse cells, weight
``n_c^-beta``; deletion from crowded ones, ``n_c^gamma``). No part of the paper says where a crowding
distance would replace the grid, so there is no faithful version to switch to; the sentence is read as
naming these two mechanisms. docs/optimizers.md has the reading.
"""

from __future__ import annotations

import numpy as np

from harness.api import Front, MOProblem
from harness.budget import batch_sizes
from harness.checks import require
from optimizers.archive import GridArchive, Tables, inverse_power_weight, log_weights
from optimizers.warm_start import initial_population


class NCMOGWO:
    """NCMOGWOA with the paper's parameters.

    Parameters
    ----------
    pop_size : wolves in the pack (>= 3).
    n_iter : iterations ``T`` after the initial pack.
    archive_size : archive capacity (>= 3, for three distinct leaders).
    n_grid : grid cells per objective, the two unbounded end cells included (>= 3).
    alpha : grid inflation, fraction of the archive's range added on each side.
    beta : leader selection pressure (weight ``n_c ** -beta``).
    gamma : deletion pressure (weight ``n_c ** gamma``).
    penalty : ``p_f``, the penalty per unit of total inequality violation, in objective units.
    """

    def __init__(
        self,
        pop_size: int = 100,
        n_iter: int = 10,
        archive_size: int = 50,
        n_grid: int = 30,
        alpha: float = 0.1,
        beta: float = 4.0,
        gamma: float = 2.0,
        penalty: float = 1000.0,
    ):
        require(pop_size >= 3, "pop_size", f"must be >= 3 for three leaders, got {pop_size}")
        require(n_iter >= 1, "n_iter", f"must be >= 1, got {n_iter}")
        require(archive_size >= 3, "archive_size", f"must be >= 3 for three leaders, got {archive_size}")
        require(n_grid >= 3, "n_grid", f"must be >= 3 (two unbounded end cells and one inside), got {n_grid}")
        require(alpha >= 0, "alpha", f"must be >= 0, got {alpha}")
        require(beta >= 0, "beta", f"must be >= 0, got {beta}")
        require(gamma >= 0, "gamma", f"must be >= 0, got {gamma}")
        require(penalty >= 0, "penalty", f"must be >= 0, got {penalty}")
        self.pop_size = int(pop_size)
        self.n_iter = int(n_iter)
        self.archive_size = int(archive_size)
        self.n_grid = int(n_grid)
        self.alpha = float(alpha)
        self.beta = float(beta)
        self.gamma = float(gamma)
        self.penalty = float(penalty)

    @property
    def expected_failed_checks(self) -> dict[str, str]:
        """The conformance checks (:mod:`harness.testing`) this faithful MOGWO fails by design at the paper's
        grid and archive, with the cause (docs/validation.md measures it; grid 10 or archive 100 pass both)."""
        if (self.n_grid, self.archive_size) != (30, 50):
            return {}
        cause = (
            "MOGWO's archive at the paper's grid 30 and archive 50: about one member per occupied cell, so the "
            "deletion roulette (n_c^gamma) removes the extreme members as readily as crowded ones, and the grid "
            "rebuilt on the survivors shrinks with them (docs/validation.md, findings)"
        )
        return {"more_budget": f"the front shrinks with more iterations: {cause}",
                "spread": f"the front shrinks to under half of the true front's extent by 5500 evaluations: {cause}"}

    #: the initial pack takes seeds from the previous call's front (optimizers.warm_start)
    supports_warm_start = True

    def minimize(self, problem: MOProblem, rng: np.random.Generator, warm_start: Front | None = None) -> Front:
        sizes = batch_sizes(self.pop_size, self.n_iter, problem.max_evals)
        n, d, T = sizes[0], problem.n_var, len(sizes) - 1
        xl, xu = problem.xl, problem.xu
        leader_weights = Tables(log_weights, inverse_power_weight(self.beta))

        X = initial_population(rng, n, xl, xu, warm_start)
        F, G = problem.evaluate(X)
        archive = GridArchive(self.archive_size, self.n_grid, self.alpha, self.gamma, self.penalty)
        archive.start(X, F, G)
        from optimizers.ncmogwo_kernels import gwo_positions as move  # numba, loaded on the first call

        for t in range(1, T + 1):
            X, n = X[: sizes[t]], sizes[t]  # the budget's last pack may be smaller
            a = 2.0 - 2.0 * t / T
            log_w = leader_weights.up_to(len(archive.cells))
            # drawn at once in the order of the per-wolf loop: the leaders' uniforms (3, 2, n), C / 2 (n, 3, d),
            # the first leader's A (n, d) and the other two leaders' A (n, 2)
            r = rng.random(6 * n + 3 * n * d + n * d + 2 * n)
            X = move(archive.X, archive.cells, log_w, X, r, a, xl, xu)
            F, G = problem.evaluate(X)
            archive.update(X, F, G, rng)

        return Front(archive.X.copy(), archive.F.copy(), archive.G.copy())
