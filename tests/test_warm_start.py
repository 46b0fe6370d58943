"""Warm starts: off is the behaviour before the switch existed (same config hash, same metrics); on, each call
of a run after the first is handed the previous call's front, only plugins that declare the capability see
it, they spend the task's budget, and the same seed gives the same run."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import harness
from harness import Front
from harness.api import MOProblem
from harness.results.arms import group_records
from harness.config import compose
from harness.running.measure import MeasuredOptimizer, PluginError, carried_front
from harness.results.records import OMITTED_AT_DEFAULT, config_hash
from harness.running.runner import job_config
from harness.config.schema import HarnessConfig
from harness.indicators.standard_problems import standard_problem
from harness.testing import CHECK_NAMES, check_warm_start
from optimizers.mopso import MOPSO
from optimizers.ncmogwo import NCMOGWO
from optimizers.warm_start import WARM_SHARE, initial_population, warm_seeds

FAKES = Path(__file__).resolve().parent / "fake_plugins"
# computed on the main branch before warm starts existed (harness.run with these arguments)
MAIN_DEFAULT_HASH = "35b88a0db6fb538c"
MAIN_DF2_HASH = "bdd25f9336ba622d"
MAIN_BEARING = {  # ncmogwo, seed 1, problem.duration=3.0
    "config_hash": "582379f3fe509cbe",
    "metrics": {"n_evals": 33000.0, "pos_rmse": 42.116079199095424, "bias_rmse_deg": 0.639554845689317,
                "gd": 0.014376883354834568, "igd": 0.3531356552535144, "hv": 0.8782753717311216,
                "chatter_omega_deg": 0.9154967401063794},
}
MAIN_DF2 = {  # mopso, seed 2, problem=dynamic problem.name=df2
    "config_hash": "e03f96e642ac5190",
    "metrics": {"n_evals": 31000.0, "migd": 0.056716876138162474, "mhv": 0.7774550349322831,
                "igd_last": 0.013504131601362655},
}


def _pinned(run, pin):
    assert run.status == "ok", run.error
    assert run.record["config_hash"] == pin["config_hash"]
    assert {name: run.metrics[name] for name in pin["metrics"]} == pin["metrics"]


# ------------------------------------------------------------------------------------------------ off
def test_a_default_jobs_config_hash_is_mains_with_the_switch_off_or_unset():
    for extra in ([], ["warm_start=false"]):
        assert config_hash(job_config(compose(extra))) == MAIN_DEFAULT_HASH
        assert config_hash(job_config(compose(["problem=dynamic", "problem.name=df2", *extra]))) == MAIN_DF2_HASH
    assert "warm_start" not in job_config(compose(["warm_start=false"]))
    assert job_config(compose(["warm_start=true"]))["warm_start"] is True
    assert config_hash(job_config(compose(["warm_start=true"]))) != MAIN_DEFAULT_HASH


def test_the_omitted_default_is_the_schemas():
    assert OMITTED_AT_DEFAULT["warm_start"] == HarnessConfig().warm_start is False


@pytest.mark.parametrize("extra", [[], ["warm_start=false"]])
def test_off_gives_mains_records_bit_for_bit(tmp_path, extra):
    _pinned(harness.run("ncmogwo", seed=1, out=tmp_path / "bo", overrides=extra, **{"problem.duration": 3.0}),
            MAIN_BEARING)
    _pinned(harness.run("mopso", problem="dynamic", seed=2, out=tmp_path / "df",
                        overrides=["problem.name=df2", *extra]), MAIN_DF2)


# ------------------------------------------------------------------------------------------------ on
def test_on_the_df_loop_is_seeded_reproducible_and_in_budget(tmp_path):
    overrides = ["problem.name=df2", "problem.changes=8"]
    cold = harness.run("ncmogwo", problem="dynamic", seed=0, out=tmp_path / "c", overrides=overrides)
    warm = [harness.run("ncmogwo", problem="dynamic", seed=0, out=tmp_path / f"w{i}",
                        overrides=[*overrides, "warm_start=true"]) for i in range(2)]
    assert warm[0].status == "ok" and warm[0].record["config"]["warm_start"] is True
    assert warm[0].metrics == warm[1].metrics  # same seed and config, same run
    assert warm[0].metrics["evals_per_call"] == cold.metrics["evals_per_call"] == 1000
    assert warm[0].metrics["migd"] != cold.metrics["migd"]
    first_cold, first_warm = cold.trace["igd"].iloc[0], warm[0].trace["igd"].iloc[0]
    assert first_warm == first_cold  # the first call has nothing to carry: it is the cold call


@pytest.mark.parametrize("optimizer", ["ncmogwo", "mopso", "moaoa", "sqp", "nsga2"])
def test_on_the_bearing_only_loop_every_bundled_arm_runs_in_budget(tmp_path, optimizer):
    run = harness.run(optimizer, seed=0, out=tmp_path / "w", overrides=["problem.duration=0.5", "warm_start=true"])
    assert run.status == "ok", run.error
    assert run.metrics["evals_per_call"] == 1100 and run.metrics["n_optimizer_calls"] == 5


@pytest.mark.parametrize("multirun", [(), ("-m", "seed=0,1")])
def test_asking_an_optimizer_without_the_capability_is_one_line_before_anything_is_written(cli, multirun):
    out = cli("--config-dir", str(FAKES / "conf"), "problem=zdt1", "optimizer=slow", "warm_start=true", *multirun,
              env={"PYTHONPATH": str(FAKES)})
    assert out.returncode == 2
    assert out.stderr == ("error: warm_start: optimizer 'slow' does not support warm starts (it declares no "
                          "supports_warm_start = True); run it with warm_start=false\n"), out.stderr
    assert not (cli.cwd / "results").exists() and not (cli.cwd / "multirun").exists()


def test_a_value_that_is_not_a_bool_is_refused(cli):
    out = cli("warm_start=sometimes", "problem.duration=1")
    assert out.returncode == 2 and out.stderr.startswith("error: ") and "warm_start" in out.stderr, out.stderr
    assert len(out.stderr.splitlines()) == 1


# ------------------------------------------------------------------------------------------------ boundary
class Box(MOProblem):
    def __init__(self, xl, xu):
        super().__init__(2, 2, 0, xl, xu, max_evals=10)

    def evaluate(self, X):
        X = np.atleast_2d(X)
        return X.copy(), np.zeros((len(X), 0))


class Recorder:
    """Returns one fixed point per call and records what each call was handed."""

    supports_warm_start = True

    def __init__(self):
        self.handed = []

    def minimize(self, problem, rng, **keywords):
        self.handed.append(keywords.get("warm_start", "absent"))
        X = np.array([[problem.xu[0], problem.xl[1] + 0.25]])
        return Front.from_evaluation(problem, X)


class Plain:
    """A plugin of the original contract: it takes no keyword."""

    def minimize(self, problem, rng):
        return Front.from_evaluation(problem, problem.xl[None, :])


def test_the_boundary_hands_the_previous_front_clipped_into_the_moved_box():
    plugin = Recorder()
    measured = MeasuredOptimizer(plugin, np.random.default_rng(0), warm_start=True)
    measured.minimize(Box([0, 0], [2, 2]))
    measured.minimize(Box([0, 0], [1, 1]))
    assert plugin.handed[0] == "absent"  # nothing to carry yet
    seeds = plugin.handed[1]
    np.testing.assert_array_equal(seeds.X, [[1.0, 0.25]])  # 2 clipped into the new box
    np.testing.assert_array_equal(seeds.F, [[2.0, 0.25]])  # the previous problem's values
    assert carried_front(None, Box([0, 0], [1, 1])) is None
    assert carried_front(Front(np.zeros((1, 3)), np.zeros((1, 2)), np.zeros((1, 0))), Box([0, 0], [1, 1])) is None


def test_off_hands_nothing_and_a_plain_plugin_cannot_be_warmed():
    plugin = Recorder()
    measured = MeasuredOptimizer(plugin, np.random.default_rng(0))
    for _ in range(3):
        measured.minimize(Box([0, 0], [1, 1]))
    assert plugin.handed == ["absent"] * 3
    plain = MeasuredOptimizer(Plain(), np.random.default_rng(0))
    plain.minimize(Box([0, 0], [1, 1]))
    plain.minimize(Box([0, 0], [1, 1]))
    with pytest.raises(PluginError, match="does not support warm starts"):
        MeasuredOptimizer(Plain(), np.random.default_rng(0), warm_start=True)


# ------------------------------------------------------------------------------------------------ seeding
def test_the_cold_draw_is_unchanged_and_seeds_take_at_most_their_share():
    xl, xu = np.array([-1.0, 0.0, 2.0]), np.array([1.0, 5.0, 3.0])
    cold = initial_population(np.random.default_rng(4), 40, xl, xu)
    np.testing.assert_array_equal(cold, xl + np.random.default_rng(4).random((40, 3)) * (xu - xl))
    X = xl - 0.1 * (xu - xl) + np.random.default_rng(5).random((60, 3)) * 1.2 * (xu - xl)  # partly outside
    X[1] = X[0]  # a duplicate is seeded once
    F = np.c_[np.arange(60.0), -np.arange(60.0)]
    warm = initial_population(np.random.default_rng(4), 40, xl, xu, Front(X, F, np.zeros((60, 0))))
    n_seeds = int(WARM_SHARE * 40)
    np.testing.assert_array_equal(warm[n_seeds:], cold[n_seeds:])  # the uniform rest, as drawn cold
    assert np.all((warm >= xl) & (warm <= xu))
    assert len(np.unique(warm[:n_seeds], axis=0)) == n_seeds
    seeds = warm_seeds(Front(X, F, np.zeros((60, 0))), 40)
    assert len(seeds) == n_seeds
    np.testing.assert_array_equal(seeds[[0, -1]], X[[0, 59]])  # the seeds span the front (both ends)
    assert len(np.unique(seeds, axis=0)) == n_seeds
    assert len(warm_seeds(Front(X[:3], F[:3], np.zeros((3, 0))), 40)) == 2  # fewer members: each distinct one


def test_a_seeded_optimizer_starts_from_the_front():
    problem = standard_problem("zdt1", n_var=10, max_evals=1100)
    good = NCMOGWO().minimize(problem, np.random.default_rng(1))
    cold = NCMOGWO().minimize(problem, np.random.default_rng(0))
    warm = NCMOGWO().minimize(problem, np.random.default_rng(0), warm_start=good)
    assert not np.array_equal(warm.X, cold.X)
    assert np.median(warm.F[:, 1]) < np.median(cold.F[:, 1])  # a converged start converges further


# ------------------------------------------------------------------------------------------------ conformance
class IgnoresSeeds:
    """Declares the capability and ignores the front."""

    supports_warm_start = True

    def minimize(self, problem, rng, warm_start=None):
        return MOPSO().minimize(problem, rng)


class SeedsOnTop:
    """Evaluates the seeds on top of a full budget."""

    supports_warm_start = True

    def minimize(self, problem, rng, warm_start=None):
        if warm_start is not None:
            problem.evaluate(warm_start.X)
        return MOPSO().minimize(problem, rng, warm_start=warm_start)


def test_the_conformance_check_catches_a_capability_that_is_not_used_or_overspends():
    assert "warm_start" in CHECK_NAMES
    assert check_warm_start(Plain()) == {}  # no capability: nothing to check
    assert check_warm_start(MOPSO())["warm_evals"] == 1100
    with pytest.raises(AssertionError, match=r"\[warm_start\].*not used"):
        check_warm_start(IgnoresSeeds())
    with pytest.raises(AssertionError, match=r"\[warm_start\].*budget"):
        check_warm_start(SeedsOnTop())


# ------------------------------------------------------------------------------------------------ arms
def test_records_without_the_key_read_as_off_and_split_from_warm_ones():
    base = {"status": "ok", "problem": "p", "optimizer": "o", "metrics": {}}
    records = [{**base, "seed": 0, "config": {"seed": 0}}, {**base, "seed": 0, "config": {"seed": 0, "warm_start": True}}]
    arms = group_records(records)
    assert [arm.label for arm in arms] == ["warm_start=False", "warm_start=True"]
