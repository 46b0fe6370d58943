"""The anytime quality of optimizer calls (harness/indicators/anytime.py, harness/running/anytime.py, harness/report/anytime.py): the scores at each checkpoint against the
indicators computed directly, the boundary's recording, and the records and archive of runs that carry it."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

import harness
from harness.indicators import anytime
from harness.running.anytime import AnytimeRecorder
from harness.api import Front, MOProblem
from harness.running.measure import MeasuredOptimizer
from harness.indicators.metrics import front_quality, igd_plus, normalise


def _feasible_nondominated(F, G):
    import moocore

    keep = (np.maximum(G, 0).sum(axis=1) <= 0) if G.shape[1] else np.ones(len(F), bool)
    return moocore.filter_dominated(F[keep]) if keep.any() else F[:0]


def test_each_checkpoint_scores_the_feasible_nondominated_set_of_the_rows_so_far():
    rng = np.random.default_rng(3)
    reference = np.column_stack([np.linspace(0, 2, 50), 3 * (1 - np.sqrt(np.linspace(0, 1, 50)))])
    F = rng.uniform([0, 0], [2.5, 3.5], size=(200, 2))
    G = rng.normal(-0.5, 1.0, size=(200, 1))
    counts = anytime.checkpoints(200, 200)
    curves = anytime.call_curves(F, G, reference, counts)
    ideal, nadir = reference.min(axis=0), reference.max(axis=0)
    for (hv, igdp, feasible), count in zip(curves, counts):
        kept = _feasible_nondominated(F[:count], G[:count])
        assert feasible == 1.0
        expected = front_quality(kept, reference)
        assert hv == pytest.approx(expected["hv_ratio"], rel=1e-12)
        assert igdp == pytest.approx(igd_plus(normalise(kept, ideal, nadir), normalise(reference, ideal, nadir)))
    # more rows never make the set worse
    assert np.all(np.diff(curves[:, 0]) >= -1e-12) and np.all(np.diff(curves[:, 1]) <= 1e-12)


def test_a_checkpoint_without_a_feasible_point_scores_as_the_reference_point():
    reference = np.array([[0.0, 1.0], [1.0, 0.0]])
    F = np.array([[0.5, 0.5], [0.2, 0.2]])
    G = np.array([[1.0], [-1.0]])  # the first row infeasible
    curves = anytime.call_curves(F, G, reference, np.array([1, 2]))
    worst = igd_plus(np.array([[1.1, 1.1]]), reference)
    np.testing.assert_allclose(curves[0], [0.0, worst, 0.0])
    assert curves[1, 2] == 1.0 and curves[1, 1] < worst and curves[1, 0] > 0


def test_checkpoints_are_fractions_of_the_budget_or_of_the_evaluations_made():
    np.testing.assert_array_equal(anytime.checkpoints(1100, 1100)[[0, 4, 9]], [110, 550, 1100])
    np.testing.assert_array_equal(anytime.checkpoints(37, None)[[0, 9]], [4, 37])
    assert anytime.checkpoints(3, None).min() == 1


class _Line(MOProblem):
    """f = (x, 1 - x) on [0, 1]: every point is on the front; a reference declared or not."""

    def __init__(self, front=True, max_evals=None):
        super().__init__(1, 2, 0, [0.0], [1.0], max_evals)
        self.front = np.column_stack([np.linspace(0, 1, 11), 1 - np.linspace(0, 1, 11)]) if front else None

    def evaluate(self, X):
        return np.column_stack([X[:, 0], 1 - X[:, 0]]), np.zeros((len(X), 0))

    def reference_front(self):
        return self.front


class _Batches:
    """Evaluates ``batches`` batches of ``size`` uniform points and returns the last one."""

    def __init__(self, batches=4, size=5):
        self.batches, self.size = batches, size

    def minimize(self, problem, rng):
        for _ in range(self.batches):
            X = rng.uniform(0, 1, size=(self.size, 1))
            F, G = problem.evaluate(X)
        assert problem.reference_front() is None, "the plugin's view declares no reference"
        return Front(X, F, G)


def test_the_boundary_scores_only_calls_with_a_reference_and_after_the_next_call_begins():
    recorder = AnytimeRecorder()
    measured = MeasuredOptimizer(_Batches(), np.random.default_rng(0), "batches", anytime=recorder)
    measured.minimize(_Line(front=True, max_evals=20))
    assert recorder.curves == [], "a call is scored when the next begins (its front used by the problem first)"
    measured.minimize(_Line(front=False))
    measured.minimize(_Line(front=True))
    metrics, table = recorder.summary()
    assert metrics["anytime_calls"] == 2.0
    assert list(table.columns) == list(anytime.TABLE_COLUMNS) and len(table) == len(anytime.FRACTIONS)
    np.testing.assert_array_equal(table["evals"], [2, 4, 6, 8, 10, 12, 14, 16, 18, 20])
    # every evaluated point lies on the front: IGD+ falls to the front's own spacing, HV ratio rises
    assert table["hv_median"].iloc[-1] > table["hv_median"].iloc[0]
    assert 0 <= metrics["anytime_igd_plus_auc"] < 0.2 and 0 < metrics["anytime_hv_auc"] <= 1.0


def test_no_reference_gives_no_anytime_data():
    recorder = AnytimeRecorder()
    measured = MeasuredOptimizer(_Batches(), np.random.default_rng(0), "batches", anytime=recorder)
    measured.minimize(_Line(front=False))
    assert recorder.summary() == ({}, None)


def _strip(record, names=("anytime_calls", "anytime_hv_auc", "anytime_igd_plus_auc")):
    return {k: v for k, v in record["metrics"].items() if k not in names}


def test_a_run_keeps_its_metrics_and_config_hash_and_adds_the_anytime_table(tmp_path):
    on = harness.run("nsga2", problem="zdt1", seed=2, out=tmp_path / "on", plot=False, n_iter=5)
    off = harness.run("nsga2", problem="zdt1", seed=2, out=tmp_path / "off", plot=False, n_iter=5, anytime=False)
    assert on.status == off.status == "ok"
    assert _strip(on.record) == off.record["metrics"], "anytime scoring changes no existing metric"
    assert on.record["config_hash"] == off.record["config_hash"], "the switch is run-only"
    assert not (off.path / "anytime.csv").exists() and "anytime_calls" not in off.metrics
    table = pd.read_csv(on.path / "anytime.csv")
    assert table["calls"].eq(1).all() and on.metrics["anytime_calls"] == 1.0
    # the evaluated set at 100% holds the returned front, so it is at least as good as the returned front
    assert table["hv_median"].iloc[-1] >= on.metrics["hv_ratio"] - 1e-12
    declared = on.record["declarations"]
    assert declared["metrics"]["anytime_igd_plus_auc"]["direction"] == "min"
    assert "anytime" in declared["archive"]


def test_the_archive_keeps_the_anytime_table_beside_runs_made_before_it(tmp_path):
    from harness.results import archive
    from harness.results.records import run_table

    for seed, flag in ((0, False), (1, True)):
        harness.run("nsga2", problem="zdt1", seed=seed, out=tmp_path / "runs" / f"s{seed}", plot=False, n_iter=3,
                    anytime=flag)
    store = tmp_path / "archive"
    archive.add(tmp_path / "runs" / "s0", store, part="default/zdt1")
    archive.add(tmp_path / "runs" / "s1", store, part="default/zdt1")
    records = {r["seed"]: r for r in archive.read_part(store / "default" / "zdt1")}
    assert "anytime_hv_auc" not in records[0]["metrics"] and run_table(records[0], "anytime") is None
    archived = run_table(records[1], "anytime")
    fresh = pd.read_csv(tmp_path / "runs" / "s1" / "anytime.csv")
    np.testing.assert_allclose(archived["hv_median"], fresh["hv_median"], rtol=1e-6)
    assert records[1]["metrics"]["anytime_hv_auc"] == json.loads(
        (tmp_path / "runs" / "s1" / "record.json").read_text())["metrics"]["anytime_hv_auc"]
    assert sorted(records) == [0, 1]


def test_the_report_and_its_page_carry_the_arms_anytime_curves(tmp_path, capsys):
    from harness.report.__main__ import main

    for optimizer in ("nsga2", "mopso"):
        for seed in (0, 1):
            harness.run(optimizer, problem="zdt1", seed=seed, out=tmp_path / "runs" / f"{optimizer}-{seed}",
                        plot=False, n_iter=4 if optimizer == "nsga2" else 5)
    assert main([str(tmp_path / "runs"), "--html"]) == 0
    out = capsys.readouterr().out
    assert "Anytime quality within a call" in out
    curves = pd.read_csv(tmp_path / "runs" / "anytime_curves.csv")
    assert set(curves["optimizer"]) == {"nsga2", "mopso"} and len(curves) == 2 * len(anytime.FRACTIONS)
    assert curves["runs"].eq(2).all()
    # the arm's median curve is the median over its runs of each run's median over calls
    runs = [pd.read_csv(tmp_path / "runs" / f"nsga2-{seed}" / "anytime.csv") for seed in (0, 1)]
    nsga2 = curves[curves["optimizer"] == "nsga2"]
    np.testing.assert_allclose(nsga2["hv_median"], np.median([r["hv_median"] for r in runs], axis=0))
    page = (tmp_path / "runs" / "report.html").read_text()
    assert "<h2>Anytime quality</h2>" in page and 'alt="sweep_anytime"' in page


def test_a_rerun_with_the_anytime_quality_supplements_the_archived_run_and_replaces_nothing(tmp_path):
    from harness.results import archive
    from harness.results.records import run_table

    for flag in (False, True):
        harness.run("nsga2", problem="zdt1", seed=0, out=tmp_path / f"anytime-{flag}", plot=False, n_iter=3,
                    anytime=flag)
    store = tmp_path / "archive"
    assert archive.add(tmp_path / "anytime-False", store, part="default/zdt1") == [("default/zdt1", 1, 0, 0)]
    before = archive.read_part(store / "default" / "zdt1")[0]
    assert archive.add(tmp_path / "anytime-True", store, part="default/zdt1") == [("default/zdt1", 0, 1, 1)]
    [after] = archive.read_part(store / "default" / "zdt1")
    fresh = json.loads((tmp_path / "anytime-True" / "record.json").read_text())
    assert after["metrics"] == {**before["metrics"], **{k: v for k, v in fresh["metrics"].items() if k.startswith("anytime")}}
    assert after["timings"]["optimizer_s"] == before["timings"]["optimizer_s"]  # the archived run's own, kept
    np.testing.assert_allclose(run_table(after, "anytime")["hv_median"],
                               pd.read_csv(tmp_path / "anytime-True" / "anytime.csv")["hv_median"], rtol=1e-6)
    # idempotent: the supplemented run is there with every metric now
    assert archive.add(tmp_path / "anytime-True", store, part="default/zdt1") == [("default/zdt1", 0, 1, 0)]
    info = archive.read_part_file(store / "default" / "zdt1")
    assert [b.get("supplements", 0) for b in info["batches"]] == [0, 1] and sum(b["runs"] for b in info["batches"]) == 1


def test_a_supplement_keeps_the_anytime_table_in_a_part_that_holds_others_already(tmp_path):
    # the part declares the anytime table (seed 1 has one) before seed 0's rerun supplements it
    from harness.results import archive
    from harness.results.records import run_table

    for seed, flag in ((1, True), (0, False), (0, True)):
        harness.run("nsga2", problem="zdt1", seed=seed, out=tmp_path / f"s{seed}-{flag}", plot=False, n_iter=3,
                    anytime=flag)
    store = tmp_path / "archive"
    for folder in ("s1-True", "s0-False"):
        archive.add(tmp_path / folder, store, part="default/zdt1")
    assert run_table(_archived(store, 0), "anytime") is None
    assert archive.add(tmp_path / "s0-True", store, part="default/zdt1") == [("default/zdt1", 0, 1, 1)]
    np.testing.assert_allclose(run_table(_archived(store, 0), "anytime")["hv_median"],
                               pd.read_csv(tmp_path / "s0-True" / "anytime.csv")["hv_median"], rtol=1e-6)
    assert archive.add(tmp_path / "s0-True", store, part="default/zdt1") == [("default/zdt1", 0, 1, 0)]


def _archived(store, seed):
    from harness.results import archive

    return next(r for r in archive.read_part(store / "default" / "zdt1") if r["seed"] == seed)


def test_an_older_recording_of_a_supplemented_run_is_the_same_run(tmp_path):
    from harness.results import archive

    for flag in (True, False):
        harness.run("nsga2", problem="zdt1", seed=0, out=tmp_path / f"anytime-{flag}", plot=False, n_iter=3,
                    anytime=flag)
    store = tmp_path / "archive"
    archive.add(tmp_path / "anytime-True", store, part="default/zdt1")
    assert archive.add(tmp_path / "anytime-False", store, part="default/zdt1") == [("default/zdt1", 0, 1, 0)]
