"""The Hydra callback that closes a multirun: summary tables, a count, and the list of failed jobs.

Hydra skips ``on_multirun_end`` when a job raises, which is why the task records failures instead of
raising. Everything here is read back from the records on disk, so it works the same for every launcher
(jobs in this process, in joblib workers, or on cluster nodes).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from harness.records import read_records


class SweepSummary(Callback):
    def __init__(self, **_: Any):
        self.started = time.time()

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        self.started = time.time()

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        from harness import app, report

        sweep_dir = Path(config.hydra.sweep.dir)
        records = read_records(sweep_dir)
        failed = [r for r in records if r["status"] != "ok"]
        skipped = sum(1 for r in records if r["status"] == "ok" and (r.get("finished") or 0) < self.started)
        print(
            f"sweep {sweep_dir}: {len(records)} records, {len(records) - len(failed)} ok "
            f"({skipped} skipped as already done), {len(failed)} failed",
            flush=True,
        )
        if records:
            settings = config.report
            try:
                written = report.write_summary(
                    records, sweep_dir, by=list(settings.by) if settings.by else None,
                    metrics=list(settings.metrics) if settings.metrics else None,
                    control=None if settings.control is None else str(settings.control),
                    reference=settings.reference, negligible=settings.negligible,
                )
                print("summary: " + ", ".join(str(p) for p in written), flush=True)
            except (KeyError, ValueError) as err:  # a table setting that does not fit these records
                print(f"warning: no summary table: {err.args[0] if err.args else err}", file=sys.stderr, flush=True)
        if failed:
            names = ", ".join(f"{Path(r['path']).name} ({r['error']})" for r in failed)
            print(f"failed jobs: {names}", file=sys.stderr, flush=True)
            app.failures.extend(r["path"] for r in failed)
