"""``python -m harness.plot RUN_DIR`` draws Figure 8 from a run's trace."""

import json

import numpy as np
import pytest

from harness import plot

from .helpers import RandomSearch, run_episode


def test_plot_writes_figure8_png_and_pdf(tmp_path):
    result = run_episode(RandomSearch(100), seed=0, duration=3.0, front_every=0)
    result.trace.to_csv(tmp_path / "trace.csv", index=False)
    record = {"problem": "bearing_only", "optimizer": "random", "seed": 0, "status": "ok", "metrics": result.metrics,
              "config": {"problem": {"r_safe": 50.0}}}
    (tmp_path / "record.json").write_text(json.dumps(record, default=float))
    out = tmp_path / "figs"
    assert plot.main([str(tmp_path), "--out", str(out)]) == 0
    png, pdf = out / "figure8.png", out / "figure8.pdf"
    assert png.stat().st_size > 20_000 and pdf.stat().st_size > 10_000
    import matplotlib.image

    pixels = matplotlib.image.imread(png)
    assert pixels.shape[0] > 1000 and np.std(pixels) > 0.05  # a drawn figure, not a blank page


def test_problem_name_from_the_record_forms(tmp_path):
    assert plot.problem_name({"problem": "bearing_only"}) == "bearing_only"
    target = "problems.bearing_only.episode.BearingOnlyProblem"
    assert plot.problem_name({"problem": {"_target_": target}}) == "bearing_only"
    (tmp_path / "record.json").write_text(json.dumps({"problem": "zdt1"}))
    with pytest.raises(SystemExit, match="no figures for problem 'zdt1'"):
        plot.plot_run(tmp_path)
