"""harness: a plugin-based benchmark harness for multi-objective optimizers.

The plugin contract lives in :mod:`harness.api` and is re-exported here.
"""

from harness.api import Front, MOProblem, NullProgress, Optimizer, Progress, RunResult

__version__ = "0.1.0"
__all__ = ["Front", "MOProblem", "NullProgress", "Optimizer", "Progress", "RunResult", "__version__"]
