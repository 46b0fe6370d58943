"""The paper's Figure 4: the inverse condition number ``c = 1 / cond(O)`` over R/V and the separation angle.

``python -m problems.bearing_only.paper.heatmap [--out DIR] [--formats png pdf]`` writes ``fig4_heatmap.<format>``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from harness.report.figures import DEFAULT_FORMATS, new_figure, save
from problems.bearing_only.observability import condition_number


#: R/V and lambda grids of Figure 4: (a) the paper's view, linear R/V around 1; (b) log R/V up to the values
#: of an episode (R from R_safe = 50 m to about 700 m, V from 5 to 30 m/s: R/V from 1.7 to 140)
HEATMAP_RV_LINEAR = (0.0, 5.0)
HEATMAP_RV_LOG = (0.01, 1000.0)
HEATMAP_EPISODE_RV = (50.0 / 30.0, 700.0 / 5.0)


def inverse_condition(range_over_speed, separation_deg) -> np.ndarray:
    """``c = 1 / cond(O)`` at ``R/V`` and ``lambda`` (deg); cond depends on R and V only through R/V, so this is
    :func:`~problems.bearing_only.observability.condition_number` at ``V = 1``; 0 where O is singular."""
    rv = np.asarray(range_over_speed, dtype=float)
    cond = condition_number(rv, np.deg2rad(np.asarray(separation_deg, dtype=float)), 1.0)
    with np.errstate(divide="ignore"):
        return np.where(np.isfinite(cond), 1.0 / cond, 0.0)


def draw_heatmap(out_dir: Path, n: int = 401, formats=DEFAULT_FORMATS) -> list[Path]:
    """Figure 4 into ``out_dir/fig4_heatmap.<format>``: (a) linear R/V in [0, 5], (b) logarithmic R/V with the
    band of an episode marked; contours at c = 0.1, 0.25, 0.5, 0.75."""
    lam = np.linspace(-180.0, 180.0, n)
    grids = (
        np.linspace(*HEATMAP_RV_LINEAR, n)[1:],
        np.geomspace(*HEATMAP_RV_LOG, n),
    )
    fig = new_figure(figsize=(13, 5.2), layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, rv, log, title in zip(axes, grids, (False, True), ("(a) R/V from 0 to 5", "(b) R/V on a log axis")):
        c = inverse_condition(rv[None, :], lam[:, None])
        mesh = ax.pcolormesh(rv, lam, c, cmap="viridis", vmin=0.0, vmax=1.0, shading="auto", rasterized=True)
        lines = ax.contour(rv, lam, c, levels=[0.1, 0.25, 0.5, 0.75], colors="w", linewidths=0.6)
        ax.clabel(lines, fontsize=7, fmt="%g")
        ax.plot([1.0, 1.0], [90.0, -90.0], "r+", ms=10, mew=1.5, ls="none", label="c = 1: R/V = 1, lambda = +-90 deg")
        if log:
            ax.set_xscale("log")
            for x in HEATMAP_EPISODE_RV:
                ax.axvline(x, color="w", ls="--", lw=1.0)
            ax.text(np.sqrt(np.prod(HEATMAP_EPISODE_RV)), 0, "R/V of an episode\n(R 50-700 m,\nV 5-30 m/s)",
                    color="w", ha="center", va="center", fontsize=8)
        ax.set(xlabel="R / V (s)", ylabel="separation angle lambda (deg)", title=title, yticks=range(-180, 181, 45))
        ax.legend(fontsize=8, loc="lower right")
    fig.colorbar(mesh, ax=axes, label="c = 1 / cond(O)", shrink=0.9, pad=0.015)
    fig.suptitle("Figure 4: inverse condition number of the observability matrix O (closed form, eq. 30 with the "
                 "square root)", fontsize=10)
    return save(fig, out_dir, "fig4_heatmap", formats)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m problems.bearing_only.paper.heatmap", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path.cwd(), help="where to write (default: the current directory)")
    parser.add_argument("--formats", nargs="+", choices=("png", "pdf", "svg"), default=list(DEFAULT_FORMATS))
    args = parser.parse_args(argv)
    for path in draw_heatmap(args.out, formats=tuple(args.formats)):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
