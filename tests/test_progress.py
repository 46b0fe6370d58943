"""Progress through tqdm: a single run's bar, a sweep's done/total, failed, elapsed and ETA; plain lines off a
terminal."""

import io
import re

from harness.running import ledger
from harness.api import NullProgress
from harness.running.progress import SweepProgress, TerminalProgress, terminal_progress


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


def test_bar_shows_steps_rate_and_position_error():
    stream = FakeTerminal()
    progress = terminal_progress(stream=stream)
    assert isinstance(progress, TerminalProgress)
    progress.start(3)
    for err in (30.0, 20.0, 12.5):
        progress.advance(pos_err=err)
    progress.close()
    last = stream.getvalue().split("\r")[-1]
    assert "3/3" in last and "steps/s" in last and "pos_err=12.5" in last
    assert type(progress.bar).__module__.startswith("tqdm")  # the library's bar, not a hand-written one


def test_nothing_on_a_non_terminal():
    assert isinstance(terminal_progress(stream=io.StringIO()), NullProgress)
    assert isinstance(terminal_progress(enabled=False, stream=FakeTerminal()), NullProgress)


def _finish(tmp_path, sweep_id, names_statuses):
    for name, status in names_statuses:
        ledger.note(tmp_path, sweep_id, name, status, f"[{name}] {status}", "boom" if status == "failed" else None)


def test_sweep_off_a_terminal_prints_a_plain_line_per_job_with_counts_and_eta(tmp_path):
    out = io.StringIO()
    progress = SweepProgress(tmp_path, "abc", total=4, stream=io.StringIO(), out=out, interval=60)
    _finish(tmp_path, "abc", [("seed=0", "ok"), ("seed=1", "failed")])
    _finish(tmp_path, "other", [("seed=2", "ok")])  # another sweep's job in the same folder: not ours
    seen = progress.stop()
    lines = out.getvalue().splitlines()
    assert [e["job"] for e in seen] == ["seed=0", "seed=1"]
    assert re.fullmatch(r"\[seed=0\] ok  \[1/4 done, 0 failed, 00:00 elapsed, ETA 00:00\]", lines[0])
    assert lines[1].startswith("[seed=1] failed  [2/4 done, 1 failed, ") and "ETA" in lines[1]


def test_sweep_on_a_terminal_is_a_tqdm_bar_with_the_failed_count(tmp_path):
    terminal, out = FakeTerminal(), io.StringIO()
    progress = SweepProgress(tmp_path, "abc", total=3, stream=terminal, out=out, interval=60)
    _finish(tmp_path, "abc", [("seed=0", "ok"), ("seed=1", "failed"), ("seed=2", "skipped")])
    progress.stop()
    bar = terminal.getvalue().split("\r")[-1]
    assert "3/3" in bar and "failed=1" in bar and "job/s" in bar
    assert "[seed=1] failed" in out.getvalue()  # the job lines above the bar
