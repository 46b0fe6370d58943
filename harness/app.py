"""The Hydra application behind ``python -m harness``.

The task function runs one job (see :mod:`harness.runner`) in Hydra's output directory: it claims the job
(:mod:`harness.claims`), skips it when its ``ok`` record is there, runs it, writes the job's line into its
log (``app.log``) and, in a sweep, into the sweep's ledger (:mod:`harness.ledger`), which the launching
process shows as progress and counts when the sweep ends (:class:`harness.multirun.SweepSummary`). Failures are
recorded, never raised, so the other jobs of a sweep still run; ``__main__`` turns them into the exit code.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from harness import ledger
from harness import multirun as callback
from harness.claims import describe
from harness.config import CONFIG_DIR
from harness.progress import terminal_progress
from harness.runner import JobSpec, Outcome, job_line, run_once

log = logging.getLogger("harness")
#: run-only keys ``python -m harness`` adds to every command line (not part of a record's overrides)
ADDED_KEYS = ("launch_dir=", "sweep_id=")

#: the running sweep's directory, to tell an interrupted user where to resume
sweep_dir: str | None = None


@hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="config")
def task(cfg: DictConfig) -> dict:
    hydra_cfg = HydraConfig.get()
    spec = JobSpec(
        problem_name=hydra_cfg.runtime.choices.get("problem", "?"),
        optimizer_name=hydra_cfg.runtime.choices.get("optimizer", "?"),
        output_dir=Path(hydra_cfg.runtime.output_dir),
        overrides=[o for o in hydra_cfg.overrides.task if not o.startswith(ADDED_KEYS)],
    )
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    if multirun:
        global sweep_dir
        sweep_dir = hydra_cfg.sweep.dir
    sweep_id = cfg.sweep_id or callback.current_sweep_id
    progress = terminal_progress(enabled=cfg.progress and not multirun)
    outcome = run_once(cfg, spec, progress, resume=multirun and cfg.resume, sweep_id=sweep_id)
    line = job_line(outcome, spec, cfg.seed)
    if outcome.stale:
        log.info(f"took over the stale claim of {describe(outcome.stale)}")
    log.info(line)
    if multirun:
        error = (outcome.record or {}).get("error") if outcome.status == "failed" else None
        ledger.note(Path(hydra_cfg.sweep.dir), sweep_id, spec.output_dir.name, outcome.status, line, error)
    else:
        _report_single(outcome, line, spec, cfg)
    return {"status": outcome.status}


def _report_single(outcome: Outcome, line: str, spec: JobSpec, cfg: DictConfig) -> None:
    if outcome.status == "claimed":
        callback.failures.append(str(spec.output_dir))
        print(f"error: {spec.output_dir} is claimed by a running job ({describe(outcome.holder or {})})", file=sys.stderr)
        return
    record = outcome.record
    if record["status"] != "ok":
        callback.failures.append(str(spec.output_dir))
        print(f"error: {record['error']}", file=sys.stderr)
        print(f"(failed record: {spec.output_dir / 'record.json'})", file=sys.stderr)
        return
    print(line)
    print(f"results: {spec.output_dir}")
    for name in sorted(p.name for p in spec.output_dir.iterdir() if p.suffix in (".json", ".csv")):
        print(f"  {name}")
    if cfg.plot and (spec.output_dir / "trace.csv").exists():
        from harness import plot

        for path in plot.plot_run(spec.output_dir):
            print(f"  {Path(path).name}")
