"""A figure's title fits inside the figure: a long title over one narrow panel is wrapped, not cut at the edges
(as the one-arm trajectory figure's was in the HTML page)."""

from __future__ import annotations

from matplotlib.text import Text

from harness.report.figures import new_figure, suptitle

LONG = ("Trajectories (Fig. 10a, 11a); star: target; circles: R_safe (solid), R_switch (dashed); dot: start\n"
        "sweep table5_6, arms by optimizer, 100 ok runs")


def _title_extent(fig):
    fig.canvas.draw()
    (title,) = [t for t in fig.findobj(Text) if t.get_text() == fig.get_suptitle()]
    return title.get_window_extent(), fig.bbox


def test_a_long_title_over_a_narrow_figure_stays_inside_it():
    fig = new_figure(figsize=(3.9, 5.1), layout="constrained")
    fig.subplots()
    suptitle(fig, LONG)
    extent, box = _title_extent(fig)
    assert box.x0 <= extent.x0 and extent.x1 <= box.x1, (extent, box)
    assert fig.get_suptitle().count("\n") > LONG.count("\n")  # wrapped


def test_a_title_that_fits_is_left_as_it_is():
    fig = new_figure(figsize=(14, 5), layout="constrained")
    fig.subplots()
    suptitle(fig, LONG)
    assert fig.get_suptitle() == LONG
