"""``python -m harness --help``: what the harness runs, its config groups and their options, the common
overrides, multiruns, and the companion commands. Hydra's own page stays at ``--hydra-help``.

Cheap on purpose: it lists the groups through Hydra's config loader and imports no plugin and nothing of the
numerical stack beyond what ``import harness`` brings.
"""

from __future__ import annotations

import textwrap

from harness.config import groups_options

GROUPS = (
    ("problem", "the benchmark problem (default bearing_only: the UAV bearing-only localization loop)"),
    ("optimizer", "the optimizer plugin (default ncmogwo: NCMOGWOA of Peng et al. 2024)"),
    ("+experiment", "a preset sweep of the paper (run it with -m)"),
    ("+reading", "a preset of the problem's switches: one reading of the paper's ambiguities"),
    ("hydra/launcher", "where a sweep's jobs run (parallel needs the parallel extra, slurm the cluster extra)"),
)

OVERRIDES = (
    ("seed=3", "one integer, split into the problem's and the optimizer's random streams"),
    ("warm_start=true", "each optimizer call of a closed loop seeded with the previous call's front (docs/warm_start.md)"),
    ("optimizer.pop_size=50", "any key of the chosen plugin (a misspelled one is named, with the valid keys)"),
    ("problem.theta0=60", "the same for the problem"),
    ("-m 'seed=range(10)'", "a sweep: one job per value; -m may stand anywhere on the line"),
    ("hydra.sweep.dir=DIR", "where a sweep writes (rerunning into it skips finished jobs; resume=false forces)"),
    ("hydra.run.dir=DIR", "where a single run writes"),
    ("--config-dir DIR", "add your own config folder (DIR/optimizer/mine.yaml for optimizer=mine)"),
    ("progress=false plot=false", "no progress bar, no figures of a single run"),
    ("anytime=false", "no anytime quality of the optimizer calls (anytime.csv; docs/anytime.md)"),
)

#: the names ``problem=pymoo problem.name=NAME`` takes: pymoo's multi-objective problems, as the plugin reads them
#: from pymoo's registry (a static copy, so that --help imports no pymoo; tests/test_pymoo_suite.py checks it)
PYMOO_PROBLEMS = tuple("""
    bnh carside ctp1 ctp2 ctp3 ctp4 ctp5 ctp6 ctp7 ctp8 dascmop1 dascmop2 dascmop3 dascmop4 dascmop5
    dascmop6 dascmop7 dascmop8 dascmop9 modact mw1 mw2 mw3 mw4 mw5 mw6 mw7 mw8 mw9 mw10 mw11 mw12 mw13 mw14
    dtlz1^-1 dtlz1 dtlz2 dtlz3 dtlz4 dtlz5 dtlz6 dtlz7 convex_dtlz2 convex_dtlz4 sdtlz1 c1dtlz1 c1dtlz3
    c2dtlz2 c3dtlz1 c3dtlz4 dc1dtlz1 dc1dtlz3 dc2dtlz1 dc2dtlz3 dc3dtlz1 dc3dtlz3 kursawe osy srn tnk
    truss2d welded_beam zdt1 zdt2 zdt3 zdt4 zdt5 zdt6 wfg1 wfg2 wfg3 wfg4 wfg5 wfg6 wfg7 wfg8 wfg9 zcat1
    zcat2 zcat3 zcat4 zcat5 zcat6 zcat7 zcat8 zcat9 zcat10 zcat11 zcat12 zcat13 zcat14 zcat15 zcat16 zcat17
    zcat18 zcat19 zcat20
""".split())

COMPANIONS = (
    ("python -m harness.report DIR", "tables of any results folder (--html for a page, --all for every metric)"),
    ("python -m harness.plot DIR", "the figures the records' problem declares"),
    ("python -m harness.bench", "speed of the optimizers on a problem's benchmark steps"),
    ("python -m harness.reproduce", "the study the problem declares (the paper's experiments), then its report"),
)


def _rows(pairs, width: int) -> list[str]:
    return [f"  {left:<{width}}  {right}" for left, right in pairs]


def help_text() -> str:
    groups, listed = [], groups_options([group.lstrip("+") for group, _ in GROUPS])
    for group, what in GROUPS:
        options = listed[group.lstrip("+")]
        groups.append((f"{group}=", f"{what}\n  {'':<18}  options: {', '.join(options) or 'none'}"))
    lines = [
        "python -m harness [group=option ...] [key=value ...] [-m]",
        "",
        "Runs a multi-objective optimizer on a benchmark problem and writes record.json (metrics, timings,",
        "config, versions) and the problem's tables and figures under results/; a sweep (-m) ends with a",
        "table of every arm against the control.",
        "",
        "Config groups:",
        *_rows(groups, 18),
        "",
        "pymoo's test problems (problem=pymoo problem.name=NAME [problem.n_obj=M], more keywords: +problem.KEY=V):",
        *textwrap.wrap(", ".join(PYMOO_PROBLEMS), 108, initial_indent="  ", subsequent_indent="  "),
        "",
        "Common overrides:",
        *_rows(OVERRIDES, 27),
        "",
        "Examples:",
        "  python -m harness                                    NCMOGWOA on the bearing-only loop, seed 0",
        "  python -m harness optimizer=nsga2 -m 'seed=range(10)'",
        "  python -m harness +experiment=table5 -m              Tables 5 and 6 of the paper",
        "  python -m harness problem=pymoo problem.name=wfg4 problem.n_obj=3 optimizer=nsga2 -m 'seed=range(3)'",
        "  python -m harness --cfg job optimizer=mopso          the composed config, nothing run",
        "",
        "Companion commands:",
        *_rows(COMPANIONS, 28),
        "",
        "Python: harness.run(optimizer, problem=..., seed=...) and harness.sweep(...) do the same from a script.",
        "Hydra's own help: python -m harness --hydra-help",
        "",
    ]
    return "\n".join(lines)
