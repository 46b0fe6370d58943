"""The tracking loop end to end: a seeded episode's errors and the filter's consistency, determinism, the command
line (a run and a sweep with its tables and figure), and a bad value named in one line."""

from __future__ import annotations

import json
import re

import numpy as np
import pandas as pd
import pytest

from harness.checks import ConfigError
from problems.bearing_tracking.episode import BearingTrackingProblem
from problems.bearing_tracking.metrics import METRIC_INFO

from .helpers import fly


def test_seeded_episodes_track_and_the_filter_is_consistent():
    """Six 40 s episodes flown by random search: the estimate converges to the moving target, the time-averaged NEES
    of [x, y, v_x, v_y] is near its 4 degrees of freedom (a loose band: errors are correlated in time), and the Monte
    Carlo RMSE at the end is of the order of the bound."""
    results = [fly(seed=s, duration=40.0)[2] for s in range(6)]
    nees = np.array([r.metrics["nees_mean"] for r in results])
    assert 2.0 < nees.mean() < 6.0, nees
    final = np.array([r.trace["pos_err"].iloc[-1] for r in results])
    first = np.array([r.trace["pos_err"].iloc[0] for r in results])
    bound = np.array([r.trace["pcrb_pos"].iloc[-1] for r in results])
    assert np.sqrt(np.mean(final**2)) < 0.25 * np.sqrt(np.mean(first**2))
    assert 0.5 < np.sqrt(np.mean(final**2)) / np.sqrt(np.mean(bound**2)) < 3.0
    for r in results:
        assert set(r.metrics) == set(METRIC_INFO)
        assert all(np.isfinite(v) for v in r.metrics.values()), r.metrics
        trace = r.trace
        # the target moved as drawn: constant velocity plus the white-noise acceleration (4 sigma: q T^3 / 3)
        spread = 4.0 * np.sqrt(0.01 * 39.9**3 / 3.0)
        assert trace["x_t"].iloc[-1] - trace["x_t"].iloc[0] == pytest.approx(3.0 * 39.9, abs=spread)


def test_same_seed_same_trace_other_seed_other_target():
    a = fly(seed=4, duration=5.0)[2]
    b = fly(seed=4, duration=5.0)[2]
    c = fly(seed=5, duration=5.0)[2]
    pd.testing.assert_frame_equal(a.trace, b.trace)
    assert a.metrics == b.metrics
    assert not np.array_equal(a.trace["x_t"], c.trace["x_t"])


def test_fixed_first_estimate_and_planner_targets():
    _, x0, result = fly(seed=0, duration=3.0, x0="fixed", estimate_vx0=1.5, bias0=2.0)
    np.testing.assert_allclose(x0, [470.0, 470.0, 1.5, 0.0, np.deg2rad(2.0)])
    for planner_target in ("estimate", "truth"):
        assert np.isfinite(fly(seed=0, duration=3.0, planner_target=planner_target)[2].metrics["pos_rmse"])


@pytest.mark.parametrize(
    "key, value, message",
    [("accel_psd", -1.0, "must be >= 0 m^2/s^3"), ("p0_vel_std", 0.0, "must be > 0 m/s"),
     ("planner_target", "oracle", "must be one of measured, estimate, truth"), ("dt", -1.0, "must be > 0 s")],
)
def test_bad_values_name_the_key(key, value, message):
    with pytest.raises(ConfigError, match="^" + re.escape(f"{key}: {message}")):
        BearingTrackingProblem(**{key: value})


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_command_line_flies_tracks_and_sweeps(cli):
    """The default run (NCMOGWOA, seed 0, 100 s) through ``python -m harness problem=bearing_tracking``: it tracks and
    draws its figure; a two-seed sweep of two optimizers writes its tables; a bad value is one line."""
    run = cli("problem=bearing_tracking", "hydra.run.dir=run")
    assert run.returncode == 0, run.stderr
    record = json.loads((cli.cwd / "run" / "record.json").read_text())
    metrics = record["metrics"]
    assert record["status"] == "ok" and metrics["evals_per_call"] == 1100 and metrics["n_steps"] == 1000
    assert metrics["final_pos_err"] < 10.0 and metrics["vel_rmse"] < 5.0 and metrics["infeasible_steps"] == 0
    assert all(np.isfinite(v) for v in metrics.values())
    assert record["declarations"]["version"] == "1" and record["declarations"]["references"] == {}
    assert record["declarations"]["metrics"]["vel_rmse"]["headline"]
    assert record["declarations"]["error_curves"]["pos_err"]["bound_holds"]
    assert (cli.cwd / "run" / "tracking.png").stat().st_size > 10_000
    assert "pos_rmse=" in run.stdout and "vel_rmse=" in run.stdout

    sweep = cli("problem=bearing_tracking", "problem.duration=5", "-m", "optimizer=ncmogwo,mopso", "seed=range(2)",
                "hydra.sweep.dir=s")
    assert sweep.returncode == 0, sweep.stderr
    summary = pd.read_csv(cli.cwd / "s" / "summary.csv")
    vel = summary[summary["metric"] == "vel_rmse"].set_index("optimizer")
    assert vel["n"].tolist() == [2, 2] and set(vel.index) == {"ncmogwo", "mopso"}
    assert vel["control"].nunique() == 1 and vel["control"].iloc[0] in vel.index
    job = next((cli.cwd / "s").glob("*optimizer=mopso*seed=1"))
    trace = pd.read_csv(job / "trace.csv")
    assert len(trace) == 50 and {"x_t", "vx_hat", "pcrb_pos", "nees"} <= set(trace.columns)

    from harness.report.draw import plot_run

    assert {p.name for p in plot_run(job)} == {"tracking.png"}

    bad = cli("problem=bearing_tracking", "problem.accel_psd=-1")
    assert bad.returncode != 0
    (line,) = [line for line in bad.stderr.splitlines() if "accel_psd" in line]
    assert "problem.accel_psd: must be >= 0 m^2/s^3, got -1" in line
