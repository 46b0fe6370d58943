"""Front-quality indicators: one definition each, named apart where the literature uses one name twice.

All take objective matrices ``(n, n_obj)`` of a minimisation problem.

- :func:`generational_distance` / :func:`inverted_generational_distance` are Van Veldhuizen's original forms,
  ``sqrt(sum_i d_i^2) / n`` (the metrics ``gd`` and ``igd``). They are *not* pymoo's ``GD``/``IGD``, which are
  plain means of distances; those are :func:`gd_mean` / :func:`igd_mean`.
- :func:`igd_plus` and :func:`hypervolume` come from moocore.
"""

from __future__ import annotations

import numpy as np

from harness.api import MetricInfo

#: what :func:`front_quality` returns, for problems to declare (``metric_info = {**INDICATOR_INFO, ...}``)
INDICATOR_INFO = {
    "gd": MetricInfo("min", description="generational distance, sqrt(sum d^2) / n (Van Veldhuizen)", label="GD"),
    "igd": MetricInfo("min", description="inverted generational distance, sqrt(sum d^2) / n", label="IGD"),
    "gd_mean": MetricInfo("min", description="pymoo's GD: mean distance to the reference", label="GD (mean)"),
    "igd_mean": MetricInfo("min", description="pymoo's IGD: mean distance from the reference", label="IGD (mean)"),
    "igd_plus": MetricInfo("min", description="IGD+ (moocore)", label="IGD+"),
    "hv": MetricInfo("max", description="hypervolume of the normalised front, reference point 1.1", label="HV"),
    "hv_ratio": MetricInfo("max", description="hv over the reference front's own", label="HV ratio"),
}


def _nearest_distances(from_points: np.ndarray, to_points: np.ndarray) -> np.ndarray:
    """Euclidean distance from each row of ``from_points`` to its nearest row of ``to_points``."""
    from scipy.spatial.distance import cdist

    return cdist(np.atleast_2d(from_points), np.atleast_2d(to_points)).min(axis=1)


def generational_distance(obtained: np.ndarray, reference: np.ndarray) -> float:
    """Generational distance, ``sqrt(sum_i d_i^2) / n_obtained``, d_i from each obtained point to the reference."""
    d = _nearest_distances(obtained, reference)
    return float(np.sqrt(np.sum(d**2)) / len(d))


def inverted_generational_distance(obtained: np.ndarray, reference: np.ndarray) -> float:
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
    import moocore

    return float(moocore.igd_plus(np.atleast_2d(obtained), ref=np.atleast_2d(reference)))


def hypervolume(obtained: np.ndarray, ref_point: np.ndarray) -> float:
    """Hypervolume dominated by ``obtained`` and bounded by ``ref_point``; from moocore (0 if nothing dominates it)."""
    obtained = np.atleast_2d(obtained)
    inside = np.all(obtained < ref_point, axis=1)
    if not inside.any():
        return 0.0
    import moocore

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
        "gd": generational_distance(obtained, reference),
        "igd": inverted_generational_distance(obtained, reference),
        "gd_mean": gd_mean(obtained, reference),
        "igd_mean": igd_mean(obtained, reference),
        "igd_plus": igd_plus(obtained, reference),
        "hv": hv,
        "hv_ratio": hv / hv_ref if hv_ref > 0 else float("nan"),
    }
