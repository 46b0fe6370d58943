"""``python -m harness.plot SWEEP_DIR``: the arms, the sweep figures, tolerance of missing tables, CLI dispatch."""

from __future__ import annotations

import json
import shutil
import warnings

import matplotlib.image
import numpy as np
import pytest

from harness import plot
from harness.report import draw
from harness.report import figures
from harness.api import declarations
from harness.results.records import sweep_settings
from harness.results.records import atomic_write_csv, read_records, write_record
from problems.bearing_only import sweep_figures
from problems.bearing_only.episode import BearingOnlyProblem
from problems.validation import ValidationProblem

from .helpers import RandomSearch, run_episode

SWEEP_FIGURES = ("sweep_errors", "sweep_trajectories", "sweep_separation", "sweep_range_cond", "sweep_fronts", "sweep_rmse",
                 "sweep_boxplots")


#: what a bearing-only record declares (True) and what a validation problem's does (False)
DECLARED = {True: declarations(BearingOnlyProblem()), False: declarations(ValidationProblem("zdt1", n_front_points=2))}
SCENE = {"target_x": 500.0, "target_y": 500.0, "r_safe": 50.0, "r_switch": 300.0}


def _record(optimizer: str, seed: int, metrics: dict, problem: str = "bearing_only", status: str = "ok",
            **problem_config) -> dict:
    declared = DECLARED[problem == "bearing_only"]
    return {
        "problem": problem, "optimizer": optimizer, "seed": seed, "status": status, "error": None, "metrics": metrics,
        "config": {"seed": seed, "problem": {"duration": 10.5, **SCENE, **problem_config},
                   "optimizer": {"n_samples": 60, **({"alpha": 0.1} if optimizer == "b" else {})}},
        "declarations": declared,
    }


@pytest.fixture(scope="module")
def episodes():
    """Two short episodes (10.5 s, so the t = 10 s front is stored), reused as the runs of two arms."""
    return [run_episode(RandomSearch(60), seed=seed, duration=10.5, front_every=0) for seed in (0, 1)]


def _write_run(directory, record, result, trace=True, fronts=True):
    write_record(directory, record)
    if trace:
        atomic_write_csv(directory / "trace.csv", result.trace)
    if fronts and "fronts" in result.tables:
        atomic_write_csv(directory / "fronts.csv", result.tables["fronts"])


@pytest.fixture(scope="module")
def sweep(tmp_path_factory, episodes):
    """Arms ``a`` and ``b`` (an optimizer key), two seeds each; ``b`` has an own parameter (``alpha``)."""
    root = tmp_path_factory.mktemp("sweep")
    for optimizer in ("a", "b"):
        for seed, result in enumerate(episodes):
            _write_run(root / f"optimizer={optimizer},seed={seed}", _record(optimizer, seed, result.metrics), result)
    return root


def _assert_drawn(png):
    pixels = matplotlib.image.imread(png)
    assert pixels.shape[0] > 300 and np.std(pixels) > 0.05, png  # a drawn figure, not a blank page


def test_sweep_writes_every_figure_as_png_and_pdf(sweep, tmp_path):
    paths = draw.plot_sweep(sweep, tmp_path, formats=("png", "pdf"))
    assert sorted(p.name for p in paths) == sorted(f"{n}.{e}" for n in SWEEP_FIGURES for e in ("png", "pdf"))
    for path in paths:
        assert path.parent == tmp_path and path.stat().st_size > 10_000
        if path.suffix == ".png":
            _assert_drawn(path)
    assert (tmp_path / "sweep_fronts.pdf").read_bytes().startswith(b"%PDF")


def test_arms_are_the_varying_keys_without_the_seed_and_dependent_keys(sweep):
    records = read_records(sweep)
    arms = draw.sweep_arms(records)
    assert arms[0].keys == ("optimizer",)  # not seed, not optimizer.alpha (which only follows the optimizer)
    assert [(arm.label, arm.seeds) for arm in arms] == [("a", [0, 1]), ("b", [0, 1])]
    arms = draw.sweep_arms(records, by=["seed"])
    assert arms[0].keys == ("seed",) and [arm.label for arm in arms] == ["seed=0", "seed=1"]
    with pytest.raises(draw.PlotError, match="no such key"):
        draw.sweep_arms(records, by=["problem.nope"])


def test_arms_prefer_report_by_and_sort_numbers(tmp_path):
    for i, (theta0, mode) in enumerate([(75.0, "open"), (15.0, "open"), (75.0, "closed"), (15.0, "closed")]):
        write_record(tmp_path / f"r{i}", _record("a", i, {"pos_rmse": 1.0 + i}, theta0=theta0, mode=mode))
    (tmp_path / "multirun.yaml").write_text(
        "report:\n  by: [problem.mode]\nhydra:\n  overrides:\n    task: ['problem.mode=open,closed']\n"
    )
    settings = sweep_settings(tmp_path)
    assert settings["by"] == ["problem.mode"] and settings["order"]["problem.mode"] == ["open", "closed"]
    arms = draw.sweep_arms(read_records(tmp_path), settings=settings)
    assert arms[0].keys == ("problem.mode", "problem.theta0")  # report.by first, then what else varies
    assert [arm.label for arm in arms] == [
        "mode=open, theta0=15", "mode=open, theta0=75", "mode=closed, theta0=15", "mode=closed, theta0=75"]


def test_missing_traces_fronts_and_columns_are_skipped(tmp_path, episodes):
    result = episodes[0]
    _write_run(tmp_path / "good", _record("a", 0, result.metrics), result)
    _write_run(tmp_path / "no_tables", _record("a", 1, result.metrics), result, trace=False, fronts=False)
    short = result.trace.drop(columns=["separation_angle", "bias_err_deg"])
    write_record(tmp_path / "few_columns", _record("b", 0, episodes[1].metrics))  # metrics that differ: boxes
    atomic_write_csv(tmp_path / "few_columns" / "trace.csv", short)
    (tmp_path / "few_columns" / "fronts.csv").write_text("t,kind\n")  # a header only
    write_record(tmp_path / "failed", _record("b", 1, {}, status="failed"))
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "record.json").write_text("{not json")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # nothing leaks out as a warning either
        paths = draw.plot_sweep(tmp_path)
    names = {p.stem for p in paths}
    assert names == set(SWEEP_FIGURES)
    # the separation figure has one arm's data only, but is still drawn; the arms are a and b
    with pytest.warns(UserWarning, match="unreadable record"):
        records = read_records(tmp_path)
    assert [arm.label for arm in draw.sweep_arms(records)] == ["a", "b"]


def test_sweep_without_traces_draws_only_box_plots(tmp_path):
    for i, (problem, optimizer) in enumerate([("zdt1", "a"), ("zdt1", "b"), ("srn", "a"), ("srn", "b")] * 2):
        write_record(tmp_path / f"r{i}", _record(optimizer, i // 4, {"igd": 0.1 * (i + 1), "hv": 0.5, "gd": None},
                                                 problem=problem))
    paths = draw.plot_sweep(tmp_path, tmp_path / "figs")
    assert sorted(p.name for p in paths) == ["sweep_boxplots.png"]
    _assert_drawn(tmp_path / "figs" / "sweep_boxplots.png")
    runs = [{"metrics": {"igd": igd, "gd": None, "pos_rmse": float("nan"), "evals_per_call": 1100.0}} for igd in (1.0, 2.0)]
    assert figures.box_metrics(runs) == ["igd"]  # no box of a missing, an undefined or a constant metric


def test_cli_dispatches_run_dir_and_sweep_dir(sweep, tmp_path, episodes, capsys):
    run = tmp_path / "run"
    shutil.copytree(sweep / "optimizer=a,seed=0", run)
    assert plot.main([str(run), "--out", str(tmp_path / "run_figs")]) == 0
    assert sorted(p.name for p in (tmp_path / "run_figs").iterdir()) == ["figure8.png"]

    out = tmp_path / "sweep_figs"
    assert plot.main([str(sweep), "--out", str(out), "--by", "optimizer"]) == 0
    assert {p.stem for p in out.iterdir()} == set(SWEEP_FIGURES)
    assert str(out / "sweep_errors.png") in capsys.readouterr().out

    (tmp_path / "empty").mkdir()
    with pytest.raises(SystemExit):
        plot.main([str(tmp_path / "empty")])
    with pytest.raises(SystemExit):
        plot.main([])
    failed_only = tmp_path / "failed_only"
    write_record(failed_only / "r0", _record("a", 0, {}, status="failed"))
    assert plot.main([str(failed_only)]) == 1
    assert "no ok records" in capsys.readouterr().err


def test_time_band_is_mean_and_quartiles_per_time():
    import pandas as pd

    traces = [pd.DataFrame({"t": [0.0, 0.1], "x": [float(v), 2.0 * v]}) for v in (1, 2, 3, 4, 5)]
    traces.append(pd.DataFrame({"t": [0.0], "x": [np.inf]}))  # an infinity (singular cond) is left out
    band = sweep_figures.time_band(traces, "x")
    assert band["t"].tolist() == [0.0, 0.1] and band["n"].tolist() == [5, 5]
    assert np.allclose(band["mean"], [3.0, 6.0]) and np.allclose(band["lo"], [2.0, 4.0])
    assert np.allclose(band["hi"], [4.0, 8.0])
    assert np.allclose(sweep_figures.time_band(traces, "x", log=True)["mean"], [120 ** 0.2, 2 * 120 ** 0.2])


def test_record_json_roundtrip_keeps_arm_labels(tmp_path):
    write_record(tmp_path / "r0", _record("a", 0, {"pos_rmse": 1.0}, delta=0.1))
    write_record(tmp_path / "r1", _record("a", 0, {"pos_rmse": 2.0}, delta=None))
    arms = draw.sweep_arms(read_records(tmp_path))
    assert arms[0].keys == ("problem.delta",) and {arm.label for arm in arms} == {"delta=0.1", "delta=None"}
    assert json.loads((tmp_path / "r1" / "record.json").read_text())["config"]["problem"]["delta"] is None


@pytest.fixture
def drawn(sweep, tmp_path, monkeypatch):
    """The sweep's figures as matplotlib objects, by name (captured as they are saved)."""
    from problems.bearing_only import sweep_figures

    figures_by_name = {}
    original = sweep_figures.save

    def keep(fig, out_dir, name, formats):
        figures_by_name[name] = fig
        return original(fig, out_dir, name, formats)

    monkeypatch.setattr(sweep_figures, "save", keep)
    draw.plot_sweep(sweep, tmp_path)
    return figures_by_name


def test_the_error_figure_shows_each_arms_mean_error_over_its_runs(drawn, episodes):
    localization = drawn["sweep_errors"].axes[0]
    assert localization.get_xlabel() == "t (s)" and localization.get_ylabel() == "|p_hat - p_T| (m)"
    lines = {line.get_label(): line for line in localization.get_lines()}
    assert set(lines) >= {"a (n=2)", "b (n=2)"}
    mean = np.mean([result.trace["pos_err"].to_numpy() for result in episodes], axis=0)
    np.testing.assert_allclose(lines["a (n=2)"].get_ydata(), mean, rtol=1e-12)
    np.testing.assert_allclose(lines["a (n=2)"].get_xdata(), episodes[0].trace["t"].round(6))


def test_the_trajectory_figure_draws_each_runs_track(drawn, episodes):
    panels = {ax.get_title().split("\n")[0]: ax for ax in drawn["sweep_trajectories"].axes if ax.get_visible()}
    assert {"all arms (first seed of each)", "a", "b"} <= set(panels)
    tracks = [line for line in panels["a"].get_lines() if len(line.get_xdata()) == len(episodes[0].trace)]
    assert len(tracks) == 2  # the arm's two seeds
    np.testing.assert_array_equal(tracks[0].get_xdata(), episodes[0].trace["x_u"].to_numpy())
    np.testing.assert_array_equal(tracks[1].get_ydata(), episodes[1].trace["y_u"].to_numpy())
    assert panels["a"].get_xlabel() in ("x (m)", "") and panels["a"].get_title().endswith("seeds 0, 1")
