"""A sweep's state in one object (:class:`SweepRun`), and the Hydra callback around a multirun: progress while
it runs, then counts, summary tables and failures.

Every route runs a sweep through one Hydra multirun: ``python -m harness -m ...`` (its ``__main__``),
:func:`harness.sweep` (the same Hydra app in this process) and a study (``python -m harness`` in a
subprocess). The driver holds a :class:`SweepRun` while Hydra runs (``with SweepRun() as run:``); the harness's
sweeper (:mod:`harness.running.sweeper`) checks every job into it before any runs, the task (:mod:`harness.running.app`) runs
each job and reports to it, and this callback starts its progress and ends it with the counts and tables.
Hydra skips ``on_multirun_end`` when a job raises, which is why the task records failures instead of
raising. The counts, the failures and the exit code are this sweep's own, read from its ledger
(:mod:`harness.running.ledger`): a folder reused by earlier sweeps or shared with a concurrent one holds records that
are not this sweep's jobs. The tables read every ``ok`` record of the folder (an arm grows over reruns), and
records of different configs are split, not pooled (:func:`harness.report.build_summary`). Everything is read
back from disk, so it works the same for every launcher (jobs in this process, in joblib workers, on cluster
nodes); a job in another process finds no :class:`SweepRun` and needs none.
"""

from __future__ import annotations

import contextvars
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from harness.running import ledger
from harness.results.records import read_records, warnings_as_lines

_CURRENT: contextvars.ContextVar["SweepRun | None"] = contextvars.ContextVar("harness_sweep_run", default=None)


@dataclass
class Prepared:
    """A job the sweeper composed and checked: its config and the problem and optimizer built by the check,
    which the job runs (so that it builds them once)."""

    #: ``None`` once the launcher has it (composed once); the job takes the entry (built once)
    config: DictConfig | None
    problem: Any
    optimizer: Any


@dataclass
class SweepRun:
    """What one command (or one :func:`harness.sweep` call) runs and how it went, in this process.

    ``optimizer`` is the object a :func:`harness.sweep` runs in place of the config's optimizer (a copy per
    job); ``error`` the config error that stopped the sweep before any job ran; ``failures`` the failed jobs'
    directories (the exit code); ``runs`` (directory, outcome) of the jobs run in this process, in order."""

    optimizer: Any = None
    sweep_dir: Path | None = None
    sweep_id: str = ""
    total: int | None = None
    error: Exception | None = None
    failures: list[str] = field(default_factory=list)
    runs: list[tuple[Path, Any]] = field(default_factory=list)
    #: the sweep's ledger entries (every job's, whichever process ran it), once it ended
    entries: list[dict] = field(default_factory=list)
    summary: Any = None
    prepared: dict[tuple[str, ...], Prepared] = field(default_factory=dict)
    #: the launcher's :class:`harness.running.sweeper.Reseeding` of this sweep (jobs alike but for the seed)
    reseeding: Any = None
    progress: Any = None
    _token: Any = None

    @staticmethod
    def current() -> "SweepRun":
        """The sweep this process is driving, or a new one (a job in a launcher's worker process)."""
        found = _CURRENT.get()
        return found if found is not None else SweepRun()

    def __enter__(self) -> "SweepRun":
        self._token = _CURRENT.set(self)
        return self

    def __exit__(self, *exc) -> None:
        self.stop_progress()
        self.prepared.clear()
        self.reseeding = None
        _CURRENT.reset(self._token)

    def start(self, config: DictConfig) -> None:
        """The multirun begins: its directory and id (the command's, else a new one)."""
        self.sweep_dir = Path(config.hydra.sweep.dir)
        self.sweep_id = config.sweep_id or self.sweep_id or ledger.new_sweep_id()

    def start_progress(self, total: int | None) -> None:
        from harness.running.progress import SweepProgress

        self.total = total
        if self.progress is None:
            self.progress = SweepProgress(self.sweep_dir, self.sweep_id, total)

    def stop_progress(self) -> list[dict]:
        seen = self.progress.stop() if self.progress is not None else []
        self.progress = None
        return seen

    def end(self, config: DictConfig) -> None:
        """The multirun is over: unless a config error stopped it, this sweep's counts, tables and failures."""
        jobs = self.entries = self.stop_progress()
        if self.error is not None:
            return
        report = OmegaConf.to_container(config.report, resolve=True)
        failed, self.summary = finish(self.sweep_dir, self.sweep_id, jobs, self.total, report)
        self.failures.extend(failed)


def job_count(config: DictConfig) -> int | None:
    """The number of jobs of the multirun, where Hydra's basic sweeper makes them (else ``None``)."""
    from harness.config import sweep_jobs
    from harness.running.preflight import BASIC_SWEEPER

    sweeper = config.hydra.sweeper
    if sweeper.get("_target_") != BASIC_SWEEPER:
        return None
    params = sweeper.get("params")
    params = OmegaConf.to_container(params, resolve=False) if params is not None else {}
    return len(sweep_jobs(params, list(config.hydra.overrides.task)))


class SweepSummary(Callback):
    """The callback of ``conf/config.yaml``: starts and ends the :class:`SweepRun` of the process (the harness's
    sweeper starts its progress once it has checked the jobs; any other sweeper's is started here)."""

    def __init__(self, **_: Any):
        pass

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        run = _CURRENT.get()
        if run is None:  # Hydra's app run without a driver (not ``python -m harness``): this callback keeps one
            run = self._own = SweepRun().__enter__()
        from harness.running.preflight import HARNESS_SWEEPER

        run.start(config)
        if config.hydra.sweeper.get("_target_") != HARNESS_SWEEPER:
            run.start_progress(job_count(config))

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        run = SweepRun.current()
        run.end(config)
        own = getattr(self, "_own", None)
        if own is not None:
            own.__exit__(None, None, None)
            self._own = None


def finish(sweep_dir: Path, sweep_id: str, jobs: list[dict], total: int | None, report: dict):
    """The end of a sweep (the CLI's and :func:`harness.sweep`'s): the line counting this sweep's
    ``jobs`` (ledger entries), the tables of the folder's ``ok`` records on the terminal and in files (with
    the ``report`` settings: ``by``, ``metrics``, ``control``, ``reference``, ``negligible``), the failed
    jobs; returns the failed jobs' directories and the summary (``None`` without one)."""
    tally = ledger.counts(jobs)
    failed = [e for e in jobs if e["status"] == "failed"]
    ok = tally["ok"] + tally["skipped"]
    missing = (total or len(jobs)) - len(jobs)
    parts = [f"{total or len(jobs)} jobs, {ok} ok ({tally['skipped']} skipped as already done), {len(failed)} failed"]
    if tally["claimed"]:
        parts.append(f"{tally['claimed']} left to another sweep running them")
    if missing > 0:
        parts.append(f"{missing} not reported")
    print(f"sweep {sweep_dir}: " + ", ".join(parts), flush=True)
    records = warnings_as_lines(read_records, sweep_dir)
    summary = _write_tables(records, sweep_dir, report) if any(r["status"] == "ok" for r in records) else None
    from harness.results.resultset import archive_hint

    hint = archive_hint(records, Path(sweep_dir))
    if hint:
        print(hint, flush=True)
    if failed:
        names = ", ".join(f"{e['job']} ({e['error']})" for e in failed)
        print(f"failed jobs: {names}", file=sys.stderr, flush=True)
    ledger.remove(sweep_dir, sweep_id)
    return [str(Path(sweep_dir) / e["job"]) for e in failed], summary


def _write_tables(records: list[dict], sweep_dir: Path, settings: dict):
    from harness import report

    control = settings.get("control")

    def build(control):
        return warnings_as_lines(
            report.build_summary, records, by=settings.get("by") or None, metrics=settings.get("metrics") or None,
            control=None if control is None else str(control), reference=settings.get("reference"),
            **({"negligible": settings["negligible"]} if settings.get("negligible") is not None else {}),
        )

    try:
        try:
            summary = build(control)
        except report.ReportError as err:
            if control is None or not str(err).startswith("--control"):
                raise
            # a preset's control that this sweep did not run (a new arm alone): its table, with no control
            print(f"note: the control {control} is not among this sweep's arms: no marks", file=sys.stderr, flush=True)
            summary = build(None)
        written = report.write_tables(summary, sweep_dir)
    except (report.ReportError, ValueError) as err:  # a table setting that does not fit these records
        print(f"warning: no summary table: {err}", file=sys.stderr, flush=True)
        return None
    for note in summary.attrs.get("notes", []):
        print(f"note: {note}", file=sys.stderr, flush=True)
    print(report.to_text(summary), flush=True)
    print("summary: " + ", ".join(str(p) for p in written), flush=True)
    return summary
