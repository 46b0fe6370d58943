"""Pareto dominance on objective matrices (minimisation): the one non-dominated filter of the code base.

Two objectives (the common case, and the archives' hot path) use an exact sort, compiled
(:mod:`harness.indicators.dominance_kernels`, imported on the first call, so importing this module does not load
numba): ordered by ``(f1, f2)``, a row is dominated iff an earlier row has ``f2`` at most its own, unless
that row is identical to it. More objectives, or NaN, go to moocore. Both follow moocore's semantics: a row
is kept when no other row dominates it (``all(<=)`` and ``any(<)``); of identical rows all are kept with
``keep_duplicates``, else only the first.
"""

from __future__ import annotations

import numpy as np

from harness.api import violation


def nondominated_mask(F: np.ndarray, keep_duplicates: bool = False) -> np.ndarray:
    """Boolean mask of the rows of ``F (n, n_obj)`` that no other row dominates.

    Of a set of identical rows only the first is kept unless ``keep_duplicates``.
    """
    F = np.asarray(F, dtype=float)
    n = len(F)
    if n == 0:
        return np.zeros(0, dtype=bool)
    if F.ndim == 2 and F.shape[1] == 2:
        kernels = compiled()
        F = np.ascontiguousarray(F)
        if not kernels.has_nan(F):
            return kernels.two_objective_mask(F, bool(keep_duplicates))
    import moocore  # about 0.2 s to import: only where it is needed

    return np.asarray(moocore.is_nondominated(F, keep_weakly=keep_duplicates), dtype=bool)


def compiled():
    """:mod:`harness.indicators.dominance_kernels`, imported (with numba) on first use."""
    from harness.indicators import dominance_kernels

    return dominance_kernels


def constrained_nondominated_mask(F: np.ndarray, G: np.ndarray) -> np.ndarray:
    """Non-dominated feasible rows when any row is feasible; otherwise the rows of least total violation.

    This is the usual feasibility-first reading of "the non-dominated set" of a constrained problem.
    """
    v = violation(G)
    feasible = v <= 0
    mask = np.zeros(len(F), dtype=bool)
    if feasible.any():
        idx = np.flatnonzero(feasible)
        mask[idx[nondominated_mask(F[idx])]] = True
    elif len(F):
        mask[int(np.argmin(v))] = True
    return mask
