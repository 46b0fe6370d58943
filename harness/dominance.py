"""Pareto dominance on objective matrices (minimisation), delegated to moocore."""

from __future__ import annotations

import moocore
import numpy as np


def nondominated_mask(F: np.ndarray, keep_duplicates: bool = False) -> np.ndarray:
    """Boolean mask of the rows of ``F (n, n_obj)`` that no other row dominates.

    Of a set of identical rows only the first is kept unless ``keep_duplicates``.
    """
    F = np.asarray(F, dtype=float)
    if len(F) == 0:
        return np.zeros(0, dtype=bool)
    return np.asarray(moocore.is_nondominated(F, keep_weakly=keep_duplicates), dtype=bool)


def constrained_nondominated_mask(F: np.ndarray, G: np.ndarray) -> np.ndarray:
    """Non-dominated feasible rows when any row is feasible; otherwise the rows of least total violation.

    This is the usual feasibility-first reading of "the non-dominated set" of a constrained problem.
    """
    violation = np.maximum(G, 0.0).sum(axis=1) if G.shape[1] else np.zeros(len(F))
    feasible = violation <= 0
    mask = np.zeros(len(F), dtype=bool)
    if feasible.any():
        idx = np.flatnonzero(feasible)
        mask[idx[nondominated_mask(F[idx])]] = True
    elif len(F):
        mask[int(np.argmin(violation))] = True
    return mask
