"""The paper's experiments end to end at smoke size: presets under both readings, tables with marks, claims,
REPRODUCTION.md; and the screening's scores on hand-made records.

The tests on the smoke run are ``slow`` (its run is two minutes; ``.ci/run`` runs them after the default suite):
it leaves out the library arms (SQP, NSGA-II: most of its time) and gives the others two seeds;
``test_the_whole_smoke_reproduction_gives_every_arm_three_seeds`` runs the whole ``--smoke`` (three seeds every
arm) as the README states it."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from problems.bearing_only.paper import scores


#: seeds per arm in the default suite's smoke run: the library arms', the others'
LIBRARY_SEEDS = {"sqp": 0, "nsga2": 0}
SEEDS = 2


def _smoke(tmp_path_factory, *args):
    from tests.conftest import run_cli

    out = tmp_path_factory.mktemp("repro")
    result = run_cli("--smoke", *args, "--out", str(out / "r"), cwd=out, module="harness.reproduce", timeout=1800)
    return out / "r", result


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    return _smoke(tmp_path_factory, "--seeds", str(SEEDS), "--sqp-seeds", str(LIBRARY_SEEDS["sqp"]), "--nsga2-seeds",
                  str(LIBRARY_SEEDS["nsga2"]))


@pytest.mark.slow
def test_the_whole_smoke_reproduction_gives_every_arm_three_seeds(tmp_path_factory):
    out, result = _smoke(tmp_path_factory)
    assert result.returncode == 0, result.stdout + result.stderr
    for reading in ("default", "literal"):
        summary = pd.read_csv(out / reading / "table5" / "summary.csv")
        assert set(summary.loc[summary["metric"] == "pos_rmse", "n"]) == {3}


@pytest.mark.slow
def test_smoke_reproduction_succeeds(smoke):
    out, result = smoke
    assert result.returncode == 0, result.stdout + result.stderr
    text = (out / "REPRODUCTION.md").read_text()
    for title in ("Table 2", "Table 3", "Figure 11", "Table 5", "Table 6", "Why our numbers differ", "The claims"):
        assert f"## {title}" in text
    assert "| claim | reading `default` | reading `literal` |" in text
    timings = json.loads((out / "timings.json").read_text())
    assert {k.split("/")[0] for k in timings} == {"default", "literal"}
    assert text.count("**holds**") + text.count("**does not hold**") + text.count("**not judged**") >= 2 * 10


@pytest.mark.slow
@pytest.mark.parametrize("experiment, key, arms", [
    ("table2", "problem.mode", {"open", "closed"}),
    ("table3", "problem.delta", {0.06, 0.08, 0.1}),
    ("fig11", "problem.theta0", {15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0}),
    ("table5", "optimizer", {"ncmogwo", "mopso", "moaoa"}),
    ("table6", "optimizer", {"ncmogwo", "mopso", "moaoa"}),
])
@pytest.mark.parametrize("reading", ["default", "literal"])
def test_each_preset_writes_its_table_with_marks(smoke, reading, experiment, key, arms):
    out, _ = smoke
    summary = pd.read_csv(out / reading / experiment / "summary.csv")
    assert set(summary[key]) == arms
    headline = "igd" if experiment == "table6" else "pos_rmse"
    rows = summary[summary["metric"] == headline]
    expected = rows[key].map(lambda arm: LIBRARY_SEEDS.get(arm, SEEDS)) if key == "optimizer" else SEEDS
    assert (rows["n"] == expected).all(), rows[[key, "n"]]
    assert {"p_signed_rank_holm", "a12", "mark"} <= set(summary.columns)
    assert set(summary["mark"].dropna()) <= {"+", "-", "="}
    tex = (out / reading / experiment / "summary.tex").read_text()
    assert "\\toprule" in tex and "significantly better" in tex


@pytest.mark.slow
def test_the_literal_reading_is_what_its_preset_says(smoke):
    out, _ = smoke
    record = json.loads(next((out / "literal" / "table2").glob("*/record.json")).read_text())
    problem = record["config"]["problem"]
    assert (problem["prior"], problem["ekf_input"], problem["topsis"], problem["horizon"]) == (
        "printed", "compensated", "vector", 1)


@pytest.mark.slow
def test_paper_values_stand_beside_ours(smoke):
    out, _ = smoke
    summary = pd.read_csv(out / "default" / "table5" / "summary.csv")
    ncmogwo = summary[(summary["optimizer"] == "ncmogwo") & (summary["metric"] == "pos_rmse")].iloc[0]
    assert ncmogwo["reference_mean"] == pytest.approx(13.1646)
    assert ncmogwo["mc_time"] > 0  # the Monte Carlo statistic beside the per-run one


# --- the screening's scores -----------------------------------------------------------------------------


def _record(seed, **metrics):
    problem = {"r_safe": 50.0, "theta0": metrics.pop("theta0", 30.0), "mode": metrics.pop("mode", "closed")}
    return {"problem": "bearing_only", "optimizer": metrics.pop("optimizer", "ncmogwo"), "seed": seed, "status": "ok",
            "metrics": metrics, "config": {"problem": problem}}


def test_figure8_share_counts_runs_that_approach_and_orbit_at_r_safe():
    runs = [_record(0, min_range=48.0, tail_range_min=49.0, tail_range_max=51.0),
            _record(1, min_range=40.0, tail_range_min=49.0, tail_range_max=51.0),   # too close
            _record(2, min_range=48.0, tail_range_min=49.0, tail_range_max=120.0)]  # does not orbit
    assert scores.figure8_share(runs) == pytest.approx(1 / 3)


def test_figure11_share_follows_the_side_of_45_degrees():
    runs = [_record(0, theta0=15.0, tail_separation_deg=88.0, tail_omega_deg=3.0),
            _record(1, theta0=75.0, tail_separation_deg=88.0, tail_omega_deg=3.0),    # wrong way round
            _record(2, theta0=75.0, tail_separation_deg=-89.0, tail_omega_deg=-2.0),
            _record(3, theta0=45.0, tail_separation_deg=0.0, tail_omega_deg=0.0)]     # 45 deg is not counted
    assert scores.figure11_share(runs) == pytest.approx(2 / 3)


def test_numbers_are_the_log_ratios_to_the_reported_cells():
    # Table 2's open arm: the paper reports 14.7082 (13.4246); ours: twice the mean, with the same std
    spread = 13.4246 / 2 ** 0.5  # two values at mean -+ this have a sample std of 13.4246
    runs = [_record(s, mode="open", pos_rmse=2 * 14.7082 + d) for s, d in enumerate((-spread, spread))]
    assert sorted(scores.log_ratios("table2", runs, "per_run")) == pytest.approx([0.0, np.log(2.0)], abs=1e-9)
    distance, cells = scores.numbers_distance({"table2": runs}, "per_run")
    assert cells == 2 and distance == pytest.approx(np.log(2.0) / 2)
    assert np.isnan(scores.closed_beats_open(runs))  # no closed arm to compare with


@pytest.mark.slow
def test_the_screening_runs_end_to_end_at_smoke_size(tmp_path):
    from tests.conftest import run_cli

    result = run_cli("--readings", "--smoke", "--out", str(tmp_path / "s"), cwd=tmp_path, module="harness.reproduce",
                     timeout=1800)
    assert result.returncode == 0, result.stdout + result.stderr
    text = (tmp_path / "s" / "readings.md").read_text()
    assert "## Stage 1" in text and "## Stage 2" in text and "Best consistent reading" in text
    assert (tmp_path / "s" / "figures" / "readings_scores.png").stat().st_size > 10_000


def test_the_findings_follow_the_rows():
    from problems.bearing_only.paper.screening_report import findings

    def row(horizon, prior, figure8, chatter_v, score):
        return {"reading": {"problem.prior": prior, "problem.horizon": horizon}, "consistent": prior == "radians",
                "figure8": figure8, "min_range": 48.0 if figure8 else 190.0, "numbers_per_run": 1.0,
                "numbers_mc_time": 0.5, "chatter_v": chatter_v, "chatter_omega_deg": 2.0, "score": score}

    rows = [row(1, "zero_deg", 0.0, 11.0, 0.2), row(50, "radians", 1.0, 2.0, 0.4)]
    text = "\n".join(findings(rows, []))
    assert "Mean Fig. 8 share by horizon: 1: 0.00, 50: 1.00" in text
    assert "in 2 of 2 cells" in text
    assert "Best consistent cell: prior=radians, horizon=50 (score 0.40)" in text
    assert "from 2.00 to 11.00 m/s" in text and "Mean |dV| by horizon: 1: 11.00, 50: 2.00 m/s" in text


def test_a_lowest_claim_with_an_arm_of_one_seed_is_not_judged_and_says_why():
    from problems.bearing_only.paper.claims import lowest

    rows = [{"optimizer": "ncmogwo", "seed": s, "pos_rmse": 10.0 + s} for s in range(3)]
    rows += [{"optimizer": "sqp", "seed": 0, "pos_rmse": 12.0}]
    holds, evidence = lowest(pd.DataFrame(rows), "optimizer", "ncmogwo", "pos_rmse", ["ncmogwo", "sqp"])
    assert holds is None and "vs sqp: too few paired runs (1)" in evidence


def test_the_settle_time_is_when_the_error_stays_under_the_threshold():
    from problems.bearing_only.paper.claims import settle_time

    t = np.arange(6) * 0.1
    assert settle_time(pd.DataFrame({"t": t, "pos_err": [30.0, 2.0, 0.5, 1.5, 0.4, 0.3]})) == pytest.approx(0.4)
    assert settle_time(pd.DataFrame({"t": t, "pos_err": [0.5] * 6})) == 0.0
    # never settled, or not at the end: one step after the episode (ranked last by the paired test)
    assert settle_time(pd.DataFrame({"t": t, "pos_err": [0.5] * 5 + [2.0]})) == pytest.approx(0.6)
    assert settle_time(pd.DataFrame({"t": t, "pos_err": [0.5, np.nan, 0.5, 0.5, 0.5, 0.5]})) == pytest.approx(0.2)
    assert np.isnan(settle_time(None))


@pytest.mark.slow
def test_the_convergence_claim_is_judged_from_the_traces(smoke):
    out, _ = smoke
    text = (out / "REPRODUCTION.md").read_text()
    assert "NCMOGWOA's localization converges first" in text and "time to stay under 1 m (s), means" in text


def _anytime_rows(values: dict[str, list[float]], metric: str = "anytime_igd_plus_auc") -> pd.DataFrame:
    return pd.DataFrame([{"optimizer": arm, "seed": s, metric: v} for arm, series in values.items()
                         for s, v in enumerate(series)])


def test_the_step_convergence_claim_holds_only_against_every_arm_after_holm():
    from problems.bearing_only.paper.claims import faster_within_step

    rng = np.random.default_rng(0)
    better = list(0.01 + 0.001 * rng.random(8))
    worse = [v + 0.005 for v in better]
    holds, evidence = faster_within_step(_anytime_rows({"ncmogwo": better, "mopso": worse, "moaoa": worse}),
                                         "anytime_igd_plus_auc")
    assert holds is True and "Holm-adjusted" in evidence and "over 8 paired seeds" in evidence
    # eight seeds all one way: signed-rank p = 2/256 each; Holm over two arms keeps both under 0.05
    holds, _ = faster_within_step(_anytime_rows({"ncmogwo": better, "mopso": worse, "moaoa": better}),
                                  "anytime_igd_plus_auc")
    assert holds is False, "no difference from one arm: the claim does not hold"
    # HV: higher is better, so the same numbers read the other way
    holds, _ = faster_within_step(_anytime_rows({"ncmogwo": better, "mopso": worse}, "anytime_hv_auc"),
                                  "anytime_hv_auc")
    assert holds is False


def test_the_step_convergence_claim_is_not_judged_without_anytime_data_and_says_which_arms_lack_it():
    from problems.bearing_only.paper.claims import faster_within_step

    archived = pd.DataFrame([{"optimizer": arm, "seed": s, "pos_rmse": 1.0} for arm in ("ncmogwo", "mopso")
                             for s in range(5)])
    holds, evidence = faster_within_step(archived, "anytime_igd_plus_auc")
    assert holds is None and "recorded before" in evidence
    # fresh cheap arms beside archived SQP runs: judged on the arms that have the data, SQP named
    rows = _anytime_rows({"ncmogwo": [0.01] * 6, "mopso": [0.02] * 6})
    rows = pd.concat([rows, pd.DataFrame([{"optimizer": "sqp", "seed": s, "pos_rmse": 1.0} for s in range(6)])])
    holds, evidence = faster_within_step(rows, "anytime_igd_plus_auc")
    assert holds is not None and "no anytime data for sqp" in evidence
    # an arm of one seed: not judged, and said why
    rows = _anytime_rows({"ncmogwo": [0.01] * 6, "mopso": [0.02] * 6, "sqp": [0.02]})
    holds, evidence = faster_within_step(rows, "anytime_igd_plus_auc")
    assert holds is None and "vs sqp: too few paired runs (1)" in evidence


@pytest.mark.slow
def test_the_step_convergence_claims_are_judged_on_the_smoke_runs(smoke):
    out, _ = smoke
    text = (out / "REPRODUCTION.md").read_text()
    rows = [line for line in text.splitlines() if line.startswith("| table5: NCMOGWOA converges faster within")]
    assert len(rows) == 2, "the IGD+ and the HV reading, each a row of the claims table"
    for row in rows:
        # fresh runs carry anytime data under both readings (SQP's single seed may leave the verdict open)
        assert "recorded before" not in row and row.count("vs mopso: ") == 2, row
