"""Compiled (numba) kernel of MOPSO's moves and repository; the numpy form it must agree with bit for bit is
``tests/archive_reference.py``. Imported on the optimizer's first call (it loads numba); cached on disk as
:mod:`optimizers.archive_kernels` is (whose docstring says how)."""

from __future__ import annotations

import numpy as np
from numba import njit

from harness.compiled import announce
from optimizers.archive_kernels import (
    cell_labels, clip_value, constrained_dominates_row, grid_edges, select_leaders,
    two_objective_constrained_archive_mask,
)

announce(__file__)


@njit(cache=True)
def pso_move(rep_X, cells, log_weight, r, X, V, best_X, w, c1, c2, xl, xu):
    """MOPSO's new velocities and positions ``(X, V)``, one leader per particle; ``r`` holds the leader
    uniforms ``(1, 2, n)`` and then ``r1, r2`` as ``(2, n, d)``."""
    n, d = X.shape
    leaders = select_leaders(cells, n, 1, log_weight, r[: 2 * n].reshape((1, 2, n)))
    rs = r[2 * n : 2 * n + 2 * n * d].reshape((2, n, d))
    X_new, V_new = np.empty((n, d)), np.empty((n, d))
    for i in range(n):
        for j in range(d):
            L = rep_X[leaders[i, 0], j]
            V_new[i, j] = w * V[i, j] + c1 * rs[0, i, j] * (best_X[i, j] - X[i, j]) + c2 * rs[1, i, j] * (L - X[i, j])
            X_new[i, j] = clip_value(X[i, j] + V_new[i, j], xl[j], xu[j])
    return X_new, V_new


@njit(cache=True)
def pso_mutants(X, mutated, coordinate, r, pm, width, xl, xu):
    """The mutants: one coordinate of each mutated particle redrawn within ``pm`` of its range."""
    mutant = X[mutated].copy()
    for k in range(mutated.size):
        j = coordinate[k]
        centre = X[mutated[k], j]
        low = max(centre - pm * width[j], xl[j])
        high = min(centre + pm * width[j], xu[j])
        mutant[k, j] = low + r[k] * (high - low)
    return mutant


@njit(cache=True)
def pso_select(X, F, G, v, mutated, mutant, mutant_F, mutant_G, mutant_v, coin, best_X, best_F, best_v):
    """In place: the mutants that replace their particles (dominating, or neither dominating nor dominated
    and ``coin < 0.5``), then the personal bests by the same rule; ``coin`` holds the mutants' then the
    particles' uniforms."""
    m = mutated.size
    for k in range(m):
        i = mutated[k]
        better = constrained_dominates_row(mutant_F, mutant_v, k, F, v, i)
        worse = constrained_dominates_row(F, v, i, mutant_F, mutant_v, k)
        if better or (not worse and coin[k] < 0.5):
            X[i] = mutant[k]
            F[i] = mutant_F[k]
            G[i] = mutant_G[k]
            v[i] = mutant_v[k]
    for i in range(X.shape[0]):
        better = constrained_dominates_row(F, v, i, best_F, best_v, i)
        worse = constrained_dominates_row(best_F, best_v, i, F, v, i)
        if better or (not worse and coin[m + i] < 0.5):
            best_X[i] = X[i]
            best_F[i] = F[i]
            best_v[i] = v[i]


@njit(cache=True)
def repository_merge(rep, X, F, G, v, steps, alpha, given):
    """MOPSO's repository before trimming: the feasibility-rule archive mask of repository + swarm
    (``given``, or the compiled two-objective filter's where the caller chose that route), the kept records ``[X | F | G | v]`` and their cells on a grid rebuilt on them."""
    d, m, q = X.shape[1], F.shape[1], G.shape[1]
    n_old, n_new = rep.shape[0], X.shape[0]
    records = np.empty((n_old + n_new, d + m + q + 1))
    records[:n_old] = rep
    records[n_old:, :d] = X
    records[n_old:, d : d + m] = F
    records[n_old:, d + m : d + m + q] = G
    records[n_old:, d + m + q] = v
    if given.size == records.shape[0]:
        mask = given
    else:
        mask = two_objective_constrained_archive_mask(
            records[:, :d], np.ascontiguousarray(records[:, d : d + m]), np.ascontiguousarray(records[:, -1])
        )
    kept = records[mask]
    Fk = np.ascontiguousarray(kept[:, d : d + m])
    return kept, cell_labels(Fk, grid_edges(Fk, steps, alpha))
