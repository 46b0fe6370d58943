"""A run's numbers independent of the machine it runs on: the same kernels and one thread for the numerical
libraries on every x86-64 machine (docs/archive.md, "Validity").

Two things change a closed loop's last bits from machine to machine, and the loop carries them on until a
discrete choice (a member of a front, a TCM rank) flips and the flight differs:

- **The kernels a library picks for the CPU.** numpy's float64 sin, cos and arctan2 are the C library's on
  AVX2 machines and its own AVX-512 (SVML) kernels on AVX-512 ones; OpenBLAS picks its SkylakeX kernels there
  and its Haswell kernels on AVX2 machines. Both read their choice from a variable when they load, so
  :func:`pin_kernels` sets them first thing when ``harness`` is imported: numpy without its AVX-512 targets
  (``NPY_DISABLE_CPU_FEATURES``), OpenBLAS on its Haswell kernels (``OPENBLAS_CORETYPE``). Measured: Table 5's
  SQP seed 0 rerun on an AVX-512 machine is ``close`` to the archive (made on AVX2 machines) with neither pin,
  still ``close`` with numpy's alone (gd 0.143 against 0.0993), and identical with both.
- **The thread count of a BLAS.** A multithreaded BLAS splits its sums by thread, and floating-point addition
  is not associative: scipy's SLSQP gives other last bits with OpenBLAS on two threads than on one (SQP seed
  24 of the default reading: IGD 0.0913 on two threads against 0.0830 archived, identical on one). The harness
  runs jobs side by side, not threads within a job, so every job runs its libraries on one
  (:func:`one_thread`): the ones already loaded through threadpoolctl, and those a plugin loads during the run
  (scipy's own OpenBLAS, imported at SQP's first subproblem) through the variables they read when they load.

A value the user set wins (``NPY_DISABLE_CPU_FEATURES=`` runs numpy's AVX-512 kernels), ``HARNESS_NATIVE_KERNELS=1``
pins nothing, and a process that loaded numpy before ``harness`` keeps numpy's choice: every record says which
kernels ran (:func:`kernels`, in its ``versions``), and :func:`pinned` tells a caller whether they are the pinned
ones. This module imports only the standard library until a job runs: it must run before numpy loads.
"""

from __future__ import annotations

import os
import platform
from contextlib import contextmanager
from pathlib import Path

#: the variables numpy and OpenBLAS read, when they load, for the kernels they use: AVX2's on every x86-64 CPU
PINNED_KERNELS = {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR", "OPENBLAS_CORETYPE": "Haswell"}
#: numpy's dispatch targets above AVX2, and OpenBLAS's kernels they pin
NUMPY_ABOVE_AVX2 = ("X86_V4", "AVX512")
PINNED_BLAS = "haswell"
#: what OpenMP, OpenBLAS, MKL, BLIS, Accelerate and numexpr read for their thread count when they load
VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
             "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


def _has_avx2() -> bool:
    """Whether the CPU runs the pinned kernels (AVX2 and FMA; Haswell's OpenBLAS kernels on an older x86 CPU
    would stop at an illegal instruction). Read from Linux's /proc/cpuinfo; elsewhere unknown, so no."""
    if platform.machine().lower() not in ("x86_64", "amd64"):
        return False
    try:
        flags = next(line for line in Path("/proc/cpuinfo").read_text().splitlines() if line.startswith("flags"))
    except (OSError, StopIteration):
        return False
    return {"avx2", "fma"} <= set(flags.split(":", 1)[-1].split())


def pin_kernels() -> None:
    """Set :data:`PINNED_KERNELS` for the libraries not loaded yet (and for the job processes a launcher
    starts, which inherit them), on x86-64 CPUs with AVX2, unless ``HARNESS_NATIVE_KERNELS`` is set. A
    variable the user set keeps its value."""
    if os.environ.get("HARNESS_NATIVE_KERNELS") or not _has_avx2():
        return
    for name, value in PINNED_KERNELS.items():
        os.environ.setdefault(name, value)


def kernels() -> str:
    """The kernels in force, for a record: numpy's dispatch target for float64 sine and each loaded BLAS's
    kernels (``numpy X86_V3, openblas Haswell``)."""
    import numpy as np
    from threadpoolctl import threadpool_info

    try:
        target = np.lib.introspect.opt_func_info(func_name="^sin$", signature="float64")["sin"]["dd"]["current"]
    except (AttributeError, KeyError):  # numpy before 2.0, or a build without dispatch
        target = "unknown"
    blas = sorted({f"{pool['internal_api']} {pool.get('architecture') or 'unknown'}"
                   for pool in threadpool_info() if pool["user_api"] == "blas"})
    return ", ".join([f"numpy {target}", *blas])


def pinned() -> bool:
    """Whether this process runs the pinned kernels: numpy without AVX-512 targets, every OpenBLAS on Haswell's
    (what the archive's runs were made with, so that reruns here are bit for bit)."""
    import numpy as np  # noqa: F401 - loads numpy's BLAS, whose kernels are read below

    found = kernels()
    numpy_part, *blas = found.split(", ")
    return (not any(tag in numpy_part for tag in NUMPY_ABOVE_AVX2) and numpy_part != "numpy unknown"
            and all(b.split()[-1].lower() == PINNED_BLAS for b in blas if b.startswith("openblas")))


@contextmanager
def one_thread():
    """Within: every loaded thread pool limited to one thread, and the variables set for libraries loaded now
    (those keep one thread after the block too). The variables are restored on leaving."""
    from threadpoolctl import threadpool_limits

    saved = {name: os.environ.get(name) for name in VARIABLES}
    os.environ.update({name: "1" for name in VARIABLES})
    try:
        with threadpool_limits(limits=1):
            yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
