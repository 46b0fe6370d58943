"""Choosing the applied control from an optimizer's front (paper sec. 4.4, eq. 47; docs/model.md, "Choosing the
control").

1. Keep the feasible non-dominated members (:func:`harness.indicators.dominance.constrained_nondominated_mask`); if no
   member is feasible, fall back to the least-violating one and flag the step infeasible.
2. ``two_stage`` (default): if the planner's range ``R_hat > R_switch`` take the member with the smallest f1
   (ties broken by f2), otherwise TCM. ``tcm``: TCM at every step. ``min_f1``: smallest f1 at every step.
3. TCM = CRITIC weights + TOPSIS closeness over the ``m x 2`` objective matrix (costs):

   - CRITIC: ``z_ij = (max_i f_ij - f_ij) / (max_i f_ij - min_i f_ij)``; ``sigma_j`` the (population)
     standard deviation of column j of z; ``r_jk`` the Pearson correlation of the z columns;
     ``C_j = sigma_j sum_k (1 - r_jk)``; ``w_j = C_j / sum C``. Equal weights when a column is constant
     (its z is undefined) or when every ``C_j`` is 0.
   - TOPSIS: ``n_ij = f_ij / sqrt(sum_i f_ij^2)`` (``vector``, the textbook's; a zero column stays 0) or
     ``n_ij = (f_ij - min_i f_ij) / (max_i f_ij - min_i f_ij)`` (``minmax``; a constant column is 0) [switch;
     the paper does not state it: docs/model.md, "TOPSIS normalisation"]; ``v_ij = w_j n_ij``; ideal
     ``A+_j = min_i v_ij``, anti-ideal ``A-_j = max_i v_ij``; closeness ``D-_i / (D+_i + D-_i)``, taking the
     first maximum; when all members coincide (``D+ + D- = 0``) the first member.

   A one-member set is its own choice.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from harness.indicators.dominance import constrained_nondominated_mask

SELECTIONS = ("two_stage", "tcm", "min_f1")


def critic_weights(F: np.ndarray) -> np.ndarray:
    """CRITIC weights (sum to 1) of the columns of a cost matrix ``F (m, k)``."""
    F = np.asarray(F, dtype=float)
    m, k = F.shape
    equal = np.full(k, 1.0 / k)
    if m < 2:
        return equal
    low, high = F.min(axis=0), F.max(axis=0)
    span = high - low
    if np.any(span <= 0):
        return equal
    z = (high - F) / span
    sigma = z.std(axis=0)
    correlation = np.corrcoef(z, rowvar=False)
    contrast = sigma * np.sum(1.0 - correlation, axis=1)
    total = contrast.sum()
    if not np.isfinite(total) or total <= 0:
        return equal
    return contrast / total


def normalised(F: np.ndarray, normalisation: str = "vector") -> np.ndarray:
    """TOPSIS's normalised matrix: columns over their Euclidean norm (``vector``) or mapped to [0, 1] (``minmax``)."""
    F = np.asarray(F, dtype=float)
    if normalisation == "minmax":
        low = F.min(axis=0)
        span = F.max(axis=0) - low
        return (F - low) / np.where(span > 0, span, 1.0)
    if normalisation != "vector":
        raise ValueError(f"unknown TOPSIS normalisation {normalisation!r}")
    norm = np.sqrt(np.sum(F * F, axis=0))
    return F / np.where(norm > 0, norm, 1.0)


def topsis_closeness(F: np.ndarray, weights: np.ndarray, normalisation: str = "vector") -> np.ndarray:
    """TOPSIS relative closeness (in [0, 1], larger is better) of each row of a cost matrix."""
    v = normalised(F, normalisation) * weights
    d_plus = np.sqrt(np.sum((v - v.min(axis=0)) ** 2, axis=1))
    d_minus = np.sqrt(np.sum((v - v.max(axis=0)) ** 2, axis=1))
    total = d_plus + d_minus
    return np.where(total > 0, d_minus / np.where(total > 0, total, 1.0), 0.0)


def tcm_choice(F: np.ndarray, normalisation: str = "vector") -> int:
    """Index of the TCM (CRITIC + TOPSIS) choice among the rows of ``F``."""
    if len(F) == 1:
        return 0
    return int(np.argmax(topsis_closeness(F, critic_weights(F), normalisation)))


def min_f1_choice(F: np.ndarray) -> int:
    """Index of the row with the smallest f1, ties broken by f2."""
    return int(np.lexsort((F[:, 1], F[:, 0]))[0])


@dataclass
class Choice:
    """The chosen member: its index into the optimizer's front, the rule that chose it, the candidate count."""

    index: int
    chosen_by: str  # "min_f1", "tcm", "single" or "fallback"
    n_candidates: int
    feasible: bool
    candidates: np.ndarray  # indices into the front of the feasible non-dominated members


def choose(
    F: np.ndarray, G: np.ndarray, planner_range: float, r_switch: float, selection: str = "two_stage",
    topsis: str = "vector",
) -> Choice:
    """Pick the applied member of a front with objectives ``F`` and constraints ``G`` (``G <= 0`` feasible)."""
    candidates = np.flatnonzero(constrained_nondominated_mask(F, G))
    feasible = bool(np.all(G[candidates[0]] <= 0.0)) if G.shape[1] else True
    if not feasible:
        return Choice(int(candidates[0]), "fallback", 1, False, candidates)
    if len(candidates) == 1:
        return Choice(int(candidates[0]), "single", 1, True, candidates)
    use_min_f1 = selection == "min_f1" or (selection == "two_stage" and planner_range > r_switch)
    Fc = F[candidates]
    if use_min_f1:
        return Choice(int(candidates[min_f1_choice(Fc)]), "min_f1", len(candidates), True, candidates)
    return Choice(int(candidates[tcm_choice(Fc, topsis)]), "tcm", len(candidates), True, candidates)
