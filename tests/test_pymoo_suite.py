"""pymoo's multi-objective test problems as ``problem=pymoo problem.name=NAME``: run through the command line and
scored against their fronts, keywords checked against the class's signature, names read from pymoo's registry,
fronts made without the network, and the validation problems the same as pymoo's."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from harness.checks import ConfigError
from harness.running.help import PYMOO_PROBLEMS
from harness.running.preflight import Command, check_command
from harness.indicators.standard_problems import PROBLEMS, standard_problem, true_front
from problems import pymoo_suite
from problems.pymoo_suite import PymooSuiteProblem, reference_front


def test_wfg4_and_dtlz7_run_end_to_end_and_report_igd_against_their_fronts(cli):
    out = cli("problem=pymoo", "-m", "problem.name=wfg4,dtlz7", "problem.n_obj=3", "problem.max_evals=300",
              "problem.n_front_points=200", "optimizer=nsga2", "optimizer.pop_size=20", "seed=0", "hydra.sweep.dir=s")
    assert out.returncode == 0, out.stderr
    summary = pd.read_csv(cli.cwd / "s" / "summary.csv")
    igd = summary[summary["metric"] == "igd"]
    assert sorted(igd["problem.name"]) == ["dtlz7", "wfg4"], summary.columns
    assert (igd["n"] == 1).all() and np.isfinite(igd["mean"]).all() and (igd["mean"] > 0).all()


def test_a_misspelled_keyword_is_named_with_the_closest_and_no_folder_is_made(cli):
    out = cli("problem=pymoo", "problem.name=wfg4", "problem.n_ob=3", "optimizer=nsga2", "-m", "seed=range(3)")
    assert out.returncode == 2
    line = out.stderr.strip()
    assert line.startswith("error: problem.n_ob: unknown key 'n_ob' for problem pymoo; did you mean 'n_obj'? "
                           "valid keys: name, n_var, n_obj, n_front_points, max_evals, k, l"), out.stderr
    assert len(line.splitlines()) == 1
    assert not (cli.cwd / "results").exists()


@pytest.mark.parametrize(
    "overrides, expected",
    [
        (["problem.name=wfg44"], "problem.name: unknown pymoo problem 'wfg44'; did you mean 'wfg4'? names: bnh, "),
        (["problem.name=wfg4", "+problem.kk=4"], "problem.kk: unknown key 'kk' for problem pymoo; did you mean 'k'?"),
        (["problem.name=zdt1", "problem.n_obj=3"], "problem.n_obj: pymoo's ZDT1 has a fixed n_obj"),
        (["problem.name=dascmop1"], "problem.difficulty: required by pymoo's DASCMOP1: add it with +problem.difficulty"),
        (["problem.name=wfg4", "problem.n_obj=3", "+problem.k=5"], "problem.name: pymoo's WFG4(n_obj=3, n_var=25, k=5) "
                                                                   "refused: "),
    ],
)
def test_bad_names_and_keywords_fail_the_preflight_naming_the_key(overrides, expected):
    with pytest.raises(ConfigError) as err:
        check_command(Command(["problem=pymoo", "optimizer=nsga2", *overrides]))
    assert str(err.value).startswith(expected)


def test_the_names_are_pymoos_multi_objective_problems_and_help_lists_them():
    names = pymoo_suite.names()
    assert tuple(names) == PYMOO_PROBLEMS  # harness/running/help.py's static copy
    assert {"zdt1", "dtlz7", "wfg4", "mw1", "c1dtlz1", "dc1dtlz1", "dascmop1", "tnk", "osy", "bnh", "srn", "kursawe",
            "truss2d", "welded_beam"} <= set(names)
    assert not {"ackley", "g1", "df1", "sphere"} & set(names)  # single-objective and dynamic ones are left out
    for name in ("zdt4", "dtlz1", "wfg9", "mw4", "c2dtlz2", "truss2d"):
        assert PymooSuiteProblem(name, n_front_points=50).problem.n_obj >= 2


@pytest.mark.parametrize("name", list(PROBLEMS))
def test_the_six_validation_problems_are_pymoos_on_random_x(name):
    from pymoo.problems import get_problem

    ours = standard_problem(name)
    pymoo_name, defaults = PROBLEMS[name]
    theirs = get_problem(pymoo_name, **defaults)
    X = np.random.default_rng(7).uniform(ours.xl, ours.xu, size=(64, ours.n_var))
    F, G = ours.evaluate(X)
    pymoo_F, pymoo_G = theirs.evaluate(X, return_values_of=["F", "G"])
    np.testing.assert_array_equal(F, pymoo_F)
    np.testing.assert_array_equal(G, pymoo_G if ours.n_ieq else np.zeros((64, 0)))
    suite = PymooSuiteProblem(name, n_front_points=200, **defaults)  # the same problem through problem=pymoo
    np.testing.assert_array_equal(suite.problem.evaluate(X)[0], F)
    np.testing.assert_array_equal(suite.reference_front, true_front(name, 200, ours))


def test_fronts_pymoo_lacks_offline_are_closed_forms_grids_or_none(monkeypatch):
    import urllib.request

    def offline(*args, **kwargs):
        raise AssertionError("a front must not be downloaded")

    monkeypatch.setattr(urllib.request, "urlretrieve", offline)
    front, source = reference_front("dtlz7", {"n_obj": 3}, 400)
    assert source == "analytic" and front.shape[1] == 3
    free = front[:, :2]
    np.testing.assert_allclose(front[:, 2], 6 - np.sum(free * (1 + np.sin(3 * np.pi * free)), axis=1))
    from harness.indicators.dominance import nondominated_mask

    assert nondominated_mask(front).all()
    pymoo_4 = pymoo_suite.build("dtlz5", {"n_obj": 4}).pareto_front(n_points=100)  # pymoo's own curve
    np.testing.assert_allclose(reference_front("dtlz5", {"n_obj": 4}, 100)[0], pymoo_4)
    wfg4, source = reference_front("wfg4", {"n_obj": 3, "n_var": 24}, 300)
    problem = pymoo_suite.build("wfg4", {"n_obj": 3, "n_var": 24})
    assert source == "pymoo"
    np.testing.assert_allclose(((wfg4 / problem.S) ** 2).sum(axis=1), 1.0)  # WFG4's front: the sphere of radii S
    assert reference_front("tnk", {}, 100)[1] == "grid"
    assert reference_front("osy", {}, 100) == (None, "none")


def test_a_problem_without_front_reports_nan_indicators():
    from harness.api import Front

    problem = PymooSuiteProblem("osy", n_front_points=50)
    assert problem.reference_front is None

    class One:
        def minimize(self, mo_problem):
            X = np.array([[5.0, 1.0, 2.0, 0.0, 5.0, 10.0]])  # a feasible point of OSY
            F, G = mo_problem.evaluate(X)
            return Front(X, F, G)

    metrics = problem.run(One(), np.random.default_rng(0)).metrics
    assert metrics["n_feasible"] == 1 and np.isnan(metrics["igd"]) and np.isnan(metrics["hv"])
