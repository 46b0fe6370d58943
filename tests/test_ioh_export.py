"""``python -m harness.report DIR --export ioh OUT``: the anytime curves loaded back by IOHinspector."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import harness
from harness.report.__main__ import main


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("ioh")
    for optimizer in ("nsga2", "mopso"):
        for seed in (0, 1, 2):
            run = harness.run(optimizer, problem="zdt1", seed=seed, out=root / "runs" / f"{optimizer}-{seed}",
                              plot=False)
            assert run.status == "ok", run.error
    return root


def test_the_export_loads_in_iohinspector_with_every_run_and_value(runs, capsys):
    iohinspector = pytest.importorskip("iohinspector")
    out = runs / "ioh"
    assert main([str(runs / "runs"), "--export", "ioh", str(out)]) == 0
    manager = iohinspector.DataManager()
    manager.add_folder(str(out))
    overview = manager.overview.to_pandas()
    # 2 arms x 2 indicators (functions) x 3 seeds
    assert len(overview) == 12
    assert sorted(overview["function_name"].unique()) == ["zdt1-hv", "zdt1-igd_plus"]
    assert sorted(overview["algorithm_name"].unique()) == ["zdt1, mopso", "zdt1, nsga2"]
    data = manager.load(monotonic=False, include_meta_data=True).to_pandas()
    for (algorithm, function, run_id), rows in data.groupby(["algorithm_name", "function_name", "run_id"]):
        optimizer = algorithm.split(", ")[1]
        seed = int(run_id) - 1  # runs in seed order
        table = pd.read_csv(runs / "runs" / f"{optimizer}-{seed}" / "anytime.csv")
        indicator = function.split("-")[1]
        rows = rows.sort_values("evaluations")
        assert rows["evaluations"].iloc[0] == 1
        np.testing.assert_array_equal(rows["evaluations"].to_numpy()[1:], table["evals"].to_numpy())
        np.testing.assert_allclose(rows["raw_y"].to_numpy()[1:], table[f"{indicator}_median"].to_numpy(), rtol=1e-12)
        best = rows["raw_y"].max() if indicator == "hv" else rows["raw_y"].min()
        assert rows["best_y"].iloc[0] == best, "the meta-data's best is the run's best, in the indicator's direction"


def test_an_export_without_anytime_data_is_refused_in_one_line(tmp_path, capsys):
    harness.run("nsga2", problem="zdt1", seed=0, out=tmp_path / "runs" / "a", plot=False, anytime=False)
    assert main([str(tmp_path / "runs"), "--export", "ioh", str(tmp_path / "ioh")]) == 2
    assert "no run under" in capsys.readouterr().err
