"""The statistics of the report: tests, Holm correction, effect size, marks, and the paper's columns."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest
from scipy import stats as scipy_stats

from harness import report
from harness.indicators import stats
from harness.api import declarations
from harness.results.records import read_records, write_record
from harness.report.__main__ import main as report_main
from harness.report.cells import centre_spread
from problems.bearing_only.episode import BearingOnlyProblem

#: what a bearing-only record declares (directions: pos_rmse and bias lower, hv higher; the paper's tables)
DECLARED = declarations(BearingOnlyProblem())

SEEDS = range(12)
#: per seed, the part of the error every arm shares (same measurement noise): it dwarfs the arms' differences
SHARED_NOISE = {seed: 10.0 * seed + 3.0 * (seed % 3) for seed in SEEDS}
#: per arm, what it adds to the shared part: mopso slightly but consistently worse, moaoa clearly worse,
#: sqp slightly better, all against ncmogwo
OFFSETS = {"ncmogwo": 0.0, "mopso": 1.0, "moaoa": 200.0, "sqp": -0.5}


def _record(optimizer: str, seed: int, metrics: dict, **problem) -> dict:
    return {
        "problem": "bearing_only", "optimizer": optimizer, "seed": seed, "status": "ok", "error": None,
        "metrics": metrics, "config": {"seed": seed, "problem": problem, "optimizer": {}}, "declarations": DECLARED,
    }


@pytest.fixture
def table5(tmp_path):
    """A fake Table-5 sweep: four optimizers on the same seeds, position and bias error per run."""
    for optimizer, offset in OFFSETS.items():
        for seed in SEEDS:
            error = SHARED_NOISE[seed] + offset
            metrics = {"pos_rmse": error, "bias_rmse_deg": error / 10.0, "hv": -error}
            write_record(tmp_path / "sweep" / f"{optimizer}-{seed}", _record(optimizer, seed, metrics))
    return tmp_path / "sweep"


def _rows(summary: pd.DataFrame, metric: str) -> pd.DataFrame:
    return summary[summary["metric"] == metric].set_index("optimizer")


# --- harness.indicators.stats --------------------------------------------------------------------------------------


def test_holm_matches_a_hand_computed_case():
    # sorted: 0.005*4 = 0.02, 0.01*3 = 0.03, 0.03*2 = 0.06, 0.04*1 = 0.04 -> kept monotone: 0.06
    assert stats.holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_holm_caps_at_one_and_skips_missing_tests():
    assert stats.holm([0.5, 0.6]) == pytest.approx([1.0, 1.0])
    adjusted = stats.holm([np.nan, 0.01, 0.02])
    assert np.isnan(adjusted[0]) and adjusted[1:] == pytest.approx([0.02, 0.02])


def test_a12_on_hand_cases():
    assert stats.a12([1, 2, 3], [1, 2, 3]) == 0.5
    assert stats.a12([4, 5], [1, 2]) == 1.0
    assert stats.a12([1, 2], [4, 5]) == 0.0
    # (2,1) > ; (2,3) < ; (3,1) > ; (3,3) = ; (4,1) > ; (4,3) >  ->  (4 + 0.5) / 6
    assert stats.a12([2, 3, 4], [1, 3]) == pytest.approx(0.75)


def test_paired_a12_is_the_share_of_signed_ranks_where_the_first_is_higher():
    # differences 1, -2, 3, 0: ranks of |d| without the zero are 1, 2, 3; positive ones sum to 4 of 6
    assert stats.paired_a12([1.0, 0.0, 3.0, 5.0], [0.0, 2.0, 0.0, 5.0]) == pytest.approx(4 / 6)
    assert stats.paired_a12([1.0, 2.0], [1.0, 2.0]) == 0.5


def test_signed_rank_sees_a_paired_effect_that_rank_sum_misses():
    shared = np.array([SHARED_NOISE[s] for s in SEEDS])
    arm, control = shared + 1.0, shared
    assert stats.rank_sum(arm, control) > 0.5
    assert stats.signed_rank(arm, control) < 0.001


def test_signed_rank_is_exact_with_ties_and_zeros():
    differences = np.array([0.0, 1.0, 1.0, 2.0, -1.0, 3.0, 3.0])
    assert stats.signed_rank(differences, np.zeros(7)) == pytest.approx(
        scipy_stats.wilcoxon(differences, method=scipy_stats.PermutationMethod()).pvalue
    )
    assert stats.signed_rank(np.ones(5), np.zeros(5)) == pytest.approx(2 / 2**5)  # all 5 signs alike


def test_signed_rank_of_identical_pairs_is_one():
    assert stats.signed_rank([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]) == 1.0
    assert np.isnan(stats.signed_rank([np.nan], [1.0]))


def test_marks_follow_the_metric_direction():
    lower, higher = 0.2, 0.8  # A12 of the arm against the control
    assert stats.mark(0.01, lower, "min") == "+" and stats.mark(0.01, higher, "min") == "-"
    assert stats.mark(0.01, higher, "max") == "+" and stats.mark(0.01, lower, "max") == "-"
    assert stats.mark(0.2, lower, "min") == "="
    assert stats.mark(0.01, lower, None) == ""


def test_the_mark_takes_its_side_from_the_deciding_test():
    # paired: the arm is higher in most pairs (worse on an error) although unpaired A12 leans the other way
    paired = {"n_pairs": 10, "p_rank_sum": 0.5, "p_signed_rank": 0.001, "a12": 0.45, "a12_paired": 0.9}
    assert report.compare_family([paired], "min", 0.05)[0]["mark"] == "-"
    unpaired = {**paired, "n_pairs": 0, "p_rank_sum": 0.001, "p_signed_rank": np.nan, "a12_paired": np.nan}
    assert report.compare_family([unpaired], "min", 0.05)[0]["mark"] == "+"


# --- the report -----------------------------------------------------------------------------------------


def test_the_control_is_compared_with_every_arm_by_seed(table5):
    summary = report.build_summary(
        read_records(table5), by=["optimizer"], metrics=["pos_rmse", "hv"], control="ncmogwo", negligible=0.0
    )
    pos, hv = _rows(summary, "pos_rmse"), _rows(summary, "hv")
    assert pos["mark"].to_dict() == {"ncmogwo": "", "mopso": "-", "moaoa": "-", "sqp": "+"}
    assert hv["mark"].to_dict() == {"ncmogwo": "", "mopso": "-", "moaoa": "-", "sqp": "+"}  # higher hv is better
    assert (pos.loc[["mopso", "moaoa", "sqp"], "mark_test"] == "signed_rank").all()
    assert pos.loc["mopso", "n_pairs"] == len(SEEDS)
    assert pos.loc["mopso", "p_rank_sum_holm"] > 0.05  # without the pairing mopso's 1 m would go unnoticed
    raw = pos.loc[["mopso", "moaoa", "sqp"], "p_signed_rank"].to_numpy()
    assert pos.loc[["mopso", "moaoa", "sqp"], "p_signed_rank_holm"].to_numpy() == pytest.approx(stats.holm(raw))
    assert pos.loc["moaoa", "a12"] == 1.0


def test_csv_has_the_statistics_columns_and_empty_control_rows(table5, tmp_path):
    csv_path, _ = report.write_summary(read_records(table5), tmp_path / "out", by=["optimizer"])
    summary = pd.read_csv(csv_path)
    assert list(summary.columns) == [
        "optimizer", "metric", "n", "mean", "std", "median", "q1", "q3", "min", "max", "control",
        "n_pairs", "p_rank_sum", "p_signed_rank", "p_rank_sum_holm", "p_signed_rank_holm", "a12",
        "a12_paired", "mark", "mark_test",
    ]
    # the default control is the first group in the order the records are read (sorted paths)
    assert (summary["control"] == "moaoa").all()
    control_rows = summary[summary["optimizer"] == "moaoa"]
    assert control_rows[list(report.COMPARISONS)].isna().all().all()
    assert summary.loc[summary["optimizer"] != "moaoa", list(report.COMPARISONS)].notna().all().all()


def test_caption_explains_the_marks(table5):
    summary = report.build_summary(read_records(table5), by=["optimizer"], control="ncmogwo", negligible=0.0)
    latex = report.to_latex(summary)
    assert "control ncmogwo" in latex
    assert "$+$ significantly better, $-$ significantly worse, $=$ no significant difference" in latex
    assert "Wilcoxon signed-rank test on the runs paired by seed" in latex
    assert "$\\alpha = 0.05$ after Holm correction" in latex
    mopso = next(line for line in latex.splitlines() if line.startswith("mopso &"))
    assert mopso.split("&")[1].strip().endswith("$-$")


def test_unpaired_runs_fall_back_to_rank_sum_with_a_note(tmp_path):
    for i, (optimizer, seed, value) in enumerate([("a", 0, 1.0), ("a", 0, 2.0), ("b", 0, 3.0), ("b", 1, 4.0)]):
        write_record(tmp_path / f"job{i}", _record(optimizer, seed, {"pos_rmse": value}))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # said in the summary's notes, not as Python warning text
        summary = report.build_summary(read_records(tmp_path), by=["optimizer"])
    assert any("seeds repeat within a" in note for note in summary.attrs["notes"])
    assert _rows(summary, "pos_rmse").loc["b", "mark_test"] == "rank_sum"
    assert _rows(summary, "pos_rmse").loc["b", "n_pairs"] == 0


def test_median_cells_show_the_interquartile_range(table5):
    summary = report.build_summary(read_records(table5), by=["optimizer"], metrics=["pos_rmse"])
    latex = report.to_latex(summary, stat="median")
    row = _rows(summary, "pos_rmse").loc["ncmogwo"]
    assert "Median (interquartile range" in latex
    assert centre_spread(row["median"], row["q3"] - row["q1"]) in latex


def test_a_declared_reference_stands_beside_ours(table5, tmp_path):
    out = tmp_path / "out"
    args = [str(table5), "--by", "optimizer", "--metrics", "pos_rmse", "bias_rmse_deg", "--out", str(out)]
    assert report_main([*args, "--control", "ncmogwo", "--reference", "peng2024-table5"]) == 0
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary.columns[-3:]) == ["reference_mean", "reference_std", "reference_median"]
    pos = _rows(summary, "pos_rmse")
    assert pos.loc["ncmogwo", "reference_mean"] == 13.1646 and pos.loc["sqp", "reference_std"] == 10.3645
    assert _rows(summary, "bias_rmse_deg").loc["moaoa", "reference_mean"] == 1.5903
    latex = (out / "summary.tex").read_text()
    assert " & ours & reference & ours & reference" in latex
    assert r"\multicolumn{2}{c}{pos. RMSE $\downarrow$}" in latex and r"\multicolumn{2}{c}{[m]}" in latex
    assert "13.2 (10.6)" in latex
    assert "Reference: Table 5 of Peng et al. (2024)" in latex


def test_paper_groups_match_numerically(tmp_path):
    for delta in (0.06, 0.08, 0.1):
        for seed in range(3):
            record = _record("ncmogwo", seed, {"pos_rmse": delta + seed}, delta=delta)
            write_record(tmp_path / f"d{delta}-{seed}", record)
    summary = report.build_summary(read_records(tmp_path), by=["problem.delta"], reference="peng2024-table3")
    assert summary.set_index("problem.delta")["reference_mean"].to_dict() == {0.06: 10.0427, 0.08: 10.8554, 0.1: 11.7662}


def test_bad_control_and_bad_reference_are_one_line_errors(table5, capsys):
    assert report_main([str(table5), "--by", "optimizer", "--control", "nsga9"]) == 2
    assert capsys.readouterr().err.strip() == "error: --control nsga9: no such arm (arms: moaoa, mopso, ncmogwo, sqp)"
    assert report_main([str(table5), "--by", "optimizer", "--reference", "peng2024-table4"]) == 2
    assert capsys.readouterr().err.strip() == (
        "error: --reference peng2024-table4: no such file, nor a reference the problems declare "
        "(peng2024-table2, peng2024-table3, peng2024-table5, peng2024-table6)"
    )


def test_significant_but_negligible_differences_are_marked_equal(table5):
    """mopso is worse than ncmogwo by 1 in every pair, against a seed-to-seed spread of about 35: the paired test
    finds it (p < 0.01), but the runs' distributions overlap (A12 near 0.5), so by default it is no '-'."""
    summary = report.build_summary(read_records(table5), by=["optimizer"], metrics=["pos_rmse"], control="ncmogwo")
    pos = _rows(summary, "pos_rmse")
    assert pos.loc["mopso", "p_signed_rank_holm"] < 0.01 and abs(pos.loc["mopso", "a12"] - 0.5) < 0.06
    assert pos["mark"].to_dict() == {"ncmogwo": "", "mopso": "=", "moaoa": "-", "sqp": "="}
    caption = report.to_latex(summary).split("\\caption{")[1]
    assert "not negligible: the Vargha-Delaney $A_{12}$ of the runs outside [0.44, 0.56]" in caption


def test_control_by_full_label_only_in_its_stratum(table5):
    summary = report.build_summary(read_records(table5), control="bearing_only/mopso", metrics=["pos_rmse"], negligible=0)
    assert _rows(summary, "pos_rmse").loc["ncmogwo", "mark"] == "+"
