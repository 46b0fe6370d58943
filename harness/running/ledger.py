"""What each job of one sweep did: the bookkeeping that stays true when a sweep folder is reused.

A folder may hold records of earlier sweeps, of other configs, or of a sweep running beside this one, so the
counts, the failures and the exit code of a sweep come from its own ledger, not from the records found: every
job of the sweep (in any launcher's worker) writes one small entry, ``<sweep dir>/.harness/<sweep id>/<job
dir name>.json``, saying whether it ran (``ok`` or ``failed``), was skipped (an ``ok`` record of the same
config was there), or was left to another sweep that holds its claim (``claimed``). The sweep id is the
run-only key ``sweep_id``, which ``python -m harness`` sets once per command.
"""

from __future__ import annotations

import json
import shutil
import uuid
from pathlib import Path

from harness.results.records import atomic_write_text

LEDGER_DIR = ".harness"
STATUSES = ("ok", "failed", "skipped", "claimed")


def new_sweep_id() -> str:
    return uuid.uuid4().hex[:12]


def ledger_dir(sweep_dir: Path, sweep_id: str) -> Path:
    return Path(sweep_dir) / LEDGER_DIR / sweep_id


def note(sweep_dir: Path, sweep_id: str, job: str, status: str, line: str, error: str | None = None) -> None:
    """Write the entry of one job (atomically, as every file of the harness)."""
    entry = {"job": job, "status": status, "line": line, "error": error}
    atomic_write_text(ledger_dir(sweep_dir, sweep_id) / f"{job}.json", json.dumps(entry) + "\n")


def entries(sweep_dir: Path, sweep_id: str, known: set[str] | frozenset = frozenset()) -> list[dict]:
    """The entries not in ``known`` (job names), oldest first."""
    found = []
    for path in Path(ledger_dir(sweep_dir, sweep_id)).glob("*.json"):
        if path.stem in known:
            continue
        try:
            found.append((path.stat().st_mtime, json.loads(path.read_text(encoding="utf-8"))))
        except (OSError, ValueError):  # vanished or unreadable: it is read again at the next look
            continue
    return [entry for _, entry in sorted(found, key=lambda pair: (pair[0], pair[1].get("job", "")))]


def counts(found: list[dict]) -> dict[str, int]:
    return {status: sum(1 for e in found if e.get("status") == status) for status in STATUSES}


def remove(sweep_dir: Path, sweep_id: str) -> None:
    """Drop the sweep's ledger once its summary is written (and the ledger folder when it is empty)."""
    shutil.rmtree(ledger_dir(sweep_dir, sweep_id), ignore_errors=True)
    try:
        (Path(sweep_dir) / LEDGER_DIR).rmdir()
    except OSError:
        pass
