"""Validation of the optimizers on standard problems, at literature budgets and at the paper's, beside
published figures: writes ``docs/validation.md``.

Every run is one ``minimize`` call through the runner's measured wrapper, with the task's budget set on the
problem (``max_evals``), so every optimizer spends exactly the same evaluations. Problems: ZDT1, ZDT2, ZDT3
(30 variables) and three-objective DTLZ2 (12 variables), the sizes jMetal and the ZDT/DTLZ papers use.
Indicators, against the true fronts of :mod:`harness.indicators.standard_problems` (1000 points; 990 Das-Dennis points
for DTLZ2):

- ``IGD``: the mean distance from each true-front point to the obtained front (pymoo's and moocore's form);
- ``HV``: jMetal's form (``PISAHypervolume`` as its integration tests call it): objectives normalised by the
  true front's minimum and maximum, clipped into [0, 1] (jMetal's ``FrontUtils.getInvertedFront``), volume
  dominated up to the reference point (1, ..., 1); the true front's own HV is the largest possible.

The tolerances are set here, before any run, and the table shows failures as failures:

- :data:`LITERATURE_FLOORS`: pymoo's NSGA-II passes a published figure when its median HV over the seeds
  exceeds the figure's floor under the figure's own conditions (problem, budget, population 100);
- :data:`RELATIVE_TOLERANCE`: at the literature budget an optimizer passes a problem when its median IGD is at
  most twice NSGA-II's and its median HV at least 0.9 of NSGA-II's (NSGA-II is the yardstick because its
  published figures hold here);
- :data:`RANDOM_SEARCH_RATIO`: at the paper's budget an optimizer passes a problem when its median IGD is at
  most half that of uniform random search spending the same evaluations (the conformance suite's rule; NSGA-II
  at 1100 evaluations is too far from converged to be a yardstick there, and its ratio is shown only).

Run from the repository root::

    python benchmarks/validation_table.py                 # 10 seeds, writes docs/validation.md
    python benchmarks/validation_table.py --seeds 2 --out -   # a quick look, printed
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.api import MOProblem
from harness.indicators.dominance import nondominated_mask
from harness.running.measure import MeasuredOptimizer
from harness.indicators.metrics import hypervolume, igd_mean, normalise
from harness.indicators.standard_problems import standard_problem, true_front
from harness.testing import random_search_front
from optimizers.moaoa import MOAOA
from optimizers.mopso import MOPSO
from optimizers.ncmogwo import NCMOGWO
from optimizers.pymoo_adapter import PymooAlgorithm
from optimizers.sqp import SQP

REPO = Path(__file__).resolve().parent.parent

#: problem label -> (standard problem name, keyword arguments)
PROBLEMS = {
    "ZDT1": ("zdt1", {}),
    "ZDT2": ("zdt2", {}),
    "ZDT3": ("zdt3", {}),
    "DTLZ2 (3 obj.)": ("dtlz2", {"n_obj": 3}),
}
#: the arms, each at its defaults (the paper's parameters; pymoo's NSGA-II with population 100)
OPTIMIZERS = {
    "nsga2": lambda: PymooAlgorithm("nsga2"),
    "ncmogwo": NCMOGWO,
    "mopso": MOPSO,
    "moaoa": MOAOA,
    "sqp": SQP,
}
#: NCMOGWOA's archive at other settings, for the findings
NCMOGWO_VARIANTS = {
    "ncmogwo (grid 30, archive 50: the paper's)": NCMOGWO,
    "ncmogwo grid 10": lambda: NCMOGWO(n_grid=10),
    "ncmogwo archive 100": lambda: NCMOGWO(archive_size=100),
}
LITERATURE_BUDGET = 25_000  # population 100 x 250 generations (jMetal's NSGA-II, Deb et al. 2002)
PAPER_BUDGET = 1_100  # population 100 x (10 iterations + the initial population), Tables 1 and 4; docs/model.md

#: (where, problem label, evaluations, floor of jMetal's HV, what the figure's run does, external archive)
LITERATURE_FLOORS = [
    (
        "jMetal, `NSGAIIBuilderIT.java` (jmetal-component tests): `assertThat(hv).isGreaterThan(0.65)`",
        "ZDT1", 25_000, 0.65,
        "NSGA-II, population 100, SBX (0.9, 20), polynomial mutation (1/n, 20); its final population", False,
    ),
    (
        "jMetal, `NSGAIIBuilderIT.java`: `assertThat(hv).isGreaterThan(0.40)`",
        "DTLZ2 (3 obj.)", 50_000, 0.40,
        "NSGA-II as above; `BestSolutionsArchive`: 100 of all evaluated non-dominated solutions by distance-based "
        "subset selection", True,
    ),
]
#: figures of other algorithms shown for scale beside ours, not tested
CONTEXT_FIGURES = [
    (
        "jMetal, `SMPSOBuilderIT.java`: `assertThat(hv).isGreaterThan(0.35)`", "DTLZ2 (3 obj.)", 50_000, 0.35,
        "SMPSO (a PSO, not the Yarpiz MOPSO), swarm 100, the same archive; beside our MOPSO with it", "mopso",
    ),
]
RELATIVE_TOLERANCE = {"igd": 2.0, "hv": 0.9}
RANDOM_SEARCH_RATIO = 0.5
FINDING_BUDGETS = (1_100, 5_500, 25_000)  # 10, 50 and 250 iterations of 100


def jmetal_hv(F: np.ndarray, reference: np.ndarray) -> float:
    """jMetal's HV: normalised by the reference front's bounds, clipped into [0, 1], reference point 1."""
    ideal, nadir = reference.min(axis=0), reference.max(axis=0)
    clipped = np.clip(normalise(F, ideal, nadir), 0.0, 1.0)
    return hypervolume(clipped, np.ones(reference.shape[1]))


@dataclass
class Cell:
    """One optimizer on one problem at one budget, over the seeds."""

    igd: np.ndarray
    hv: np.ndarray
    size: np.ndarray
    extent: np.ndarray  # the front's narrowest objective extent over the true front's
    evals: np.ndarray

    @property
    def median_igd(self) -> float:
        return float(np.median(self.igd))

    @property
    def median_hv(self) -> float:
        return float(np.median(self.hv))


def _problem(label: str, budget: int):
    name, kwargs = PROBLEMS[label]
    problem = standard_problem(name, max_evals=budget, **kwargs)
    return problem, true_front(name, problem=problem)


class Recording(MOProblem):
    """A problem that keeps the objectives of every point evaluated (for an external archive)."""

    def __init__(self, problem: MOProblem):
        super().__init__(problem.n_var, problem.n_obj, problem.n_ieq, problem.xl, problem.xu, problem.max_evals)
        self.inner, self.seen = problem, []

    def evaluate(self, X):
        F, G = self.inner.evaluate(X)
        self.seen.append(F)
        return F, G


def best_solutions(F: np.ndarray, n: int) -> np.ndarray:
    """jMetal's ``BestSolutionsArchive`` reading: the non-dominated points of ``F``, thinned to ``n`` by
    distance-based subset selection (greedy: the point farthest from those chosen, on objectives normalised
    to the set's bounds), starting from the point best in the first objective."""
    F = F[nondominated_mask(F)]
    if len(F) <= n:
        return F
    scaled = normalise(F, F.min(axis=0), F.max(axis=0))
    chosen = [int(np.argmin(F[:, 0]))]
    nearest = np.linalg.norm(scaled - scaled[chosen[0]], axis=1)
    while len(chosen) < n:
        k = int(np.argmax(nearest))
        chosen.append(k)
        nearest = np.minimum(nearest, np.linalg.norm(scaled - scaled[k], axis=1))
    return F[chosen]


def run_cell(make, label: str, budget: int, seeds, archive: bool = False) -> Cell:
    problem, reference = _problem(label, budget)
    extent_true = np.ptp(reference, axis=0)
    rows = []
    for seed in seeds:
        recording = Recording(problem)
        measured = MeasuredOptimizer(make(), np.random.default_rng(seed))
        front = measured.minimize(recording)
        if measured.n_evals != budget:
            raise AssertionError(f"{make} spent {measured.n_evals} evaluations of a budget of {budget}")
        F = best_solutions(np.concatenate(recording.seen), 100) if archive else front.F
        rows.append((igd_mean(F, reference), jmetal_hv(F, reference), len(front),
                     float((np.ptp(F, axis=0) / extent_true).min()), measured.n_evals))
    return Cell(*(np.array(column, dtype=float) for column in zip(*rows)))


def random_search_igd(label: str, budget: int, seeds) -> float:
    problem, reference = _problem(label, budget)
    return float(np.median([igd_mean(random_search_front(problem, budget, seed), reference) for seed in seeds]))


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------------------------- tables
def literature_rows(seeds) -> list[str]:
    lines = [
        "| source and its test | problem | evaluations | what it ran | floor | ours: pymoo NSGA-II, median (min) HV | verdict |",
        "|---|---|---:|---|---:|---:|---|",
    ]
    for source, label, budget, floor, conditions, archive in LITERATURE_FLOORS:
        cell = run_cell(OPTIMIZERS["nsga2"], label, budget, seeds, archive)
        verdict = "pass" if cell.median_hv > floor else "**FAIL**"
        lines.append(
            f"| {source} | {label} | {budget:,} | {conditions} | > {floor} | {cell.median_hv:.4f} ({cell.hv.min():.4f}) | {verdict} |"
        )
    for source, label, budget, floor, conditions, ours in CONTEXT_FIGURES:
        cell = run_cell(OPTIMIZERS[ours], label, budget, seeds, archive=True)
        lines.append(
            f"| {source} | {label} | {budget:,} | {conditions} | > {floor} | {ours}: {cell.median_hv:.4f} ({cell.hv.min():.4f}) | for scale, not a test |"
        )
    return lines


def budget_table(budget: int, seeds, against_random: bool) -> tuple[list[str], dict]:
    """Rows of every optimizer on every problem at ``budget``, and the cells."""
    cells = {}
    for name, make in OPTIMIZERS.items():
        for label in PROBLEMS:
            start = time.perf_counter()
            cells[name, label] = cell = run_cell(make, label, budget, seeds)
            _log(f"{budget:6d} {name:8s} {label:15s} IGD {cell.median_igd:.4f} HV {cell.median_hv:.4f} "
                 f"({time.perf_counter() - start:.0f} s)")
    if against_random:
        header = "| optimizer | problem | IGD | HV | front size | IGD / random search's | IGD / NSGA-II's | verdict |"
    else:
        header = "| optimizer | problem | IGD | HV | front size | IGD / NSGA-II's | HV / NSGA-II's | verdict |"
    lines = [header, "|---|---|---:|---:|---:|---:|---:|---|"]
    random = {label: random_search_igd(label, budget, seeds) for label in PROBLEMS} if against_random else {}
    for (name, label), cell in cells.items():
        yardstick = cells["nsga2", label]
        igd_ratio = cell.median_igd / yardstick.median_igd
        hv_ratio = cell.median_hv / yardstick.median_hv if yardstick.median_hv > 0 else float("nan")
        if against_random:
            random_ratio = cell.median_igd / random[label]
            ok = random_ratio <= RANDOM_SEARCH_RATIO
            ratios = f"{random_ratio:.2f} | {igd_ratio:.2f}"
        else:
            ok = name == "nsga2" or (igd_ratio <= RELATIVE_TOLERANCE["igd"] and hv_ratio >= RELATIVE_TOLERANCE["hv"])
            ratios = f"{igd_ratio:.2f} | {hv_ratio:.2f}"
        verdict = "yardstick" if name == "nsga2" and not against_random else ("pass" if ok else "**FAIL**")
        lines.append(
            f"| {name} | {label} | {cell.median_igd:.4f} | {cell.median_hv:.4f} | {np.median(cell.size):.0f} | {ratios} | {verdict} |"
        )
    return lines, cells


def finding_rows(seeds) -> list[str]:
    lines = [
        "| NCMOGWOA | problem | " + " | ".join(f"{b // 100 - 1} iterations ({b:,}): IGD, extent, size" for b in FINDING_BUDGETS) + " |",
        "|---|---|" + "---|" * len(FINDING_BUDGETS),
    ]
    for variant, make in NCMOGWO_VARIANTS.items():
        for label in ("ZDT1", "ZDT2", "DTLZ2 (3 obj.)"):
            cells = [run_cell(make, label, budget, seeds) for budget in FINDING_BUDGETS]
            lines.append(
                f"| {variant} | {label} | "
                + " | ".join(f"{c.median_igd:.4f}, {np.median(c.extent):.0%}, {np.median(c.size):.0f}" for c in cells)
                + " |"
            )
    return lines


class _Watched:
    """A recording stand-in for ``GridArchive``: after the start and every update, the archive's size, its
    members per occupied cell and its extent in f1."""

    def __init__(self):
        self.sizes: list[int] = []
        self.occupancy: list[float] = []
        self.extent: list[float] = []

    def archive_class(self, base):
        watch = self

        class Recording(base):
            def start(self, X, Fc, F, G):
                super().start(X, Fc, F, G)
                watch.sizes.append(len(self.X))

            def update(self, X, Fc, F, G, rng):
                super().update(X, Fc, F, G, rng)
                watch.sizes.append(len(self.X))
                watch.occupancy.append(len(self.cells) / len(np.unique(self.cells)))
                watch.extent.append(float(np.ptp(self.F[:, 0])))

        return Recording


def _watched_runs(make, problem, seeds) -> list[_Watched]:
    """One watched NCMOGWOA run per seed (the archive class swapped for a recording one for the run)."""
    import optimizers.ncmogwo as ncmogwo_module

    base, watches = ncmogwo_module.GridArchive, []
    try:
        for seed in seeds:
            watch = _Watched()
            ncmogwo_module.GridArchive = watch.archive_class(base)
            MeasuredOptimizer(make(), np.random.default_rng(seed)).minimize(problem)
            watches.append(watch)
    finally:
        ncmogwo_module.GridArchive = base
    return watches


def cause_rows(seeds) -> list[str]:
    """Members per occupied cell and the archive's f1 extent along runs of 250 iterations on ZDT1."""
    lines = [
        "| archive settings | members per occupied cell (median over iterations) | f1 extent after 10, 50, 250 iterations |",
        "|---|---:|---|",
    ]
    problem, _ = _problem("ZDT1", LITERATURE_BUDGET)
    for variant, make in NCMOGWO_VARIANTS.items():
        watches = _watched_runs(make, problem, seeds)
        occupancy = np.median(np.concatenate([w.occupancy for w in watches]))
        at = np.median([[w.extent[9], w.extent[49], w.extent[-1]] for w in watches], axis=0)
        lines.append(f"| {variant} | {occupancy:.2f} | {at[0]:.2f}, {at[1]:.2f}, {at[2]:.2f} |")
    return lines


def collapse_rows(seeds) -> list[str]:
    """On ZDT2 with 10 and 30 variables (5500 evaluations): runs whose archive fell to one member, the
    iteration it first did (median), and runs that ended with one member."""
    lines = [
        "| archive settings | ZDT2 variables | runs whose archive fell to one member | first at iteration (median) | runs ending with one member |",
        "|---|---:|---:|---:|---:|",
    ]
    for variant, make in NCMOGWO_VARIANTS.items():
        for n_var in (10, 30):
            problem = standard_problem("zdt2", n_var=n_var, max_evals=5_500)
            watches = _watched_runs(make, problem, seeds)
            first = [next((i for i, size in enumerate(w.sizes) if size == 1), None) for w in watches]
            fell = [i for i in first if i is not None]
            ended = sum(w.sizes[-1] == 1 for w in watches)
            lines.append(f"| {variant} | {n_var} | {len(fell)} of {len(watches)} | "
                         f"{np.median(fell) if fell else float('nan'):.0f} | {ended} of {len(watches)} |")
    return lines


def _versions() -> str:
    import moocore
    import pymoo
    import scipy

    return f"numpy {np.__version__}, scipy {scipy.__version__}, pymoo {pymoo.__version__}, moocore {moocore.__version__}"


def render(sections: dict, n_seeds: int, command: str, minutes: float) -> str:
    return "\n".join([
        "# Validation of the optimizers on standard problems",
        "",
        "Made by (from the repository root), in about "
        f"{minutes:.0f} minutes on 2 shared cores:",
        "",
        "```",
        command,
        "```",
        "",
        f"{n_seeds} seeds (0..{n_seeds - 1}), one `minimize` call per seed through the runner's measured wrapper. The "
        "budget is the task's (`max_evals` on the problem): every optimizer spends exactly the same evaluations "
        "(the script stops if a run spends any other number). ZDT1-3 have 30 variables, DTLZ2 "
        "three objectives and 12 variables (jMetal's defaults). Each optimizer runs at its defaults (the paper's "
        "parameters, `conf/optimizer/*.yaml`; pymoo's NSGA-II with population 100 and pymoo's operators, SBX "
        "(0.9, eta 15) and polynomial mutation (eta 20)).",
        "",
        f"Indicators against the true fronts (1000 points; {sections['dtlz2_points']} Das-Dennis points on the sphere for DTLZ2): **IGD** "
        "is the mean distance from each true-front point to the obtained front (pymoo's and moocore's form; the "
        "paper's `sqrt(sum d^2) / n` is not used here); **HV** is jMetal's form as its integration tests compute "
        "it (`PISAHypervolume` after `NormalizeUtils.normalize` by the reference front's minimum and maximum): "
        "objectives normalised to the true front's bounds, clipped into [0, 1], volume up to the point (1, ..., 1). "
        "The true fronts' own HV, the most any front can have: "
        + ", ".join(f"{label} {hv:.4f}" for label, hv in sections["true_hv"].items()) + ".",
        "",
        "**Tolerances, set before the runs** (`benchmarks/validation_table.py`, `LITERATURE_FLOORS`, "
        "`RELATIVE_TOLERANCE`, `RANDOM_SEARCH_RATIO`): a published floor is met when our median HV exceeds it "
        "under its own conditions; at the literature budget an optimizer passes a problem when its median IGD is "
        f"at most {RELATIVE_TOLERANCE['igd']:g} times NSGA-II's and its median HV at least {RELATIVE_TOLERANCE['hv']:g} "
        "of NSGA-II's; at the paper's budget, when its median IGD is at most "
        f"{RANDOM_SEARCH_RATIO:g} times that of uniform random search spending the same evaluations. A failure is "
        "shown as **FAIL**.",
        "",
        "## Published figures beside ours",
        "",
        "jMetal's integration tests assert HV floors for its algorithms under stated conditions; these are the "
        "published figures we found with the metric's form stated. pymoo publishes no reference values for its "
        "NSGA-II (its tests pin bit-exact fronts of fixed seeds, not quality figures). The MOGWO paper "
        "(Mirjalili et al., *Expert Syst. Appl.* 47, 2016) compares MOGWO with MOEA/D and MOPSO on \"10 "
        "multi-objective benchmark problems\" (its abstract); we could not retrieve its result tables with the "
        "search tool, so no MOGWO figure is quoted here rather than one we cannot check.",
        "",
        *sections["literature"],
        "",
        f"## At the literature budget: {LITERATURE_BUDGET:,} evaluations (100 x 250 generations)",
        "",
        *sections["literature_budget"],
        "",
        f"## At the paper's budget: {PAPER_BUDGET:,} evaluations (100 x (10 + 1))",
        "",
        *sections["paper_budget"],
        "",
        "## Reading the tables",
        "",
        "pymoo's NSGA-II meets both of jMetal's published floors under their conditions, so it serves as the "
        "yardstick at the literature budget. There the IGD rule fails every archive of 50 against NSGA-II's "
        "front of 100: IGD measures a front's spacing as well as its distance, and 50 points cannot cover the "
        "true front as densely as 100. Read after the run (not a verdict, which stands as the stated rule gives "
        "it), the HV ratios separate two groups: MOPSO, MOAOA and SQP reach "
        f"{sections['hv_range']} of NSGA-II's HV on ZDT1-3, while NCMOGWOA (on every problem) and MOAOA on DTLZ2 "
        f"fall far short of it on HV too; SQP, with a front of about {sections['sqp_dtlz2_size']} points, passes "
        "DTLZ2. At the paper's budget NSGA-II does not reach half of random search's IGD on these 12- and "
        "30-variable problems (the ratio column), while the "
        "archive-based swarms and SQP pass the two-objective problems and fail three-objective DTLZ2.",
        "",
        "## Findings: NCMOGWOA's shrinking front and the ZDT2 collapse",
        "",
        "Two different things. Median over the seeds of the IGD, of the front's extent in its narrowest objective "
        "over the true front's, and of the front's size:",
        "",
        *sections["findings"],
        "",
        "**The shrinking front** (ZDT1, DTLZ2). At the paper's archive settings (grid 30 cells per objective, "
        "archive 50) the front gets narrower with more iterations; this is the reference logic at these "
        "parameters, not a bug of the port (a loop-for-loop port of the reference `MOGWO.m` does the same). With 50 members over 30 cells per objective nearly every occupied cell holds one member, so "
        "the deletion roulette (weight `n_c^gamma`, gamma 2) is nearly uniform and deletes the extreme members as "
        "readily as the crowded middle; the grid is rebuilt on the survivors after every deletion, so a lost end "
        "shrinks the grid with it. With grid 10 or archive 100 the cells are fuller, deletion falls on crowded "
        "cells, and ZDT1's front keeps most of its extent. Along runs of 250 iterations on ZDT1:",
        "",
        *sections["cause"],
        "",
        "On three-objective DTLZ2 all three settings narrow the front to a few per cent of the true front's "
        "extent by 250 iterations: grid 10 and archive 100 do not cure it there, and its cause is not "
        "established here.",
        "",
        "**The ZDT2 collapse** (30 variables). It does not depend on the grid or the archive: a wolf whose "
        "coordinates MOGWO's move pushes below the box is clipped to the lower bound, and on ZDT2 the point x = 0, "
        "(f1, f2) = (0, 1), dominates every point with f2 above 1, which on 30 variables is nearly the whole "
        "random pack (g is about 5.5). The archive falls to that one member, every wolf takes it as all three "
        "leaders, and a move anchored at a leader in the box's corner keeps the pack near it. On 10 variables the "
        "pack escapes again; on 30 it mostly does not. At 5500 evaluations:",
        "",
        *sections["collapse"],
        "",
        "`NCMOGWO.expected_failed_checks` declares the conformance checks `more_budget` and `spread` as expected "
        "failures at the paper's grid and archive (on 10-variable ZDT1, ZDT2 and two-objective DTLZ2, where "
        "the front shrinks); grid 10 and archive 100 pass them (`tests/test_optimizers.py`).",
        "",
        f"Versions: {_versions()}.",
        "",
    ])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--out", default=str(REPO / "docs" / "validation.md"), help="markdown file, or - to print")
    args = parser.parse_args(argv)
    seeds = range(args.seeds)
    start = time.perf_counter()
    sections = {
        "true_hv": {label: jmetal_hv(reference, reference) for label in PROBLEMS for reference in [_problem(label, 1)[1]]},
        "dtlz2_points": len(_problem("DTLZ2 (3 obj.)", 1)[1]),
        "literature": literature_rows(seeds),
        "literature_budget": None,
        "paper_budget": None,
        "findings": finding_rows(seeds),
        "cause": cause_rows(seeds),
        "collapse": collapse_rows(seeds),
    }
    sections["literature_budget"], cells = budget_table(LITERATURE_BUDGET, seeds, against_random=False)
    sections["paper_budget"], _ = budget_table(PAPER_BUDGET, seeds, against_random=True)
    zdt = [label for label in PROBLEMS if label.startswith("ZDT")]
    hv_ratios = [cells[name, label].median_hv / cells["nsga2", label].median_hv
                 for name in ("mopso", "moaoa", "sqp") for label in zdt]
    sections["hv_range"] = f"{min(hv_ratios):.2f}-{max(hv_ratios):.2f}"
    sections["sqp_dtlz2_size"] = f"{np.median(cells['sqp', 'DTLZ2 (3 obj.)'].size):.0f}"
    command = "python benchmarks/validation_table.py" + ("" if args.seeds == 10 else f" --seeds {args.seeds}")
    text = render(sections, args.seeds, command, (time.perf_counter() - start) / 60)
    if args.out == "-":
        print(text)
    else:
        Path(args.out).write_text(text)
        _log(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
