"""The anytime quality at the measuring boundary: what :class:`harness.running.measure.MeasuredOptimizer` keeps of
every call and the run's summary of the scored calls (the scoring: :mod:`harness.indicators.anytime`;
docs/anytime.md)."""

from __future__ import annotations

import time
from dataclasses import asdict

import numpy as np

from harness.indicators.anytime import ANYTIME_METRICS, ARCHIVE_COLUMNS, FRACTIONS, INDICATORS, QUANTILES, TABLE, TABLE_COLUMNS, CallLog, call_curves, checkpoints, normalised_area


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
