"""The dynamic DF problems (problems/dynamic.py): the report's objectives, the time formulas (official, pymoo's,
the harness's call clock), the true fronts, a sweep end to end and a bad value named in one line."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from harness.checks import ConfigError
from problems.dynamic import (
    N_OBJ, DynamicProblem, bounds, objectives, official_time, pymoo_time, time_of_call, true_front,
)

PI = math.pi


# --- the report's formulas, written out point by point (x[0] is the report's x_1), not from the module or pymoo
def report_df1(x, t):
    G, H = abs(math.sin(0.5 * PI * t)), 0.75 * math.sin(0.5 * PI * t) + 1.25
    g = 1 + sum((xi - G) ** 2 for xi in x[1:])
    return [x[0], g * (1 - (x[0] / g) ** H)]


def report_df2(x, t):
    n, G = len(x), abs(math.sin(0.5 * PI * t))
    r = 1 + math.floor((n - 1) * G)  # 1-based
    g = 1 + sum((x[i - 1] - G) ** 2 for i in range(1, n + 1) if i != r)
    return [x[r - 1], g * (1 - (x[r - 1] / g) ** 0.5)]


def report_df4(x, t):
    a, b = math.sin(0.5 * PI * t), 1 + abs(math.cos(0.5 * PI * t))
    c, H = max(abs(a), a + b), 1.5 + a
    g = 1 + sum((x[i - 1] - a * (x[0] / c) ** 2 / i) ** 2 for i in range(2, len(x) + 1))
    return [g * abs(x[0] - a) ** H, g * abs(x[0] - a - b) ** H]


def report_df7(x, t):
    a = 5 * math.cos(0.5 * PI * t)
    g = 1 + sum((xi - 1 / (1 + math.exp(a * (x[0] - 2.5)))) ** 2 for xi in x[1:])
    return [g * (1 + t) / x[0], g * x[0] / (1 + t)]


def report_df10(x, t):  # the report's sin(2 pi (x1 + x2)); pymoo and the MATLAB code have 4 pi
    G, H = math.sin(0.5 * PI * t), 2.25 + 2 * math.cos(0.5 * PI * t)
    g = 1 + sum((xi - math.sin(2 * PI * (x[0] + x[1])) / (1 + abs(G))) ** 2 for xi in x[2:])
    c1, s1, c2, s2 = math.cos(0.5 * PI * x[0]), math.sin(0.5 * PI * x[0]), math.cos(0.5 * PI * x[1]), math.sin(0.5 * PI * x[1])
    return [g * s1**H, g * (s2 * c1) ** H, g * (c2 * c1) ** H]


def report_df12(x, t):  # k = floor(10 sin(pi t)), r = 1 - mod(k, 2)
    k = math.floor(10 * math.sin(PI * t))
    r = 1 - k % 2
    steps = abs(math.prod(math.sin(math.floor(k * (2 * xj - r)) * PI / 2) for xj in x[:2]))
    g = 1 + sum((xi - math.sin(t * x[0])) ** 2 for xi in x[2:]) + steps
    c1, s1, c2, s2 = math.cos(0.5 * PI * x[0]), math.sin(0.5 * PI * x[0]), math.cos(0.5 * PI * x[1]), math.sin(0.5 * PI * x[1])
    return [g * c2 * c1, g * s2 * c1, g * s1]


def report_df13(x, t):
    G = math.sin(0.5 * PI * t)
    p = math.floor(6 * G)
    g = 1 + sum((xi - G) ** 2 for xi in x[2:])
    f3 = sum(math.sin(0.5 * PI * xj) ** 2 + math.sin(0.5 * PI * xj) * math.cos(p * PI * xj) ** 2 for xj in x[:2])
    return [g * math.cos(0.5 * PI * x[0]) ** 2, g * math.cos(0.5 * PI * x[1]) ** 2, g * f3]


REPORT = {"df1": report_df1, "df2": report_df2, "df4": report_df4, "df7": report_df7, "df10": report_df10,
          "df12": report_df12, "df13": report_df13}


@pytest.mark.parametrize("name", sorted(REPORT))
@pytest.mark.parametrize("t", [0.0, 0.3, 1.0, 1.7, 2.5])
def test_objectives_are_the_reports(name, t):
    xl, xu = bounds(name, 10)
    X = xl + np.random.default_rng(7).random((4, 10)) * (xu - xl)
    expected = np.array([REPORT[name](list(x), t) for x in X])
    np.testing.assert_allclose(objectives(name, X, t), expected, rtol=1e-12, atol=1e-12)


def test_a_few_values_by_hand():
    # DF1 at t = 0: G = 0, H = 1.25, g = 1 + 9 * 0.5^2 = 3.25
    assert objectives("df1", np.full((1, 10), 0.5), 0.0)[0].tolist() == pytest.approx([0.5, 3.25 * (1 - (0.5 / 3.25) ** 1.25)])
    # DF2 at t = 1: G = 1, r = 10 (the last variable), g = 1 + 9 * (0.5 - 1)^2 = 3.25
    assert objectives("df2", np.full((1, 10), 0.5), 1.0)[0].tolist() == pytest.approx([0.5, 3.25 * (1 - (0.5 / 3.25) ** 0.5)])
    # DF7 at t = 0.5 on its optimal set (g = 1): f = ((1 + t) / x1, x1 / (1 + t))
    x = np.r_[2.0, np.full(9, 1 / (1 + math.exp(5 * math.cos(0.25 * PI) * (2.0 - 2.5))))]
    assert objectives("df7", x[None], 0.5)[0].tolist() == pytest.approx([0.75, 2.0 / 1.5])


def test_pymoo_agrees_except_df10_and_df12():
    """pymoo's DF classes give the same objectives and boxes, except DF10 (4 pi where the report has 2 pi) and
    DF12 (k and r unfloored, and the step term a product over the whole population)."""
    import pymoo.problems.dynamic.df as df

    rng = np.random.default_rng(1)
    for name in N_OBJ:
        for t in (0.0, 0.3, 1.7):
            theirs = getattr(df, name.upper())(n_var=10, time=t)
            xl, xu = bounds(name, 10)
            assert np.array_equal(theirs.xl, xl) and np.array_equal(theirs.xu, xu), name
            X = xl + rng.random((20, 10)) * (xu - xl)
            same = np.allclose(objectives(name, X, t), theirs.evaluate(X), rtol=1e-12, atol=1e-12)
            assert same == (name not in ("df10", "df12") or (name == "df12" and t == 0.0)), (name, t)


def test_time_formulas():
    # the official code: T0 = 50 generations at t = 0, then a change every taut generations, from generation 51
    assert [official_time(tau, 10, 10) for tau in (1, 50, 51, 60, 61, 71)] == pytest.approx([0, 0, 0.1, 0.1, 0.2, 0.3])
    # pymoo's t = 1/nt floor(tau / taut) has no T0: the official formula with T0 = taut - 1
    for tau in range(1, 200):
        assert pymoo_time(tau, 10, 10) == pytest.approx(official_time(tau, 10, 10, t0=9))
        assert pymoo_time(tau, 5, 4) == pytest.approx(official_time(tau, 5, 4, t0=4))
    # ... and it is pymoo's own
    from pymoo.problems.dynamic.df import DF1

    problem = DF1(nt=10, taut=10)
    for tau in (1, 9, 10, 25):
        problem.tau = tau
        assert problem.time == pytest.approx(pymoo_time(tau, 10, 10))
    # the harness's clock counts calls: one call per environment, the first change after t0_calls calls
    assert [time_of_call(c, 10) for c in (1, 2, 3, 31)] == pytest.approx([0, 0.1, 0.2, 3.0])
    assert [time_of_call(c, 10, t0_calls=3) for c in (1, 2, 3, 4)] == pytest.approx([0, 0, 0, 0.1])
    # pymoo's formula on the same clock (taut = 1 call, tau from 1) would skip t = 0
    assert pymoo_time(1, 1, 10) == pytest.approx(0.1)
    assert DynamicProblem("df2", changes=3).times() == pytest.approx([0, 0.1, 0.2, 0.3])


@pytest.mark.parametrize("name", list(N_OBJ))
def test_true_front_is_not_dominated_by_random_points(name):
    for t in (0.3, 1.7):
        front = true_front(name, t, 10, 400)
        xl, xu = bounds(name, 10)
        F = objectives(name, xl + np.random.default_rng(3).random((3000, 10)) * (xu - xl), t)
        # no random point dominates a front point by more than the sampling's resolution
        dominated = np.all(F[:, None, :] < front[None, :, :] - 1e-3, axis=2).any(axis=0)
        assert not dominated.any(), (name, t, int(dominated.sum()))
        assert len(front) >= 10 and np.isfinite(front).all()


def test_bad_values_name_the_key():
    with pytest.raises(ConfigError, match="^name: unknown DF problem 'df15'"):
        DynamicProblem("df15")
    with pytest.raises(ConfigError, match="^n_var: df10 needs at least 3 variables, got 2"):
        DynamicProblem("df10", n_var=2)


@pytest.mark.slow  # a sweep with its figures, 28 s: the done-when sweep of docs/dynamic.md
def test_sweep_end_to_end(cli):
    """df2, 3 environments, 2 seeds, two optimizers: MIGD with marks in summary.csv, a trace per environment,
    the run and sweep figures; a bad value is one line naming the key."""
    out = cli("problem=dynamic", "problem.name=df2", "problem.changes=2", "problem.max_evals=200",
              "problem.n_front_points=200", "-m", "optimizer=ncmogwo,nsga2", "seed=range(2)",
              "optimizer.pop_size=20", "hydra.sweep.dir=s")
    assert out.returncode == 0, out.stderr
    assert "migd=" in out.stdout and "mhv=" in out.stdout
    summary = pd.read_csv(cli.cwd / "s" / "summary.csv")
    migd = summary[summary["metric"] == "migd"].set_index("optimizer")
    assert migd["n"].tolist() == [2, 2] and {"mark", "mark_test", "control"} <= set(summary.columns)
    assert migd.loc["nsga2", "mark"] in ("+", "-", "=") and migd.loc["nsga2", "control"] == "ncmogwo"
    run = next((cli.cwd / "s").glob("*optimizer=nsga2*seed=0"))
    record = json.loads((run / "record.json").read_text())
    assert record["metrics"]["evals_per_call"] == 200 and record["metrics"]["n_optimizer_calls"] == 3
    assert record["declarations"]["metrics"]["migd"]["direction"] == "min"
    trace = pd.read_csv(run / "trace.csv")
    assert trace["t"].tolist() == pytest.approx([0, 0.1, 0.2])
    assert record["metrics"]["migd"] == pytest.approx(trace["igd"].mean())
    assert set(pd.read_csv(run / "fronts.csv")["kind"]) == {"true", "obtained"}

    from harness.report.draw import plot_run, plot_sweep

    assert {p.name for p in plot_run(run)} == {"dynamic_run.png"}
    assert "dynamic_sweep.png" in {p.name for p in plot_sweep(cli.cwd / "s")}

    bad = cli("problem=dynamic", "problem.n_t=0", "optimizer=nsga2")
    assert bad.returncode != 0
    (line,) = [line for line in bad.stderr.splitlines() if "n_t" in line]
    assert "problem.n_t: must be >= 1, got 0" in line
