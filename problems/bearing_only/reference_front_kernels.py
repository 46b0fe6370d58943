"""The compiled (numba) filter behind :meth:`.reference_front.ReferenceFrontGrid.front`, imported on the first
front (numba costs half a second to import; cached on disk, see :mod:`harness.indicators.dominance_kernels`).

The grid's objectives stay numpy's (:meth:`.step_problem.StepProblem.objectives` broadcast over the grid; the
optimizers' rows go through :mod:`.step_kernels`, bit for bit the same); this kernel only picks the grid points
to keep, in one pass over the grid instead of a dozen array passes.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from harness.compiled import announce
from harness.indicators.dominance_kernels import count_at_or_below, two_objective_mask

announce(__file__)


@njit(cache=True)
def front_indices(f1, f2, g1, g2, stride):
    """Flat (row-major) indices, ascending, of the feasible (``g1[j] <= 0``, ``g2[i, j] <= 0``) grid points
    that no other feasible point dominates; ``ok`` False if an objective is NaN.

    First the front of the feasible points of the subgrid of every ``stride``-th row and column; every point
    strictly dominated by a step of that staircase (no worse in f1, strictly worse in f2) is dropped; the
    non-dominated set of the rest is the answer (the staircase's points are grid points, so dropping what
    they dominate changes nothing but the time).
    """
    rows, cols = f1.shape
    n_coarse = 0
    for i in range(0, rows, stride):
        for j in range(0, cols, stride):
            if g1[j] <= 0.0 and g2[i, j] <= 0.0:
                n_coarse += 1
    coarse = np.empty((n_coarse, 2))
    k = 0
    for i in range(0, rows, stride):
        for j in range(0, cols, stride):
            if g1[j] <= 0.0 and g2[i, j] <= 0.0:
                coarse[k, 0], coarse[k, 1] = f1[i, j], f2[i, j]
                k += 1
    if n_coarse and (np.isnan(coarse).any()):
        return np.zeros(0, dtype=np.int64), False
    stairs = coarse[two_objective_mask(coarse, False)] if n_coarse else coarse
    stairs = stairs[np.argsort(stairs[:, 0], kind="mergesort")]
    stair_f1 = np.ascontiguousarray(stairs[:, 0])
    survivors = np.empty(rows * cols, dtype=np.int64)
    n = 0
    for i in range(rows):
        for j in range(cols):
            if g1[j] <= 0.0 and g2[i, j] <= 0.0:
                a, b = f1[i, j], f2[i, j]
                if a != a or b != b:
                    return np.zeros(0, dtype=np.int64), False
                if stairs.shape[0]:
                    lo = count_at_or_below(stair_f1, a)  # one past the last step with f1 at most a
                    if lo > 0 and b > stairs[lo - 1, 1]:
                        continue
                survivors[n] = i * cols + j
                n += 1
    survivors = survivors[:n]
    F = np.empty((n, 2))
    for p in range(n):
        F[p, 0], F[p, 1] = f1.flat[survivors[p]], f2.flat[survivors[p]]
    return survivors[two_objective_mask(F, False)], True
