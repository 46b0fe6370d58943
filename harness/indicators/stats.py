"""Comparing an arm (one optimizer, one mode, ...) with a control arm, one metric at a time.

Every function takes plain arrays of one metric's values, one value per run. NaN values (a run whose metric
could not be computed) are left out. Conventions:

- p-values are two-sided;
- :func:`a12` is the probability that a run of the *first* argument scores higher than one of the second
  (ties count half), so it says nothing about "better" until combined with the metric's direction in
  :func:`mark`;
- :func:`signed_rank` wants paired arrays: ``a[i]`` and ``b[i]`` come from the same seed, hence the same
  measurement noise, so the test sees only the difference the arm makes.
"""

from __future__ import annotations

import numpy as np

#: what :func:`mark` returns
BETTER, WORSE, NO_DIFFERENCE, NO_JUDGEMENT = "+", "-", "=", ""
#: up to this many pairs :func:`signed_rank` is exact (scipy's own threshold for its exact method)
EXACT_MAX_PAIRS = 50


def _finite(values) -> np.ndarray:
    values = np.asarray(values, dtype=float).ravel()
    return values[~np.isnan(values)]


def rank_sum(a, b) -> float:
    """Two-sided p-value of the Wilcoxon rank-sum (Mann-Whitney U) test that ``a`` and ``b`` come from the
    same distribution; runs are treated as independent. NaN when either side has no values.

    Uses :func:`scipy.stats.mannwhitneyu`, which (unlike ``ranksums``) corrects for ties and is exact for
    small samples without ties.
    """
    a, b = _finite(a), _finite(b)
    if len(a) == 0 or len(b) == 0:
        return float("nan")
    from scipy import stats

    return float(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)


def paired_finite(a, b) -> tuple[np.ndarray, np.ndarray]:
    """``a`` and ``b`` (same length, ``a[i]`` paired with ``b[i]``) without the pairs where either is NaN."""
    a, b = np.asarray(a, dtype=float).ravel(), np.asarray(b, dtype=float).ravel()
    if a.shape != b.shape:
        raise ValueError(f"paired samples differ in length: {len(a)} and {len(b)}")
    keep = ~(np.isnan(a) | np.isnan(b))
    return a[keep], b[keep]


def signed_rank(a, b) -> float:
    """Two-sided p-value of the Wilcoxon signed-rank test that the paired differences ``a - b`` are
    symmetric about zero. NaN without pairs; 1 when every difference is zero (no evidence of any effect;
    scipy would return NaN or 1 with a division warning).

    Zero differences are dropped (scipy's default ``zero_method="wilcox"``). Up to
    :data:`EXACT_MAX_PAIRS` pairs the p-value is exact, ties included (:func:`_exact_signed_rank`);
    beyond, it is scipy's tie-corrected normal approximation.
    """
    a, b = paired_finite(a, b)
    differences = a - b
    if len(differences) == 0:
        return float("nan")
    if not np.any(differences):
        return 1.0
    if len(differences) <= EXACT_MAX_PAIRS:
        return _exact_signed_rank(differences)
    from scipy import stats

    return float(stats.wilcoxon(differences, alternative="two-sided", method="asymptotic").pvalue)



def _exact_signed_rank(differences: np.ndarray) -> float:
    """Exact two-sided signed-rank p-value, also with tied or zero differences.

    scipy is exact only without ties; with ties (common for counts, and for runs that end alike) and at
    most 13 pairs it enumerates all 2^n sign patterns, about half a second per test, which adds up over
    arms and metrics at the end of every sweep. Here the null distribution of W+ (the rank sum of the
    positive differences, each rank in or out with probability 1/2) is built by convolution instead; the
    ranks are counted in halves so that midranks of ties stay integers.
    """
    ranks, positive = _signed_ranks(differences)
    half_ranks = np.rint(2 * ranks).astype(int)
    observed = half_ranks[positive].sum()
    null = np.zeros(half_ranks.sum() + 1)
    null[0] = 1.0
    for rank in half_ranks:
        with_rank = np.zeros_like(null)
        with_rank[rank:] = null[:-rank]
        null = 0.5 * (null + with_rank)
    return float(min(1.0, 2 * min(null[: observed + 1].sum(), null[observed:].sum())))


def _signed_ranks(differences: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ranks of ``|differences|`` without the zeros (ties get midranks), and which are positive."""
    nonzero = differences[differences != 0]
    from scipy import stats

    return stats.rankdata(np.abs(nonzero)), nonzero > 0


def paired_a12(a, b) -> float:
    """The signed-rank counterpart of :func:`a12` for paired runs: the share of the rank sum of
    ``|a - b|`` that falls on pairs where ``a`` is higher, W+ / (W+ + W-), zero differences left out.
    0.5 means no effect (also when no pair differs), 1 that ``a`` is higher in every pair that differs;
    it is (1 + r) / 2 for the matched-pairs rank-biserial correlation r. NaN without pairs.
    """
    a, b = paired_finite(a, b)
    if len(a) == 0:
        return float("nan")
    ranks, positive = _signed_ranks(a - b)
    return float(ranks[positive].sum() / ranks.sum()) if len(ranks) else 0.5


def holm(p_values) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values, in the input order; NaN entries stay NaN and do not count as tests.

    With the ``m`` p-values sorted ascending, the ``k``-th (from 0) is multiplied by ``m - k``; a running
    maximum keeps the adjusted values in the same order as the raw ones, and they are capped at 1.
    Rejecting where the adjusted value is below alpha controls the family-wise error rate at alpha.
    """
    p_values = np.asarray(p_values, dtype=float)
    adjusted = np.full(p_values.shape, np.nan)
    tested = np.flatnonzero(~np.isnan(p_values))
    order = tested[np.argsort(p_values[tested], kind="stable")]
    factors = len(order) - np.arange(len(order))
    adjusted[order] = np.minimum(np.maximum.accumulate(p_values[order] * factors), 1.0)
    return adjusted


def a12(a, b) -> float:
    """Vargha-Delaney effect size: P(a > b) + 0.5 P(a = b) for a random run of each; 0.5 means no effect,
    1 that every run of ``a`` is above every run of ``b``. NaN when either side has no values.

    Conventional reading of ``|A12 - 0.5|``: below 0.06 negligible, 0.06 small, 0.14 medium, 0.21 large.
    """
    a, b = _finite(a), _finite(b)
    if len(a) == 0 or len(b) == 0:
        return float("nan")
    greater = (a[:, None] > b[None, :]).mean()
    equal = (a[:, None] == b[None, :]).mean()
    return float(greater + 0.5 * equal)


#: half-width of the band of negligible effects around A12 = 0.5 (Vargha and Delaney 2000: below 0.06,
#: i.e. A12 in [0.44, 0.56], an effect is negligible)
NEGLIGIBLE_A12 = 0.06


def negligible(a12_value: float, half_width: float = NEGLIGIBLE_A12) -> bool:
    """Whether an (unpaired) Vargha-Delaney A12 says the two samples differ by a negligible effect."""
    return bool(np.isfinite(a12_value) and abs(a12_value - 0.5) <= half_width)


def mark(
    p_adjusted: float, effect_a12: float, direction: str | None, alpha: float = 0.05,
    practical_a12: float = float("nan"), half_width: float = 0.0,
) -> str:
    """``"+"`` when the arm is significantly better than the control, ``"-"`` when significantly worse,
    ``"="`` when the difference is not significant at ``alpha`` (or negligible), ``""`` when there is nothing
    to judge (no test, or a metric without a better direction).

    ``p_adjusted`` is the (Holm-adjusted) p-value of the test that decides; ``effect_a12`` is the effect
    size on the same footing as that test, of the arm against the control (:func:`paired_a12` for the
    signed-rank test, :func:`a12` for the rank-sum test), and gives the side: for a ``"min"`` metric the
    arm is better when its values tend to be lower (below 0.5), for a ``"max"`` metric when higher.
    Practical significance: with ``half_width > 0`` a significant difference whose unpaired A12
    (``practical_a12``, which compares the two arms' distributions) lies within ``0.5 +- half_width`` is
    negligible and marked ``"="``: many paired seeds make tiny consistent differences significant.
    """
    if direction not in ("min", "max") or np.isnan(p_adjusted):
        return NO_JUDGEMENT
    if p_adjusted >= alpha or np.isnan(effect_a12) or effect_a12 == 0.5:
        return NO_DIFFERENCE
    if half_width > 0 and negligible(practical_a12, half_width):
        return NO_DIFFERENCE
    arm_is_higher = effect_a12 > 0.5
    return BETTER if arm_is_higher == (direction == "max") else WORSE
