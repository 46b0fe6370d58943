"""Progress through tqdm: a single episode's steps, and a sweep's jobs (done/total, failed, elapsed, ETA).

On a terminal both are tqdm bars on stderr. Elsewhere (a log file, CI, a pipe) a single run shows nothing and
a sweep prints one plain line per finished job with the same counts, so a log says how far a sweep got.
"""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path

from harness.api import NullProgress


def _is_terminal(stream) -> bool:
    return bool(getattr(stream, "isatty", lambda: False)())


class TerminalProgress:
    """An episode's steps as a tqdm bar: ``512/1000 steps [00:01<00:01, 341 steps/s, pos_err=12.3]``."""

    def __init__(self, stream=None):
        self.stream = stream or sys.stderr
        self.bar = None

    def start(self, total: int) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=max(int(total), 1), unit="steps", file=self.stream, mininterval=0.1, leave=True)

    def advance(self, **info: float) -> None:
        if info:
            self.bar.set_postfix({k: f"{v:.3g}" for k, v in info.items()}, refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def terminal_progress(enabled: bool = True, stream=None):
    """A :class:`TerminalProgress` when ``stream`` (default stderr) is a terminal, else a no-op."""
    stream = stream or sys.stderr
    if enabled and _is_terminal(stream):
        return TerminalProgress(stream)
    return NullProgress()


class SweepProgress:
    """Watches a sweep's ledger (:mod:`harness.running.ledger`) from the process that launched it and shows each job
    as it finishes, whichever launcher ran it: a tqdm bar with the job lines above it on a terminal, else one
    line per job ending ``[3/10 done, 1 failed, 00:12 elapsed, ETA 00:28]``."""

    def __init__(self, sweep_dir: Path, sweep_id: str, total: int | None, stream=None, out=None, interval: float = 0.25):
        from tqdm import tqdm

        self.sweep_dir, self.sweep_id, self.total = Path(sweep_dir), sweep_id, total or None
        self.stream, self.out = stream or sys.stderr, out or sys.stdout
        self.seen: dict[str, dict] = {}
        self.started = time.time()
        self.bar = None
        if _is_terminal(self.stream):
            self.bar = tqdm(total=self.total, unit="job", desc="sweep", file=self.stream, dynamic_ncols=True)
            self.bar.set_postfix(failed=0)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, args=(interval,), name="sweep-progress", daemon=True)
        self._thread.start()

    @property
    def failed(self) -> int:
        return sum(1 for e in self.seen.values() if e.get("status") == "failed")

    def _watch(self, interval: float) -> None:
        while not self._stop.wait(interval):
            self.poll()

    def poll(self) -> None:
        from harness.running import ledger

        for entry in ledger.entries(self.sweep_dir, self.sweep_id, set(self.seen)):
            self.seen[entry["job"]] = entry
            self._show(entry)

    def counts(self) -> str:
        from tqdm import tqdm

        done, elapsed = len(self.seen), time.time() - self.started
        total = f"/{self.total}" if self.total else ""
        eta = ""
        if self.total and done:
            eta = f", ETA {tqdm.format_interval(elapsed / done * max(self.total - done, 0))}"
        return f"[{done}{total} done, {self.failed} failed, {tqdm.format_interval(elapsed)} elapsed{eta}]"

    def _show(self, entry: dict) -> None:
        if self.bar is None:
            print(f"{entry['line']}  {self.counts()}", file=self.out, flush=True)
            return
        self.bar.write(entry["line"], file=self.out)
        self.bar.set_postfix(failed=self.failed, refresh=False)
        self.bar.update(1)

    def stop(self) -> list[dict]:
        """Stop watching, show what is left, and return every entry seen."""
        self._stop.set()
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join()
        self.poll()
        if self.bar is not None:
            self.bar.close()
        return list(self.seen.values())
