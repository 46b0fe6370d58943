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


def test_heatmap_values_are_one_over_the_condition_number():
    from problems.bearing_only.figures import inverse_condition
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
    from problems.bearing_only.figures import draw_heatmap

    paths = draw_heatmap(tmp_path, n=101)
    assert [p.name for p in paths] == ["fig4_heatmap.png", "fig4_heatmap.pdf"]
    import matplotlib.image

    assert np.std(matplotlib.image.imread(paths[0])) > 0.05
