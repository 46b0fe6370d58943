"""The anytime quality of a bearing-only episode's step calls: scored at the steps whose reference front the
episode computes anyway, against that same front, and changing nothing else of the run."""

from __future__ import annotations

import numpy as np
import pandas as pd

import harness
from harness.running.anytime import AnytimeRecorder
from harness.running.measure import MeasuredOptimizer
from problems.bearing_only.episode import BearingOnlyProblem

from .helpers import RandomSearch


class CountingGrid:
    """The problem's reference grid, counting the fronts it makes."""

    def __init__(self, grid):
        self.grid, self.fronts = grid, 0

    def front(self, problem):
        self.fronts += 1
        return self.grid.front(problem)

    def __getattr__(self, name):
        return getattr(self.grid, name)


def _episode(anytime: bool):
    problem = BearingOnlyProblem(duration=3.0, front_every=5)
    counting = CountingGrid(problem.reference_grid)
    problem._grid = counting
    noise_seed, optimizer_seed = np.random.SeedSequence(4).spawn(2)
    recorder = AnytimeRecorder() if anytime else None
    measured = MeasuredOptimizer(RandomSearch(300), np.random.default_rng(optimizer_seed), anytime=recorder)
    result = problem.run(measured, np.random.default_rng(noise_seed))
    return result, recorder, counting.fronts


def test_the_episode_scores_its_front_steps_with_the_fronts_it_computes_anyway():
    with_anytime, recorder, fronts = _episode(True)
    without, _, fronts_without = _episode(False)
    assert fronts == fronts_without == 6, "steps 0, 5, ..., 25: one front each, reused by the anytime scoring"
    pd.testing.assert_frame_equal(with_anytime.trace, without.trace)
    assert list(with_anytime.metrics) == list(without.metrics)
    np.testing.assert_array_equal(list(with_anytime.metrics.values()), list(without.metrics.values()))
    metrics, table = recorder.summary()
    assert metrics["anytime_calls"] == 6.0 and table["calls"].eq(6).all()
    # one batch of 300 rows of a budget of 1100: the checkpoints from 30% on hold all of them, the same curve
    np.testing.assert_array_equal(table["evals"], [110, 220, 300, 300, 300, 300, 300, 300, 300, 300])
    assert table["hv_median"].iloc[2:].nunique() == 1


def test_a_bearing_only_record_carries_its_anytime_curves(tmp_path):
    run = harness.run("mopso", problem="bearing_only", seed=1, out=tmp_path / "run", plot=False,
                      duration=4.0, front_every=10)
    assert run.status == "ok", run.error
    table = pd.read_csv(run.path / "anytime.csv")
    assert run.metrics["anytime_calls"] == 4.0 and table["calls"].eq(4).all()
    assert table["igd_plus_median"].iloc[-1] <= table["igd_plus_median"].iloc[0]
    # its own time is kept apart (the cost of a whole episode: benchmarks/anytime_cost.py, docs/anytime.md)
    assert 0 <= run.timings["anytime_cpu_s"] and 0 <= run.timings["anytime_s"] < run.timings["run_s"]
