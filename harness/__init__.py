"""harness: a plugin-based benchmark harness for multi-objective optimizers.

The plugin contract lives in :mod:`harness.api` and is re-exported here. Importing the package also
registers the configuration schema, so Hydra's compose API works after ``import harness``
(:func:`harness.config.compose` is the shortcut).
"""

from harness import schema as _schema  # noqa: F401 - registers the config schema with Hydra's ConfigStore
from harness.api import (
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
)

__version__ = "0.1.0"
__all__ = [
    "BenchmarkProblem", "ErrorCurve", "Figures", "Front", "MetricInfo", "MOProblem", "NullProgress", "Optimizer", "Progress",
    "Reference", "RunResult", "__version__",
]
