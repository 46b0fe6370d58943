"""Warm starts for the bundled optimizers: the initial population seeded with the previous call's front.

The framework hands a plugin that declares ``supports_warm_start = True`` the front its previous call in the
same run returned (``minimize(problem, rng, warm_start=front)``, see :class:`harness.api.WarmStartOptimizer`).
Every bundled optimizer that supports it uses it the same way, here: its initial population is drawn as on a
cold start, and then its first rows are replaced by up to :data:`WARM_SHARE` of the population's size of
distinct decision vectors of that front. The seeds are evaluated with the rest of the initial population, so
the call spends what a cold call spends; the uniform rest keeps the search exploring the whole box where the
problem moved too far for the old front to help. Drawing the full population first keeps the random stream
of a warm call aligned with a cold call of the same seed: the two differ in the seeded rows alone.

Which seeds, when the front has more distinct members than places: evenly spaced along the front ordered by
its objectives (lexicographically, the first objective leading), so that the seeds span it. No random number
is drawn for the choice.
"""

from __future__ import annotations

import numpy as np

from harness.api import Front

#: the largest share of an initial population the seeds of a warm start take (at least one seed)
WARM_SHARE = 0.5


def warm_seeds(front: Front, n: int) -> np.ndarray:
    """At most ``max(1, floor(WARM_SHARE * n))`` distinct rows of ``front.X``, spread along the front."""
    X = np.asarray(front.X, dtype=float)
    F = np.asarray(front.F, dtype=float)
    if len(X) == 0 or n < 1:
        return np.empty((0, X.shape[1] if X.ndim == 2 else 0))
    _, first = np.unique(X, axis=0, return_index=True)
    keep = np.sort(first)  # the first of each distinct row, in the front's order
    X, F = X[keep], F[keep]
    order = np.lexsort(F.T[::-1]) if F.ndim == 2 and F.shape[1] and len(F) == len(X) else np.arange(len(X))
    places = max(1, int(WARM_SHARE * n))
    if len(order) > places:
        order = order[np.linspace(0, len(order) - 1, places).round().astype(int)]
    return X[order]


def initial_population(
    rng: np.random.Generator, n: int, xl: np.ndarray, xu: np.ndarray, warm_start: Front | None = None
) -> np.ndarray:
    """``n`` points drawn uniformly in the box ``[xl, xu]`` (as a cold start draws them), the first rows
    replaced by :func:`warm_seeds` of ``warm_start`` when it is given (clipped into the box)."""
    X = xl + rng.random((n, len(xl))) * (xu - xl)
    if warm_start is not None:
        inside = Front(np.clip(np.asarray(warm_start.X, dtype=float), xl, xu), warm_start.F, warm_start.G)
        seeds = warm_seeds(inside, n)
        X[: len(seeds)] = seeds
    return X
