"""The plugin contract: what problems and optimizers exchange.

Third-party plugins are written against these names; keep them stable.

- :class:`MOProblem` is a vectorized multi-objective problem (the pymoo convention: minimise every
  objective, ``G <= 0`` is feasible).
- :class:`Front` is what an optimizer returns: its non-dominated set.
- An *optimizer* is any object with ``minimize(problem: MOProblem, rng: numpy.random.Generator) -> Front``.
- A *benchmark problem* (built from ``conf/problem/<name>.yaml``) has ``name`` and
  ``run(optimizer, rng, progress) -> RunResult``; ``optimizer`` there is the runner's measured wrapper
  (``optimizer.minimize(problem) -> Front``, the rng already bound), so evaluation counting, timing and
  output checking happen in one place for every plugin.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
import pandas as pd


def validated_bounds(n_var: int, xl, xu) -> tuple[np.ndarray, np.ndarray]:
    """``xl, xu`` as float arrays of ``n_var`` finite entries with ``xl <= xu``; ValueError naming the fault."""
    xl = np.asarray(xl, dtype=float).reshape(-1)
    xu = np.asarray(xu, dtype=float).reshape(-1)
    if xl.shape != (n_var,) or xu.shape != (n_var,):
        raise ValueError(f"xl and xu must have {n_var} entries, got {xl.size} and {xu.size}")
    if not (np.all(np.isfinite(xl)) and np.all(np.isfinite(xu))):
        raise ValueError("xl and xu must be finite")
    bad = np.flatnonzero(xl > xu)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"empty bounds: xl[{i}] = {xl[i]:g} > xu[{i}] = {xu[i]:g}")
    return xl, xu


class MOProblem(abc.ABC):
    """A box-bounded multi-objective problem evaluated on a whole population at once.

    Subclasses set the sizes and bounds through ``__init__`` and implement :meth:`evaluate`.
    """

    def __init__(self, n_var: int, n_obj: int, n_ieq: int, xl, xu):
        if n_var < 1 or n_obj < 1 or n_ieq < 0:
            raise ValueError(f"n_var and n_obj must be >= 1 and n_ieq >= 0, got {n_var}, {n_obj}, {n_ieq}")
        xl, xu = validated_bounds(n_var, xl, xu)
        self.n_var = int(n_var)
        self.n_obj = int(n_obj)
        self.n_ieq = int(n_ieq)
        self.xl = xl
        self.xu = xu

    @abc.abstractmethod
    def evaluate(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Objectives ``F (n, n_obj)`` and constraints ``G (n, n_ieq)`` of ``X (n, n_var)``."""


@dataclass
class Front:
    """An optimizer's answer: decision vectors, objectives and constraints of its non-dominated set."""

    X: np.ndarray
    F: np.ndarray
    G: np.ndarray

    @classmethod
    def from_evaluation(cls, problem: MOProblem, X: np.ndarray) -> "Front":
        """Evaluate ``X`` on ``problem`` and wrap the result (counts as evaluations)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        F, G = problem.evaluate(X)
        return cls(X, F, G)

    def __len__(self) -> int:
        return len(self.X)

    @property
    def violation(self) -> np.ndarray:
        """Total constraint violation per member, ``sum max(0, G)`` (0 means feasible)."""
        if self.G.shape[1] == 0:
            return np.zeros(len(self.X))
        return np.maximum(self.G, 0.0).sum(axis=1)


@dataclass
class RunResult:
    """What one benchmark run produces.

    ``metrics`` is a flat name -> number mapping (goes into ``record.json``); ``trace`` is an optional
    per-step table (written as ``trace.csv``); ``tables`` are further named tables written as
    ``<name>.csv`` beside the record (for example the fronts at chosen times).
    """

    metrics: dict[str, float]
    trace: pd.DataFrame | None = None
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)


@runtime_checkable
class Optimizer(Protocol):
    """Anything with this method is an optimizer plugin."""

    def minimize(self, problem: MOProblem, rng: np.random.Generator) -> Front: ...


class Progress(Protocol):
    """Progress reporting a long run may use; the runner passes a no-op when nobody watches."""

    def start(self, total: int) -> None: ...

    def advance(self, **info: float) -> None: ...

    def close(self) -> None: ...


class NullProgress:
    """A :class:`Progress` that shows nothing."""

    def start(self, total: int) -> None:
        pass

    def advance(self, **info: float) -> None:
        pass

    def close(self) -> None:
        pass
