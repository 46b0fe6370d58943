"""A minimal third-party benchmark problem: a static two-objective problem with its own metrics, a headline
metric whose direction is *max*, a run figure and reference values, all declared to the framework.

Use it from this folder, with no change to the harness::

    PYTHONPATH=docs/examples/my_problem python -m harness --config-dir docs/examples/my_problem/conf \\
        problem=circle optimizer=nsga2 -m 'seed=range(3)'
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness import Figures, MetricInfo, MOProblem, Reference, RunResult
from harness.checks import require


class _Circle(MOProblem):
    """Minimise the distances to two points on a circle; the Pareto front is the arc between them."""

    def __init__(self, n_var: int):
        super().__init__(n_var=n_var, n_obj=2, n_ieq=0, xl=np.full(n_var, -2.0), xu=np.full(n_var, 2.0))

    def evaluate(self, X):
        X = np.asarray(X, dtype=float)
        a = np.hypot(X[:, 0] - 1.0, X[:, 1]) + np.sum(X[:, 2:] ** 2, axis=1)
        b = np.hypot(X[:, 0], X[:, 1] - 1.0) + np.sum(X[:, 2:] ** 2, axis=1)
        return np.column_stack([a, b]), np.zeros((len(X), 0))


class CircleProblem:
    """One optimizer call on :class:`_Circle`; reports how much of the ideal front's span it covers."""

    name = "circle"
    metric_info = {
        "coverage": MetricInfo("max", headline=True, description="share of the front's f1 span covered"),
        "distance": MetricInfo("min", headline=True, description="mean distance of the front to the origin line"),
        "n_front": MetricInfo(None, "points"),
    }
    figures = Figures(run="my_problem:draw_run")
    references = {"circle-paper": Reference("my_problem", "reported.csv", description="an imagined paper")}

    def __init__(self, n_var: int = 4):
        require(n_var >= 2, "n_var", f"must be >= 2, got {n_var}")
        self.problem = _Circle(n_var)

    def run(self, optimizer, rng, progress=None) -> RunResult:
        front = optimizer.minimize(self.problem)
        f1 = front.F[:, 0]
        coverage = float((f1.max() - f1.min()) / np.sqrt(2.0))
        distance = float(np.mean(np.abs(front.F.sum(axis=1) - np.sqrt(2.0))))
        return RunResult(metrics={"coverage": coverage, "distance": distance, "n_front": float(len(front))})


def draw_run(run_dir: Path, out_dir: Path, record: dict, formats=("png",)) -> list[Path]:
    """The run figure: its two headline metrics as bars."""
    from harness.report.figures import new_figure, save

    fig = new_figure(figsize=(4, 3))
    ax = fig.subplots()
    metrics = record["metrics"]
    ax.bar(["coverage", "distance"], [metrics["coverage"], metrics["distance"]], color=["C0", "C1"])
    ax.set_title(f"{record['optimizer']}, seed {record['seed']}")
    return save(fig, out_dir, "circle", formats)
