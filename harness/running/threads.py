"""One thread for the numerical libraries inside a job, so that a run's results do not depend on the machine's
core count or on how many jobs share it.

A multithreaded BLAS splits its sums by thread, and floating-point addition is not associative: scipy's SLSQP
(the SQP arm) gives other last bits with OpenBLAS on two threads than on one, and the closed loop carries them
on (Table 5's SQP seed 24 of the default reading: IGD 0.0913 on two threads against 0.0830 archived, identical
on one). The harness runs jobs side by side, not threads within a job, so every job runs its libraries on one:
the ones already loaded through threadpoolctl, and those a plugin loads during the run (scipy's own OpenBLAS,
imported at SQP's first subproblem) through the variables they read when they load.
"""

from __future__ import annotations

import os
from contextlib import contextmanager

#: what OpenMP, OpenBLAS, MKL, BLIS, Accelerate and numexpr read for their thread count when they load
VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
             "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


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
