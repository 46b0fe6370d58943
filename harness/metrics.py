"""Front-quality indicators: one definition each, named apart where the literature uses one name twice.

All take objective matrices ``(n, n_obj)`` of a minimisation problem.

- :func:`gd_paper` / :func:`igd_paper` are Van Veldhuizen's forms used by Peng et al. (2024, sec. 5.5):
  ``sqrt(sum_i d_i^2) / n``. They are *not* pymoo's ``GD``/``IGD``, which are plain means of distances;
  those are :func:`gd_mean` / :func:`igd_mean`.
- :func:`igd_plus` and :func:`hypervolume` come from moocore.
"""

from __future__ import annotations

import moocore
import numpy as np
from scipy.spatial.distance import cdist


def _nearest_distances(from_points: np.ndarray, to_points: np.ndarray) -> np.ndarray:
    """Euclidean distance from each row of ``from_points`` to its nearest row of ``to_points``."""
    return cdist(np.atleast_2d(from_points), np.atleast_2d(to_points)).min(axis=1)


def gd_paper(obtained: np.ndarray, reference: np.ndarray) -> float:
    """Generational distance, ``sqrt(sum_i d_i^2) / n_obtained``, d_i from each obtained point to the reference."""
    d = _nearest_distances(obtained, reference)
    return float(np.sqrt(np.sum(d**2)) / len(d))


def igd_paper(obtained: np.ndarray, reference: np.ndarray) -> float:
    """Inverted GD, ``sqrt(sum_i d_i^2) / n_reference``, d_i from each reference point to the closest obtained."""
    d = _nearest_distances(reference, obtained)
    return float(np.sqrt(np.sum(d**2)) / len(d))


def gd_mean(obtained: np.ndarray, reference: np.ndarray) -> float:
    """pymoo's GD: the mean distance from each obtained point to the reference set."""
    return float(_nearest_distances(obtained, reference).mean())


def igd_mean(obtained: np.ndarray, reference: np.ndarray) -> float:
    """pymoo's (and moocore's) IGD: the mean distance from each reference point to the obtained set."""
    return float(_nearest_distances(reference, obtained).mean())


def igd_plus(obtained: np.ndarray, reference: np.ndarray) -> float:
    """IGD+ (Ishibuchi et al. 2015), weakly Pareto-compliant; from moocore."""
    return float(moocore.igd_plus(np.atleast_2d(obtained), ref=np.atleast_2d(reference)))


def hypervolume(obtained: np.ndarray, ref_point: np.ndarray) -> float:
    """Hypervolume dominated by ``obtained`` and bounded by ``ref_point``; from moocore (0 if nothing dominates it)."""
    obtained = np.atleast_2d(obtained)
    inside = np.all(obtained < ref_point, axis=1)
    if not inside.any():
        return 0.0
    return float(moocore.hypervolume(obtained[inside], ref=ref_point))


def normalise(points: np.ndarray, ideal: np.ndarray, nadir: np.ndarray) -> np.ndarray:
    """Scale objectives so that ``ideal`` maps to 0 and ``nadir`` to 1 (a zero span is left unscaled)."""
    span = np.where(nadir - ideal > 0, nadir - ideal, 1.0)
    return (np.atleast_2d(points) - ideal) / span


def front_quality(obtained: np.ndarray, reference: np.ndarray, hv_margin: float = 0.1) -> dict[str, float]:
    """The standard set of indicators of ``obtained`` against a reference front.

    Indicators are computed on objectives normalised by the reference front's ideal and nadir points, so
    they are comparable across problems and steps; ``hv`` uses the reference point ``1 + hv_margin`` in each
    normalised objective, and ``hv_ratio`` divides it by the reference front's own hypervolume.
    """
    reference = np.atleast_2d(reference)
    ideal, nadir = reference.min(axis=0), reference.max(axis=0)
    obt_n, ref_n = normalise(obtained, ideal, nadir), normalise(reference, ideal, nadir)
    ref_point = np.full(reference.shape[1], 1.0 + hv_margin)
    hv = hypervolume(obt_n, ref_point)
    hv_ref = hypervolume(ref_n, ref_point)
    return {
        "gd": gd_paper(obtained, reference),
        "igd": igd_paper(obtained, reference),
        "gd_mean": gd_mean(obtained, reference),
        "igd_mean": igd_mean(obtained, reference),
        "igd_plus": igd_plus(obtained, reference),
        "hv": hv,
        "hv_ratio": hv / hv_ref if hv_ref > 0 else float("nan"),
    }


#: which way is better for metrics whose name does not say it by the rules in :func:`direction`
DIRECTIONS = {
    "hv": "max",
    "hv_ratio": "max",
    "efficiency": "min",  # pos_rmse over its Cramer-Rao bound: 1 is the best possible
    "n_evals": "min",
    "wall_s": "min",
}
#: a metric whose name contains one of these is an error, a distance, a count of bad events or a cost
_LOWER_IS_BETTER = ("rmse", "err", "gd", "violation", "infeasible", "unobservable", "cond", "_ms_", "evals")


def direction(metric: str) -> str | None:
    """``"min"`` or ``"max"`` when lower or higher values of ``metric`` are better, ``None`` when neither."""
    if metric in DIRECTIONS:
        return DIRECTIONS[metric]
    if metric.startswith("hv"):
        return "max"
    if any(marker in metric for marker in _LOWER_IS_BETTER) or metric.endswith("_s"):
        return "min"
    return None
