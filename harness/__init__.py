"""harness: a plugin-based benchmark harness for multi-objective optimizers.

The plugin contract lives in :mod:`harness.api` and is re-exported here; :func:`run` and :func:`sweep` are the
Python entry points beside the command line (:mod:`harness.running.python_api`). Importing the package also
registers the configuration schema, so Hydra's compose API works after ``import harness``
(:func:`harness.config.compose` is the shortcut), and, before anything loads numpy, pins the kernels numpy and
OpenBLAS pick for the CPU, so that a run gives the same bits on every x86-64 machine (:mod:`harness.running.numerics`).
"""

from harness.running.numerics import pin_kernels as _pin_kernels

_pin_kernels()  # before numpy loads: the same kernels on every x86-64 machine (harness.running.numerics)

from harness.config import schema as _schema  # noqa: F401 - registers the config schema with Hydra's ConfigStore
from harness.api import (
    ArchiveColumn,
    BenchmarkProblem,
    ErrorCurve,
    Figures,
    Front,
    MetricInfo,
    MOProblem,
    NullProgress,
    Optimizer,
    Progress,
    Reference,
    RunResult,
    WarmStartOptimizer,
)

__version__ = "0.1.0"
__all__ = [
    "ArchiveColumn", "BenchmarkProblem", "ErrorCurve", "Figures", "Front", "MetricInfo", "MOProblem", "NullProgress", "Optimizer", "Progress",
    "Reference", "RunResult", "WarmStartOptimizer", "__version__", "run", "sweep",
]


def __getattr__(name: str):
    """``harness.run`` and ``harness.sweep`` (:mod:`harness.running.python_api`), imported when first used, so that
    ``import harness`` stays as light as the plugin contract."""
    if name in ("run", "sweep"):
        from harness.running import python_api

        return getattr(python_api, name)
    raise AttributeError(f"module 'harness' has no attribute {name!r}")
