"""Shared helpers of the tracking tests: a short episode flown by random search, with the filter's first estimate."""

from __future__ import annotations

import numpy as np

from harness.api import NullProgress
from harness.running.measure import MeasuredOptimizer
from problems.bearing_tracking.episode import BearingTrackingProblem, TrackingEpisode
from tests.bearing_only.helpers import RandomSearch


def fly(seed: int = 0, optimizer=None, **config):
    """One episode of ``BearingTrackingProblem(**config)`` seeded as the runner seeds it; returns
    ``(problem, first estimate, RunResult)``."""
    problem = BearingTrackingProblem(**config)
    noise_seed, optimizer_seed = np.random.SeedSequence(seed).spawn(2)
    measured = MeasuredOptimizer(optimizer or RandomSearch(100), np.random.default_rng(optimizer_seed))
    episode = TrackingEpisode(problem, measured, np.random.default_rng(noise_seed))
    x0 = episode.ekf.x.copy()
    return problem, x0, episode.fly(NullProgress())
