"""Records are written atomically and read tolerantly; the report groups, summarises and marks the best."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pandas as pd
import pytest

from harness import report
from harness.api import declarations
from harness.results.records import atomic_write_text, config_hash, read_records, write_record
from problems.validation import ValidationProblem


def _record(optimizer: str, seed: int, igd: float, hv: float, theta0: float = 30.0, status: str = "ok") -> dict:
    return {
        "problem": "p", "optimizer": optimizer, "seed": seed, "status": status, "error": None,
        "metrics": {"igd": igd, "hv": hv, "n_front": 5.0},
        "config": {"seed": seed, "problem": {"theta0": theta0}, "optimizer": {"pop_size": 10}},
        "declarations": declarations(ValidationProblem("zdt1", n_front_points=2)),
    }


@pytest.fixture
def results(tmp_path):
    for i, (opt, igd, hv) in enumerate([("a", 1.0, 0.5), ("a", 3.0, 0.7), ("b", 0.5, 0.2), ("b", 0.7, 0.4)]):
        write_record(tmp_path / f"job{i}", _record(opt, i, igd, hv, theta0=15.0 * (i % 2)))
    write_record(tmp_path / "job9", _record("b", 9, float("nan"), 0.0, status="failed"))
    return tmp_path


def test_atomic_write_leaves_no_temporary_files(tmp_path):
    atomic_write_text(tmp_path / "x.json", "{}")
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]


def test_nan_metrics_are_written_as_null(tmp_path):
    write_record(tmp_path, _record("a", 0, float("nan"), 1.0))
    assert json.loads((tmp_path / "record.json").read_text())["metrics"]["igd"] is None


def test_truncated_and_foreign_records_are_skipped_with_a_warning(results):
    (results / "broken").mkdir()
    (results / "broken" / "record.json").write_text('{"problem": "p", "optim')
    (results / "foreign").mkdir()
    (results / "foreign" / "record.json").write_text('{"hello": 1}')
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        records = read_records(results)
    assert len(records) == 5
    assert len(caught) == 2


def test_summary_is_tidy_and_statistics_are_right(results):
    summary = report.summarize(read_records(results))
    igd_a = summary[(summary["optimizer"] == "a") & (summary["metric"] == "igd")].iloc[0]
    assert igd_a["n"] == 2 and igd_a["mean"] == pytest.approx(2.0) and igd_a["std"] == pytest.approx(np.sqrt(2.0))
    assert igd_a["median"] == 2.0 and igd_a["min"] == 1.0 and igd_a["max"] == 3.0
    assert list(summary.columns) == ["problem", "optimizer", "metric", "n", "mean", "std", "median", "q1", "q3", "min", "max"]


def test_group_by_any_config_key(results):
    summary = report.summarize(read_records(results), by=["problem.theta0"], metrics=["igd"])
    assert sorted(summary["problem.theta0"]) == [0.0, 15.0]


def test_unknown_group_key_is_named(results):
    with pytest.raises(KeyError, match="problem.nope"):
        report.summarize(read_records(results), by=["problem.nope"])


def test_latex_bolds_the_best_in_the_right_direction(tmp_path):
    # b has the lower igd and the lower hv than the control a in each of six pairs: both differences significant
    for seed in range(6):
        write_record(tmp_path / f"a{seed}", _record("a", seed, 3.0 + seed / 10, 0.7 + seed / 100))
        write_record(tmp_path / f"b{seed}", _record("b", seed, 1.0 + seed / 10, 0.3 + seed / 100))
    summary = report.build_summary(read_records(tmp_path), metrics=["igd", "hv"])
    latex = report.to_latex(summary)
    assert "\\toprule" in latex and "\\bottomrule" in latex
    lines = {line.split("&")[0].strip(): line for line in latex.splitlines() if line.startswith(("a &", "b &"))}
    igd_a, hv_a = lines["a"].split("&")[1:3]
    igd_b, hv_b = lines["b"].split("&")[1:3]
    assert "textbf" in igd_b and "textbf" not in igd_a  # lower igd is better: b, marked +
    assert "textbf" in hv_a and "textbf" not in hv_b  # higher hv is better: the control, b marked -


def test_report_cli_writes_both_files_and_warns_on_bad_records(results, cli):
    (results / "broken").mkdir()
    (results / "broken" / "record.json").write_text("{not json")
    out = cli(str(results), "--out", str(results / "tables"), module="harness.report")
    assert out.returncode == 0, out.stderr
    assert "warning: skipping unreadable record" in out.stderr
    assert (results / "tables" / "summary.tex").exists()
    # the headline metrics ValidationProblem declares and the records have: igd and hv, for two arms, in the
    # two configs (theta0 0 and 15) the folder holds: split, not pooled, and said in one line
    assert len(pd.read_csv(results / "tables" / "summary.csv")) == 2 * 2 * 2
    assert "note: records of different configs share an arm (they differ in problem.theta0): split by it" in out.stderr
    assert "Warning" not in out.stderr


def test_config_hash_ignores_key_order():
    assert config_hash({"a": 1, "b": {"c": 2}}) == config_hash({"b": {"c": 2}, "a": 1})
    assert config_hash({"a": 1}) != config_hash({"a": 2})


def test_an_int_given_for_a_float_parameter_is_one_job_with_the_float():
    from harness.config import compose
    from harness.running.runner import job_config

    given_int, given_float = (job_config(compose([f"problem.theta0={v}", "optimizer.pop_size=20"]))
                              for v in ("15", "15.0"))
    assert given_int == given_float and config_hash(given_int) == config_hash(given_float)
    assert type(given_int["problem"]["theta0"]) is float and type(given_int["optimizer"]["pop_size"]) is int
    assert type(given_int["problem"]["horizon"]) is int  # an int parameter stays an int


def test_a_node_whose_target_cannot_be_imported_is_left_for_the_validation_to_name():
    from harness.config.schema import typed_values

    node = {"_target_": "nowhere.Nothing", "theta0": 15}
    assert typed_values(node) is node


def test_cells_write_counts_as_integers_and_others_with_three_significant_digits():
    from harness.report.cells import centre_spread, number

    assert centre_spread(1100000.0, 0.0) == "1100000 (0)" and number(1000.0) == "1000" and number(0.0) == "0"
    assert centre_spread(12.345, 0.678) == "12.3 (0.7)" and number(0.012345) == "0.0123"
    assert number(1.5e-05) == "1.50e-05" and centre_spread(2500000.5, 10.0) == "2.50e+06 (10)"


def test_a_single_arm_report_has_no_pandas_warnings_and_a_caption_true_to_the_table(tmp_path):
    for seed in range(3):
        record = _record("a", seed, 1.0 + seed, 0.5)
        record["metrics"]["n_evals"] = 1100000
        write_record(tmp_path / f"job{seed}", record)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # pandas' FutureWarnings (fillna on floats, ...) would fail here
        summary = report.build_summary(read_records(tmp_path), metrics=["igd", "n_evals"])
        latex = report.to_latex(summary)
        text = report.to_text(summary)
    assert "bold" not in latex.lower() and "textbf" not in latex  # one arm: no best to bold, and no promise of one
    # n_evals is the same in every run: the caption says so, the table has no column of it
    assert "control" not in latex and "Every run: problem p; no. of evaluations 1100000." in latex
    assert "1100000 (0)" not in latex and "1100000 (0)" in text
    assert text.splitlines()[-1] == "Mean (standard deviation) over runs."


def test_the_terminal_table_names_a_float_arm_as_the_latex_table_does(tmp_path):
    for seed in range(4):  # theta0 = 15.0 and 30.0, as `theta0=15` and `theta0=30` on the command line record them
        write_record(tmp_path / f"job{seed}", _record("a", seed // 2, 1.0 + seed, 0.5, theta0=15.0 * (1 + seed % 2)))
    summary = report.build_summary(read_records(tmp_path), by=["problem.theta0"], metrics=["igd"])
    assert [line.split()[0] for line in report.to_text(summary).splitlines()[1:3]] == ["15", "30"]


def test_default_tables_show_the_headline_metrics_and_all_shows_every_one(results):
    records = read_records(results)
    default = set(report.build_summary(records)["metric"])
    everything = set(report.build_summary(records, everything=True)["metric"])
    assert default == {"igd", "hv"} and everything == {"igd", "hv", "n_front"}


def test_a_folders_equal_declarations_are_one_dict_and_merge_as_in_record_order(tmp_path):
    from harness.results.records import declared, share_declarations

    a = {"metrics": {"x": {"direction": "min"}}}
    b = {"metrics": {"x": {"direction": "max"}, "y": {"direction": "min"}}}
    records = share_declarations([{"declarations": dict(a)}, {"declarations": dict(b)}, {"declarations": dict(a)}])
    assert records[0]["declarations"] is records[2]["declarations"]
    # the last record's entry wins, as merging every record in order would give
    assert declared(records, "metrics") == {"x": {"direction": "min"}, "y": {"direction": "min"}}
