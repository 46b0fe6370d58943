"""Progress: a bar on a terminal, nothing elsewhere."""

import io

from harness.api import NullProgress
from harness.progress import TerminalProgress, terminal_progress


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
    assert "3/3 steps" in last and "steps/s" in last and "pos_err=12.5" in last


def test_nothing_on_a_non_terminal():
    assert isinstance(terminal_progress(stream=io.StringIO()), NullProgress)
    assert isinstance(terminal_progress(enabled=False, stream=FakeTerminal()), NullProgress)
