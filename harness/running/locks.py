"""One job once: a job claims its output directory before it runs, so concurrent sweeps into one folder never
run the same job twice.

The claim is the file ``.claim`` in the job's directory, holding the claimant's host, pid, sweep and start
time (JSON), under an exclusive ``flock`` that the claimant keeps while the job runs. The rule for stale
claims is the lock's: the kernel drops it when its process ends in any way (exit, crash, ``kill -9``), so a
claim whose lock can be taken again is stale, and the next claimant takes it over (and says whose it was). A
claim whose lock is held belongs to a live process: the job is left to it.

Taking the lock and checking that the file is still the one at the path (a finishing claimant unlinks it)
makes the claim atomic; the caller then looks for a finished record, so a job that another sweep finished
while this one waited is skipped, not rerun. On a filesystem that has no locks the job runs unclaimed, as
before claims existed.
"""

from __future__ import annotations

import fcntl
import json
import os
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path

CLAIM_NAME = ".claim"


class Claimed(RuntimeError):
    """The job is claimed by a live process; ``holder`` is what its claim file says (host, pid, sweep)."""

    def __init__(self, holder: dict):
        self.holder = holder
        super().__init__(f"running in another sweep ({describe(holder)})")


def describe(holder: dict) -> str:
    return f"{holder.get('host', '?')}:{holder.get('pid', '?')}"


def _read(fd: int) -> dict:
    os.lseek(fd, 0, os.SEEK_SET)
    try:
        found = json.loads(os.read(fd, 65536).decode() or "{}")
    except (ValueError, UnicodeDecodeError):
        return {}
    return found if isinstance(found, dict) else {}


@dataclass
class Claim:
    """A held claim; :meth:`release` (or the end of the process) gives it up."""

    path: Path
    fd: int
    #: the claim this one took over (its process had ended), else empty
    stale: dict = field(default_factory=dict)

    def release(self) -> None:
        if self.fd < 0:
            return
        try:
            self.path.unlink(missing_ok=True)  # unlink while locked, so that no one locks a file about to vanish
        finally:
            os.close(self.fd)
            self.fd = -1

    def __enter__(self) -> "Claim":
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def acquire(job_dir: Path, sweep: str = "") -> Claim:
    """Claim ``job_dir`` for this process; :class:`Claimed` if a live process holds it."""
    path = Path(job_dir) / CLAIM_NAME
    path.parent.mkdir(parents=True, exist_ok=True)
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read(fd)
            os.close(fd)
            raise Claimed(holder) from None
        except OSError:  # a filesystem without locks (some network mounts): the job runs unclaimed
            os.close(fd)
            return Claim(path, -1)
        try:
            same = os.fstat(fd).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            same = False
        if not same:  # its claimant finished and unlinked it between our open and our lock: try again
            os.close(fd)
            continue
        stale = _read(fd)
        mine = {"host": socket.gethostname(), "pid": os.getpid(), "sweep": sweep, "since": time.time()}
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, json.dumps(mine).encode())
        return Claim(path, fd, stale)
