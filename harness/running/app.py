"""The Hydra application behind ``python -m harness`` and :func:`harness.sweep`.

The task function runs one job (see :mod:`harness.running.runner`) in Hydra's output directory: it claims the job
(:mod:`harness.running.locks`), skips it when its ``ok`` record is there, runs it (with the problem and optimizer the
sweeper's check built, when it did), writes the job's line into its log (``app.log``) and, in a sweep, into
the sweep's ledger (:mod:`harness.running.ledger`), which the launching process shows as progress and counts when the
sweep ends (:class:`harness.running.multirun.SweepRun`). Failures are recorded, never raised, so the other jobs of a
sweep still run; the driver (``__main__``, :func:`harness.sweep`) turns them into the exit code.
"""

from __future__ import annotations

import copy
import logging
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from harness.running import ledger
from harness.running.locks import describe
from harness.config import CONFIG_DIR
from harness.running.multirun import SweepRun
from harness.running.progress import terminal_progress
from harness.running.runner import JobSpec, Outcome, job_line, run_once

log = logging.getLogger("harness")
#: run-only keys ``python -m harness`` adds to every command line (not part of a record's overrides)
ADDED_KEYS = ("launch_dir=", "sweep_id=")


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="config")
def task(cfg: DictConfig) -> dict:
    hydra_cfg = HydraConfig.get()
    run = SweepRun.current()
    task_overrides = list(hydra_cfg.overrides.task)
    spec = JobSpec(
        problem_name=hydra_cfg.runtime.choices.get("problem", "?"),
        optimizer_name=hydra_cfg.runtime.choices.get("optimizer", "?"),
        output_dir=Path(hydra_cfg.runtime.output_dir),
        overrides=[o for o in task_overrides if not o.startswith(ADDED_KEYS)],
    )
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    sweep_id = cfg.sweep_id or run.sweep_id
    problem, optimizer = None, copy.deepcopy(run.optimizer)
    checked = run.prepared.pop(tuple(task_overrides), None) if multirun else None
    if checked is not None:  # built by the sweeper's check: this job runs them
        problem = checked.problem
        if run.optimizer is None:
            optimizer = checked.optimizer
    progress = terminal_progress(enabled=cfg.progress and not multirun)
    outcome = run_once(cfg, spec, progress, resume=multirun and cfg.resume, sweep_id=sweep_id, optimizer=optimizer,
                       problem=problem)
    run.runs.append((spec.output_dir, outcome))
    line = job_line(outcome, spec, cfg.seed)
    if outcome.stale:
        log.info(f"took over the stale claim of {describe(outcome.stale)}")
    log.info(line)
    if multirun:
        error = (outcome.record or {}).get("error") if outcome.status == "failed" else None
        ledger.note(Path(hydra_cfg.sweep.dir), sweep_id, spec.output_dir.name, outcome.status, line, error)
    else:
        _report_single(outcome, line, spec, cfg, run)
    return {"status": outcome.status}


def _report_single(outcome: Outcome, line: str, spec: JobSpec, cfg: DictConfig, run: SweepRun) -> None:
    if outcome.status == "claimed":
        run.failures.append(str(spec.output_dir))
        print(f"error: {spec.output_dir} is claimed by a running job ({describe(outcome.holder or {})})", file=sys.stderr)
        return
    record = outcome.record
    if record["status"] != "ok":
        run.failures.append(str(spec.output_dir))
        print(f"error: {record['error']}", file=sys.stderr)
        print(f"(failed record: {spec.output_dir / 'record.json'})", file=sys.stderr)
        return
    print(line)
    print(f"results: {spec.output_dir}")
    for name in sorted(p.name for p in spec.output_dir.iterdir() if p.suffix in (".json", ".csv")):
        print(f"  {name}")
    if cfg.plot and (spec.output_dir / "trace.csv").exists():
        from harness.report import draw as plot

        for path in plot.plot_run(spec.output_dir):
            print(f"  {Path(path).name}")
