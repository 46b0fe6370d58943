"""``python -m harness.plot RUN_DIR`` draws the run figure the record's problem declares (Figure 8), and the
paper's Figure 4."""

import json

import numpy as np
import pytest
from omegaconf import OmegaConf

from harness import plot
from harness.api import declarations
from problems.bearing_only.episode import BearingOnlyProblem

from .helpers import RandomSearch, run_episode
from .test_episode import CONF


def test_plot_writes_figure8_png_and_pdf(tmp_path):
    result = run_episode(RandomSearch(100), seed=0, duration=3.0, front_every=0)
    result.trace.to_csv(tmp_path / "trace.csv", index=False)
    record = {"problem": "bearing_only", "optimizer": "random", "seed": 0, "status": "ok", "metrics": result.metrics,
              "config": {"problem": OmegaConf.to_container(OmegaConf.load(CONF))},
              "declarations": declarations(BearingOnlyProblem())}
    (tmp_path / "record.json").write_text(json.dumps(record, default=float))
    out = tmp_path / "figs"
    assert plot.main([str(tmp_path), "--out", str(out), "--formats", "png", "pdf"]) == 0
    png, pdf = out / "figure8.png", out / "figure8.pdf"
    assert png.stat().st_size > 20_000 and pdf.stat().st_size > 10_000
    import matplotlib.image

    pixels = matplotlib.image.imread(png)
    assert pixels.shape[0] > 1000 and np.std(pixels) > 0.05  # a drawn figure, not a blank page


def test_a_problem_without_a_run_figure_gets_one_line(tmp_path, capsys):
    (tmp_path / "record.json").write_text(json.dumps({"problem": "zdt1", "declarations": {"figures": {}}}))
    with pytest.raises(plot.PlotError, match="problem 'zdt1' declares no run figure"):
        plot.plot_run(tmp_path)
    assert plot.main([str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == "harness.plot: problem 'zdt1' declares no run figure"


def test_heatmap_values_are_one_over_the_condition_number():
    from problems.bearing_only.paper.heatmap import inverse_condition
    from problems.bearing_only.observability import condition_number, observability_matrix

    rv = np.array([0.3, 1.0, 2.5, 40.0])
    lam = np.array([-120.0, 10.0, 90.0, 45.0])
    c = inverse_condition(rv, lam)
    assert np.allclose(c, 1.0 / condition_number(rv, np.deg2rad(lam), 1.0))
    # the same from the matrix itself, at a range and speed with that ratio (cond depends on R/V only)
    for ratio, separation in zip(rv, lam):
        speed, heading = 12.0, 0.4
        matrix = observability_matrix(ratio * speed, heading + np.deg2rad(separation), heading, speed)
        singular = np.linalg.svd(matrix, compute_uv=False)
        assert np.isclose(inverse_condition(ratio, separation), singular[1] / singular[0], rtol=1e-9)
    assert inverse_condition(1.0, 90.0) == pytest.approx(1.0)
    assert inverse_condition(1.0, -90.0) == pytest.approx(1.0)
    assert np.allclose(inverse_condition(rv, 90.0), np.minimum(rv, 1.0 / rv))  # lambda = 90 deg: min(R/V, V/R)
    assert np.allclose(inverse_condition(rv, 30.0), inverse_condition(1.0 / rv, 30.0))  # symmetric in R/V <-> V/R
    assert inverse_condition(2.0, 0.0) == 0.0 and inverse_condition(2.0, 180.0) == pytest.approx(0.0, abs=1e-12)


def test_heatmap_is_written(tmp_path):
    from problems.bearing_only.paper.heatmap import draw_heatmap

    paths = draw_heatmap(tmp_path, n=101, formats=("png", "pdf"))
    assert [p.name for p in paths] == ["fig4_heatmap.png", "fig4_heatmap.pdf"]
    import matplotlib.image

    assert np.std(matplotlib.image.imread(paths[0])) > 0.05
