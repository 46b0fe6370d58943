"""The runs a reproduction report reads: per reading and sweep, the records of the run folder
``<out>/<reading>/<sweep>`` and (when allowed) those of the archive part ``<reading>/<sweep>``
(:mod:`harness.results.archive`) that the folder does not have; each sweep read once per report."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from harness.results.archive import ArchiveError
from harness.results.records import RECORD_NAME, records_table
from harness.results.resultset import ARCHIVE_PREFIX, Results, load


@dataclass
class StudyRuns:
    """The sweeps of one study folder ``out``, read on first use; ``archive``: fall back on the archive."""

    out: Path
    archive: bool = True
    _read: dict = field(default_factory=dict, repr=False)

    def results(self, reading: str, sweep: str) -> Results | None:
        key = (reading, sweep)
        if key not in self._read:
            self._read[key] = self._load(reading, sweep)
        return self._read[key]

    def _load(self, reading: str, sweep: str) -> Results | None:
        directory = Path(self.out) / reading / sweep
        folder = None
        if directory.is_dir() and next(directory.rglob(RECORD_NAME), None) is not None:
            folder = load(directory, quiet=True)
        if not self.archive:
            return folder
        try:
            part = load(f"{ARCHIVE_PREFIX}{reading}/{sweep}")
        except ArchiveError:
            return folder
        if folder is None:
            return part
        # the folder's runs, and the archived ones it does not have (a study skips the seeds the archive holds)
        own = {r["config_hash"] for r in folder.records}
        records = [r for r in part.records if r["config_hash"] not in own] + folder.records
        return Results(records, folder.settings or part.settings, folder.name, folder.path, part=True)

    def ok(self, reading: str, sweep: str) -> tuple[list[dict], pd.DataFrame]:
        """The records of one sweep of one reading, and the table of its ``ok`` runs."""
        found = self.results(reading, sweep)
        records = found.records if found else []
        table = records_table(records) if records else pd.DataFrame()
        return records, (table[table["status"] == "ok"] if len(table) else table)

    def from_archive(self, reading: str, sweep: str) -> bool:
        found = self.results(reading, sweep)
        return bool(found and found.part)
