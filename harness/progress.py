"""A one-line progress display for a single episode on a terminal (nothing when output is not a terminal)."""

from __future__ import annotations

import sys
import time

from harness.api import NullProgress


class TerminalProgress:
    """``[#####.....] 512/1000 steps  341 steps/s  pos_err=12.3`` redrawn in place, at most 10 times a second."""

    def __init__(self, stream=sys.stderr, width: int = 30):
        self.stream = stream
        self.width = width

    def start(self, total: int) -> None:
        self.total, self.done = max(int(total), 1), 0
        self.started = self.last_drawn = time.perf_counter()

    def advance(self, **info: float) -> None:
        self.done += 1
        now = time.perf_counter()
        if now - self.last_drawn >= 0.1 or self.done == self.total:
            self.last_drawn = now
            self._draw(now, info)

    def _draw(self, now: float, info: dict) -> None:
        filled = self.width * self.done // self.total
        rate = self.done / max(now - self.started, 1e-9)
        extra = "  ".join(f"{k}={v:.3g}" for k, v in info.items())
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(f"\r[{bar}] {self.done}/{self.total} steps  {rate:.0f} steps/s  {extra}")
        self.stream.flush()

    def close(self) -> None:
        self.stream.write("\n")
        self.stream.flush()


def terminal_progress(enabled: bool = True, stream=None):
    """A :class:`TerminalProgress` when ``stream`` (default stderr) is a terminal, else a no-op."""
    stream = stream or sys.stderr
    if enabled and getattr(stream, "isatty", lambda: False)():
        return TerminalProgress(stream)
    return NullProgress()
