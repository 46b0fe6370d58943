"""Anytime quality of every optimizer call, scored: how good the points evaluated so far are, at checkpoints of the
call's budget (docs/anytime.md).

Inside the measuring boundary (:mod:`harness.running.measure`, :class:`harness.running.anytime.AnytimeRecorder`)
a :class:`CallLog` keeps the ``F``/``G`` rows of every
batch a call evaluates (array appends, no per-point objects), for the calls whose problem says it has a reference
front (:meth:`harness.api.MOProblem.has_reference_front`). After such a call, if its problem gives the front
(:meth:`harness.api.MOProblem.reference_front`, ``None``: no reference this call), the
feasible non-dominated set of the first ``c`` rows is scored at each checkpoint ``c`` (fractions
:data:`FRACTIONS` of the call's budget ``max_evals``, or of the evaluations it made when it has no budget):

- ``hv``: the hypervolume of that set on objectives normalised by the reference front (ideal 0, nadir 1),
  reference point ``1 + HV_MARGIN`` in each objective, over the reference front's own (the ``hv_ratio`` of
  :func:`harness.indicators.metrics.front_quality`); 0 when no point is feasible or inside the box;
- ``igd_plus``: IGD+ (moocore) of that set against the reference front on the same normalised objectives; a
  checkpoint with no feasible point counts as the set ``{reference point}`` (finite, and worse than any
  feasible set inside the box).

Scoring waits for the next call (or the end of the run) so that a problem computes its reference front where
it always did (after the call, for its own metrics) and the framework reuses it, computing none of its own.

Per run the framework keeps the quantiles over the scored calls at each checkpoint (the ``anytime`` run table,
:data:`TABLE_COLUMNS`) and the run's metrics :data:`ANYTIME_METRICS`: the calls scored and the normalised
areas under the HV and IGD+ curves over the budget (each call's trapezoid area over the checkpoints divided by
their span; the median over the calls, since a step whose reference front is nearly a point normalises a few
calls' values far out).
"""

from __future__ import annotations


import numpy as np

from harness.api import ArchiveColumn, MetricInfo, violation
from harness.indicators.dominance import nondominated_mask

#: checkpoints as fractions of a call's budget
FRACTIONS = tuple(round(0.1 * i, 1) for i in range(1, 11))
#: the hypervolume's reference point, ``1 + HV_MARGIN`` in each objective normalised by the reference front
HV_MARGIN = 0.1
#: the name of the per-run table (``anytime.csv`` beside the record)
TABLE = "anytime"
QUANTILES = {"q25": 0.25, "median": 0.5, "q75": 0.75}
INDICATORS = ("hv", "igd_plus")
TABLE_COLUMNS = (
    "fraction", "evals", "calls", "feasible",
    *(f"{indicator}_{stat}" for indicator in INDICATORS for stat in (*QUANTILES, "mean")),
)
#: how the archive keeps the table (harness.results.archive): single precision, ample for curves that are drawn and pooled
ARCHIVE_COLUMNS = {
    "fraction": ArchiveColumn("float64"), "evals": ArchiveColumn("float32"), "calls": ArchiveColumn("int32"),
    "feasible": ArchiveColumn("float32"), **{c: ArchiveColumn("float32") for c in TABLE_COLUMNS[4:]},
}

#: metrics the runner adds to a run that scored any call (framework metrics, beside harness.api's)
ANYTIME_METRICS: dict[str, MetricInfo] = {
    "anytime_calls": MetricInfo(None, "calls", label="anytime calls",
                                description="optimizer calls with a reference front, scored at every checkpoint"),
    "anytime_hv_auc": MetricInfo("max", label="anytime HV AUC",
                                 description="normalised area under the HV-ratio curve over the call's budget "
                                 "(10% to 100%), median over the scored calls"),
    "anytime_igd_plus_auc": MetricInfo("min", label="anytime IGD+ AUC",
                                       description="normalised area under the normalised IGD+ curve over the call's "
                                       "budget (10% to 100%), median over the scored calls"),
}


class CallLog:
    """The rows one call evaluated, in order: lists of arrays appended batch by batch."""

    __slots__ = ("F", "G")

    def __init__(self):
        self.F: list[np.ndarray] = []
        self.G: list[np.ndarray] = []

    def append(self, F, G) -> None:
        # copies: a plugin owns the arrays it was given and may change them in place
        self.F.append(np.array(F, dtype=float))
        self.G.append(np.array(G, dtype=float))

    def rows(self) -> tuple[np.ndarray, np.ndarray]:
        if not self.F:
            return np.zeros((0, 0)), np.zeros((0, 0))
        return np.concatenate(self.F), np.concatenate(self.G)


def checkpoints(n_evals: int, budget: int | None, fractions=FRACTIONS) -> np.ndarray:
    """Evaluation counts at the checkpoints: ``round(f * budget)`` (at least 1), or of ``n_evals`` without a budget."""
    total = budget if budget is not None else n_evals
    return np.maximum(1, np.round(np.asarray(fractions) * total)).astype(int)


def call_curves(F: np.ndarray, G: np.ndarray, reference: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """``(len(counts), 3)``: per checkpoint the HV ratio, the normalised IGD+ and whether any point was feasible,
    of the feasible non-dominated set of the first ``counts[i]`` rows of ``F`` against ``reference``."""
    import moocore

    reference = np.atleast_2d(np.asarray(reference, dtype=float))
    n_obj = reference.shape[1]
    ideal, nadir = reference.min(axis=0), reference.max(axis=0)
    span = np.where(nadir - ideal > 0, nadir - ideal, 1.0)
    ref_n = np.ascontiguousarray((reference - ideal) / span)
    ref_point = np.full(n_obj, 1.0 + HV_MARGIN)
    # one hypervolume object for the call's checkpoints: moocore's per-call checks cost more than a 2-D volume
    volume = moocore.Hypervolume(ref=ref_point)
    hv_front = float(volume(ref_n))
    worst = float(moocore.igd_plus(ref_point[None, :], ref=ref_n))
    feasible = np.flatnonzero(violation(G) <= 0) if len(F) else np.zeros(0, dtype=int)
    candidates = np.ascontiguousarray((F[feasible] - ideal) / span) if len(feasible) else np.zeros((0, n_obj))
    ends = np.searchsorted(feasible, np.asarray(counts), side="left")  # feasible rows among the first counts[i]
    out = np.empty((len(counts), 3))
    kept = np.zeros((0, n_obj))  # the non-dominated feasible set so far
    start, score = 0, (0.0, worst, 0.0)
    for i, stop in enumerate(ends):
        if stop > start:  # else the set, and its scores, are those of the checkpoint before
            pool = np.concatenate([kept, candidates[start:stop]]) if len(kept) else candidates[start:stop]
            mask = nondominated_mask(pool)
            start = stop
            if not (len(kept) and mask[:len(kept)].all() and not mask[len(kept):].any()):  # the set changed
                kept = np.ascontiguousarray(pool[mask])
                # moocore's volume leaves out the points that do not dominate the reference point
                hv = float(volume(kept))
                score = (hv / hv_front if hv_front > 0 else np.nan, float(moocore.igd_plus(kept, ref=ref_n)), 1.0)
        out[i] = score
    return out


def normalised_area(values: np.ndarray, fractions=FRACTIONS) -> np.ndarray:
    """Trapezoid area under each column of ``values (n_checkpoints, ...)`` over ``fractions``, over their span."""
    x = np.asarray(fractions, dtype=float)
    return np.trapezoid(values, x, axis=0) / (x[-1] - x[0])
