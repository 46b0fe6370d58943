"""MOPSO: multi-objective particle swarm optimization with a repository on an adaptive grid.

Coello Coello, Pulido, Lechuga, *IEEE Trans. Evol. Comput.* 8(3), 2004, as implemented in the common
Yarpiz code (``ypea121``, Kalami Heris 2015). Each particle moves with
``v = w v + c1 r1 (pbest - x) + c2 r2 (leader - x)``, ``x = clip(x + v)``; the leader is drawn per
particle from the repository by roulette over occupied grid cells with weight ``exp(-beta n_c)``, then a
uniform member. A particle may then be mutated (one random coordinate redrawn uniformly within
``pm (ub - lb)`` of its value, ``pm = (1 - (t-1)/(T-1))^(1/mu)``): the mutant replaces the particle if it
dominates it, is discarded if dominated, and otherwise replaces it with probability 1/2. The personal best
is replaced by the new position by the same rule. The repository is the non-dominated set of
repository + swarm; its grid (``n_grid`` bounded cells per objective plus two unbounded end cells,
inflation ``alpha``) is rebuilt every iteration, and when over capacity members are deleted one at a
time with weight ``exp(gamma n_c)``. ``w`` is damped by ``w_damp`` after every iteration. Defaults: Table 4
of Peng et al. 2024 (``w = 0.6``, ``c1 = 1.2``, ``c2 = 2``, ``pop_size = 100``, ``n_iter = 10``,
repository 50, ``beta = gamma = 2``) and the Yarpiz values for the rest (``w_damp = 0.99``,
``n_grid = 7``, ``alpha = 0.1``, ``mu = 0.1``).

Cost: ``pop_size`` initial evaluations, then per iteration ``pop_size`` for the swarm plus one per
mutant (two ``evaluate`` calls per iteration: swarm, then all mutants together). With the defaults about
140 mutants are evaluated per call (``pm`` = 1, 0.31, 0.08, 0.02, ... over the iterations), about 1240
evaluations in all. When the task sets a budget (``problem.max_evals``) it is spent exactly and the
mutants count against it: the schedules (``pm``, the damping of ``w``) run over ``T`` = the iterations the
budget would pay for without mutation (:func:`harness.budget.batch_sizes`; 10 at 1100 and 100 particles),
and the loop stops when the budget is spent, the last swarm or mutant batch truncated to what is left. At
1100 and the defaults that is about 8.6 iterations: the mutants of the first iterations take the rest.

Warm start (``warm_start=true``, our addition, not the paper's): the initial swarm (and so the first personal
bests) takes up to half its size in seeds from the previous call's front (:mod:`optimizers.warm_start`),
evaluated within the same budget.

Readings and places where the Yarpiz code was followed, or was not:

- The repository takes the swarm's *current* non-dominated particles. The Yarpiz loop adds
  ``pop(~[pop.IsDominated])`` with the flags computed once at initialisation and never refreshed, so it
  only ever offers the initially non-dominated particles; that is a bug, not the algorithm (Coello et al.
  offer every non-dominated particle), and is not reproduced.
- Constraints: Coello et al.'s (2004) rule, the algorithm's own: feasible beats infeasible, the smaller
  total violation beats the larger, and Pareto dominance decides between feasible points. It applies to
  the repository, the personal-best update and the mutation test. The Yarpiz code has no constraints.
- ``pm`` with ``n_iter = 1`` (a 0/0 in the Yarpiz formula) is 1.
- The mutation is applied after the swarm's evaluation and costs one more evaluation per mutant, as in
  the Yarpiz code (Coello et al. mutate before evaluating).
- Per-particle random draws are made for the whole swarm at once (same distribution as the per-particle
  loop, since nothing a particle does in an iteration affects another before the repository update).
- Exact duplicate positions are kept once in the repository (see :mod:`optimizers.archive`).
"""

from __future__ import annotations

import numpy as np

from harness.api import Front, MOProblem, violation
from harness.budget import batch_sizes
from harness.checks import require, require_probability
from optimizers.archive import (
    NO_MASK,
    Tables,
    constrained_archive_mask,
    exp_weight,
    grid_steps,
    kernels,
    log_time_per_unit,
    log_weights,
)
from optimizers.warm_start import initial_population

#: no grid to rebuild after a deletion (the repository's grid is rebuilt at every update)
NO_GRID = np.zeros(0)


class MOPSO:
    """Yarpiz-style MOPSO with the paper's parameters.

    Parameters
    ----------
    pop_size : particles (>= 1).
    n_iter : iterations ``T`` after the initial swarm.
    archive_size : repository capacity (>= 1).
    w : inertia weight at the first iteration.
    w_damp : factor applied to ``w`` after every iteration, in (0, 1].
    c1, c2 : personal and global learning coefficients (>= 0).
    n_grid : bounded grid cells per objective (two unbounded end cells come on top), >= 1.
    alpha : grid inflation, fraction of the repository's range added on each side.
    beta : leader selection pressure (weight ``exp(-beta n_c)``).
    gamma : deletion pressure (weight ``exp(gamma n_c)``).
    mu : mutation rate, in (0, 1]; the mutation probability at iteration t is ``(1 - (t-1)/(T-1))^(1/mu)``.
    """

    def __init__(
        self,
        pop_size: int = 100,
        n_iter: int = 10,
        archive_size: int = 50,
        w: float = 0.6,
        w_damp: float = 0.99,
        c1: float = 1.2,
        c2: float = 2.0,
        n_grid: int = 7,
        alpha: float = 0.1,
        beta: float = 2.0,
        gamma: float = 2.0,
        mu: float = 0.1,
    ):
        require(pop_size >= 1, "pop_size", f"must be >= 1, got {pop_size}")
        require(n_iter >= 1, "n_iter", f"must be >= 1, got {n_iter}")
        require(archive_size >= 1, "archive_size", f"must be >= 1, got {archive_size}")
        require(np.isfinite(w), "w", f"must be finite, got {w}")
        require(0 < w_damp <= 1, "w_damp", f"must be in (0, 1], got {w_damp}")
        require(c1 >= 0, "c1", f"must be >= 0, got {c1}")
        require(c2 >= 0, "c2", f"must be >= 0, got {c2}")
        require(n_grid >= 1, "n_grid", f"must be >= 1, got {n_grid}")
        require(alpha >= 0, "alpha", f"must be >= 0, got {alpha}")
        require(beta >= 0, "beta", f"must be >= 0, got {beta}")
        require(gamma >= 0, "gamma", f"must be >= 0, got {gamma}")
        require_probability(mu, "mu")
        require(mu > 0, "mu", f"must be > 0 (it is the exponent 1/mu), got {mu}")
        self.pop_size = int(pop_size)
        self.n_iter = int(n_iter)
        self.archive_size = int(archive_size)
        self.w = float(w)
        self.w_damp = float(w_damp)
        self.c1 = float(c1)
        self.c2 = float(c2)
        self.n_grid = int(n_grid)
        self.alpha = float(alpha)
        self.beta = float(beta)
        self.gamma = float(gamma)
        self.mu = float(mu)

    def _mutation_probability(self, t: int, T: int) -> float:
        if T == 1:
            return 1.0
        return (1.0 - (t - 1) / (T - 1)) ** (1.0 / self.mu)

    #: the initial swarm (and so the personal bests) takes seeds from the previous call's front
    #: (optimizers.warm_start)
    supports_warm_start = True

    def minimize(self, problem: MOProblem, rng: np.random.Generator, warm_start: Front | None = None) -> Front:
        from optimizers import mopso_kernels as moves  # numba, loaded on the first call

        k = kernels()
        sizes = batch_sizes(self.pop_size, self.n_iter, problem.max_evals)
        n, d, T = sizes[0], problem.n_var, len(sizes) - 1
        left = None if problem.max_evals is None else problem.max_evals - n  # evaluations left in the budget
        xl, xu = problem.xl, problem.xu
        width = xu - xl
        leader_weights = Tables(log_weights, exp_weight(-self.beta))
        deletion_times = Tables(log_time_per_unit, exp_weight(self.gamma))
        steps = grid_steps(self.n_grid + 1)

        X = initial_population(rng, n, xl, xu, warm_start)
        V = np.zeros((n, d))
        F, G = _evaluated(problem, X)
        v = violation(G)
        best_X, best_F, best_v = X.copy(), F.copy(), v.copy()
        # the repository's records [X | F | G | v] and their cells on the grid rebuilt on them
        m, q = F.shape[1], G.shape[1]
        rep, cells = self._repository(np.empty((0, d + m + q + 1)), X, F, G, v, steps)

        w = self.w
        for t in range(1, T + 1):
            if left is not None and left < n:  # the budget's last swarm: its first particles, or none
                if left == 0:
                    break
                n = left
                X, V, best_X, best_F, best_v = X[:n], V[:n], best_X[:n], best_F[:n], best_v[:n]
            # the leaders' uniforms (1, 2, n), r1 and r2 (2, n, d), the mutation draws (n), in the loop's order
            r = rng.random(3 * n + 2 * n * d)
            leader_table = leader_weights.up_to(len(cells))
            X, V = moves.pso_move(rep[:, :d], cells, leader_table, r, X, V, best_X, w, self.c1, self.c2, xl, xu)
            F, G = _evaluated(problem, X)
            v = violation(G)

            pm = self._mutation_probability(t, T)
            mutated = np.flatnonzero(r[2 * n + 2 * n * d :] < pm)
            if left is not None:  # the mutants count against the budget too
                left -= n
                mutated = mutated[:left]
                left -= mutated.size
            coordinate = rng.integers(d, size=mutated.size) if mutated.size else mutated
            # the mutants' new coordinates, their coin flips, then the personal bests' coin flips
            coin = rng.random(2 * mutated.size + n)
            mutant = moves.pso_mutants(X, mutated, coordinate, coin, pm, width, xl, xu)
            if mutated.size:
                mutant_F, mutant_G = _evaluated(problem, mutant)
            else:
                mutant_F, mutant_G = np.empty((0, m)), np.empty((0, q))
            moves.pso_select(X, F, G, v, mutated, mutant, mutant_F, mutant_G, violation(mutant_G),
                         coin[mutated.size :], best_X, best_F, best_v)

            rep, cells = self._repository(rep, X, F, G, v, steps)
            if len(rep) > self.archive_size:
                threshold = rng.standard_exponential(len(rep))
                times = deletion_times.up_to(len(rep))
                rep, cells, _ = k.trim(rep, cells, len(rep) - self.archive_size, times, threshold, NO_GRID, 0.0, 0, 0)
            w *= self.w_damp

        return Front(rep[:, :d].copy(), rep[:, d : d + m].copy(), rep[:, d + m : d + m + q].copy())

    def _repository(self, rep, X, F, G, v, steps):
        """Repository + swarm filtered by the feasibility rule, and the cells on a grid rebuilt on them."""
        from optimizers import mopso_kernels

        d, m = X.shape[1], F.shape[1]
        if kernels().two_objective_route(rep[:, d : d + m], F, v, 0.0, False):
            mask = NO_MASK
        else:
            mask = constrained_archive_mask(
                np.concatenate([rep[:, :d], X]), np.concatenate([rep[:, d : d + m], F]), np.concatenate([rep[:, -1], v])
            )
        return mopso_kernels.repository_merge(rep, X, F, G, v, steps, self.alpha, mask)


def _evaluated(problem: MOProblem, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``F, G`` as float arrays of their own (the swarm's rows are replaced in place)."""
    F, G = problem.evaluate(X)
    return np.array(F, dtype=float), np.array(G, dtype=float)
