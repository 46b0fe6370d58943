"""The one-time compilation of numba kernels, said in one line.

The kernel modules (``harness.indicators.dominance_kernels``, the optimizers' and the problems' ``*_kernels``) compile
their functions on first call and cache the machine code on disk (``cache=True``), so only the first run after
an install pays for it, about half a minute in all. A module calls :func:`announce` when imported: if numba has
no cache index for it yet, one line on standard error says what the wait is, on any output, once per process.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

_said = False


def cached(module_file: str) -> bool:
    """Whether numba holds compiled code of the module at ``module_file`` (its ``.nbi`` index files beside it in
    ``__pycache__``, or under ``NUMBA_CACHE_DIR``)."""
    path = Path(module_file)
    places = [path.parent / "__pycache__"]
    if os.environ.get("NUMBA_CACHE_DIR"):
        places.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    return any(next(place.rglob(f"{path.stem}.*.nbi"), None) is not None for place in places if place.is_dir())


def announce(module_file: str) -> None:
    """Say once per process, on standard error, that kernels are being compiled, when ``module_file``'s are not
    cached yet."""
    global _said
    if _said or cached(module_file):
        return
    _said = True
    print("compiling the numba kernels (once per install, about 30 s; cached on disk for later runs) ...",
          file=sys.stderr, flush=True)
