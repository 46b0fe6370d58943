"""Anytime quality of every optimizer call: how good the points evaluated so far are, at checkpoints of the
call's budget (docs/anytime.md).

Inside the measuring boundary (:mod:`harness.measure`) a :class:`CallLog` keeps the ``F``/``G`` rows of every
batch a call evaluates (array appends, no per-point objects), for the calls whose problem says it has a reference
front (:meth:`harness.api.MOProblem.has_reference_front`). After such a call, if its problem gives the front
(:meth:`harness.api.MOProblem.reference_front`, ``None``: no reference this call), the
feasible non-dominated set of the first ``c`` rows is scored at each checkpoint ``c`` (fractions
:data:`FRACTIONS` of the call's budget ``max_evals``, or of the evaluations it made when it has no budget):

- ``hv``: the hypervolume of that set on objectives normalised by the reference front (ideal 0, nadir 1),
  reference point ``1 + HV_MARGIN`` in each objective, over the reference front's own (the ``hv_ratio`` of
  :func:`harness.metrics.front_quality`); 0 when no point is feasible or inside the box;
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

import time
from dataclasses import asdict

import numpy as np

from harness.api import ArchiveColumn, MetricInfo, violation
from harness.dominance import nondominated_mask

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
#: how the archive keeps the table (harness.archive): single precision, ample for curves that are drawn and pooled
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


class AnytimeRecorder:
    """What the measuring boundary keeps of every call, and the per-run summary of the scored calls.

    :meth:`begin` is called with each call's problem before the plugin sees it and returns the call's
    :class:`CallLog`; :meth:`end` after the call with its evaluation count. A call is scored when the next one
    begins or at :meth:`summary`, so its problem's reference front is asked for after the benchmark problem used
    it. ``seconds`` and ``cpu_seconds`` are the wall and CPU time spent here (s).
    """

    def __init__(self, fractions=FRACTIONS):
        self.fractions = tuple(fractions)
        self.pending: tuple | None = None
        self.curves: list[np.ndarray] = []  # per scored call, (n_checkpoints, 3)
        self.evals: list[np.ndarray] = []
        self.seconds = self.cpu_seconds = 0.0

    def begin(self, problem) -> CallLog | None:
        """The log of the call about to start (``None`` when its problem declares no reference this call)."""
        self.flush()
        if not problem.has_reference_front():
            return None
        log = CallLog()
        self.pending = (problem, log, None)
        return log

    def end(self, n_evals: int) -> None:
        if self.pending is not None:
            problem, log, _ = self.pending
            self.pending = (problem, log, int(n_evals))

    def flush(self) -> None:
        """Score the pending call (if it finished and its problem declares a reference front)."""
        if self.pending is None:
            return
        problem, log, n_evals = self.pending
        self.pending = None
        if n_evals is None or n_evals == 0:  # a failed call, or none evaluated
            return
        tick, tock = time.perf_counter(), time.process_time()
        reference = problem.reference_front()
        if reference is not None and len(reference):
            F, G = log.rows()
            counts = checkpoints(n_evals, problem.max_evals, self.fractions)
            self.curves.append(call_curves(F, G, reference, counts))
            self.evals.append(np.minimum(counts, n_evals))
        self.seconds += time.perf_counter() - tick
        self.cpu_seconds += time.process_time() - tock

    def summary(self):
        """``(metrics, table)``: :data:`ANYTIME_METRICS` and the per-checkpoint quantiles over the scored calls
        (a DataFrame of :data:`TABLE_COLUMNS`); ``({}, None)`` when no call was scored."""
        self.flush()
        if not self.curves:
            return {}, None
        import pandas as pd

        tick, tock = time.perf_counter(), time.process_time()
        curves = np.stack(self.curves)  # (calls, checkpoints, 3)
        columns = {
            "fraction": np.asarray(self.fractions, dtype=float),
            "evals": np.median(np.stack(self.evals), axis=0),
            "calls": np.full(len(self.fractions), len(curves)),
            "feasible": curves[:, :, 2].mean(axis=0),
        }
        for j, indicator in enumerate(INDICATORS):
            values = curves[:, :, j]
            for stat, q in QUANTILES.items():
                columns[f"{indicator}_{stat}"] = np.quantile(values, q, axis=0)
            columns[f"{indicator}_mean"] = values.mean(axis=0)
        areas = normalised_area(curves[:, :, :2].transpose(1, 0, 2), self.fractions)  # (calls, 2)
        metrics = {
            "anytime_calls": float(len(curves)),
            "anytime_hv_auc": float(np.median(areas[:, 0])),
            "anytime_igd_plus_auc": float(np.median(areas[:, 1])),
        }
        self.seconds += time.perf_counter() - tick
        self.cpu_seconds += time.process_time() - tock
        return metrics, pd.DataFrame(columns)[list(TABLE_COLUMNS)]


def declare(declared: dict) -> dict:
    """A record's declarations with the anytime metrics (after the problem's and the framework's own) and the
    ``anytime`` run table the archive keeps."""
    declared = dict(declared)
    metrics = dict(declared.get("metrics") or {})
    for name, info in ANYTIME_METRICS.items():
        metrics.setdefault(name, asdict(info))
    archive = dict(declared.get("archive") or {})
    archive.setdefault(TABLE, {name: asdict(column) for name, column in ARCHIVE_COLUMNS.items()})
    return {**declared, "metrics": metrics, "archive": archive}


# --------------------------------------------------------------------------------------------- arms
#: what :func:`arm_curves` gives per arm and checkpoint, per indicator: the median over the arm's runs of each
#: run's median over its calls, the quartiles over the runs of the same, and the median over the runs of each
#: run's own quartiles over its calls (the spread within a run)
ARM_STATISTICS = ("median", "q25_runs", "q75_runs", "q25_calls", "q75_calls")


def run_tables(records: list[dict]) -> list:
    """The ``anytime`` tables of ``records`` (a folder's or the archive's), those that have one."""
    from harness.records import run_table

    tables = [run_table(r, TABLE) for r in records]
    return [t for t in tables if t is not None]


def arm_curves(arms) -> "pd.DataFrame":
    """One row per arm and checkpoint: the arm's key values, ``fraction``, ``evals`` (median over runs),
    ``runs``, ``calls`` (summed over the runs) and per indicator the :data:`ARM_STATISTICS`
    (``hv_median``, ``hv_q25_runs``, ...); empty when no run of any arm has anytime data."""
    import pandas as pd

    rows = []
    keys = list(arms[0].keys) if arms else []
    for arm in arms:
        tables = [t for t in run_tables(arm.records) if len(t) == len(FRACTIONS)]
        if not tables:
            continue
        for i, fraction in enumerate(tables[0]["fraction"].to_numpy()):
            row = {**dict(zip(arm.keys, arm.values)), "arm": arm.label, "fraction": float(fraction),
                   "evals": float(np.median([t["evals"].iloc[i] for t in tables])), "runs": len(tables),
                   "calls": int(sum(t["calls"].iloc[i] for t in tables))}
            for indicator in INDICATORS:
                medians = np.array([t[f"{indicator}_median"].iloc[i] for t in tables], dtype=float)
                row[f"{indicator}_median"] = float(np.median(medians))
                row[f"{indicator}_q25_runs"], row[f"{indicator}_q75_runs"] = np.quantile(medians, [0.25, 0.75])
                row[f"{indicator}_q25_calls"] = float(np.median([t[f"{indicator}_q25"].iloc[i] for t in tables]))
                row[f"{indicator}_q75_calls"] = float(np.median([t[f"{indicator}_q75"].iloc[i] for t in tables]))
            rows.append(row)
    columns = [*keys, "arm", "fraction", "evals", "runs", "calls",
               *(f"{indicator}_{stat}" for indicator in INDICATORS for stat in ARM_STATISTICS)]
    return pd.DataFrame(rows, columns=columns)


INDICATOR_LABELS = {"hv": "HV ratio (higher is better)", "igd_plus": "normalised IGD+ (lower is better)"}


def draw_curves(arms, out_dir, settings: dict) -> list:
    """``sweep_anytime``: per indicator, each arm's median curve over the budget with the quartiles over its runs
    (band) and the median of the runs' quartiles over calls (dotted); nothing when no run has anytime data."""
    from harness.figures import DEFAULT_FORMATS, colors, new_figure, save, suptitle, title

    table = arm_curves(arms)
    if not len(table):
        return []
    arm_colors = dict(zip([a.label for a in arms], colors(len(arms))))
    fig = new_figure(figsize=(11.5, 4.3), layout="constrained")
    axes = fig.subplots(1, len(INDICATORS))
    for ax, indicator in zip(axes, INDICATORS):
        for label, rows in table.groupby("arm", sort=False):
            color = arm_colors.get(label, "k")
            x = rows["fraction"].to_numpy() * 100
            ax.plot(x, rows[f"{indicator}_median"], color=color, lw=1.4, marker="o", ms=3,
                    label=f"{label} ({int(rows['runs'].iloc[0])} runs, {int(rows['calls'].iloc[0])} calls)")
            ax.fill_between(x, rows[f"{indicator}_q25_runs"], rows[f"{indicator}_q75_runs"], color=color, alpha=0.2,
                            lw=0)
            for stat in ("q25_calls", "q75_calls"):
                ax.plot(x, rows[f"{indicator}_{stat}"], color=color, lw=0.8, ls=":")
        if indicator == "igd_plus" and (table[f"{indicator}_median"] > 0).all():
            ax.set_yscale("log")
        ax.set(xlabel="evaluations (% of the call's budget)", ylabel=INDICATOR_LABELS[indicator])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    what = ("Anytime quality within an optimizer call (line: median over runs of the median over calls; band: "
            "quartiles over runs; dotted: quartiles over calls)")
    suptitle(fig, title(settings, what, int(table.groupby("arm")["runs"].first().sum())))
    return save(fig, out_dir, "sweep_anytime", settings.get("formats", DEFAULT_FORMATS))


def arm_table(curves: "pd.DataFrame", at=(0.1, 0.5, 1.0)) -> "pd.DataFrame":
    """Per arm of :func:`arm_curves`: runs, calls, the median HV ratio and normalised IGD+ at the fractions ``at``
    and the median over runs of the per-run AUC metrics (those of the arm's records, where given)."""
    import pandas as pd

    rows = []
    for label, group in curves.groupby("arm", sort=False):
        row = {"arm": label, "runs": int(group["runs"].iloc[0]), "calls": int(group["calls"].iloc[0])}
        for indicator in INDICATORS:
            for fraction in at:
                value = group.loc[np.isclose(group["fraction"], fraction), f"{indicator}_median"]
                row[f"{indicator} at {fraction:.0%}"] = float(value.iloc[0]) if len(value) else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def to_text(curves: "pd.DataFrame") -> str:
    """The terminal's lines of :func:`arm_table`."""
    table = arm_table(curves)
    return ("Anytime quality within a call (medians over runs of the median over calls; HV ratio higher, "
            "normalised IGD+ lower is better):\n" + table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
