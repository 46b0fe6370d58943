"""``REPRODUCTION.md``: the paper's claims judged under every reading run, each experiment's numbers beside the
paper's (under both readings of its tables' statistic), the figures, and why our numbers differ.

Everything is read back from the sweep directories written by :mod:`.study` (``<out>/<reading>/<sweep>``) and
the archive's parts (:mod:`.runs`), each sweep once;
tables come from :mod:`harness.report` with the preset's own settings (group key, metrics, control, reference),
claims from :mod:`.claims`, the discussion from :mod:`.discussion`.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd

from harness import report
from harness.config import compose
from harness.report.cells import MISSING, centre_spread, reference_cell
from harness.results.arms import value_text
from problems.bearing_only.paper.claims import RULE, Claim, experiment_claims
from problems.bearing_only.paper.discussion import discussion_section
from problems.bearing_only.paper.earlier import changes_section, load
from problems.bearing_only.paper.runs import StudyRuns

EXPERIMENTS = ("table2", "table3", "fig11", "table5", "table6")
#: which sweep directory an experiment reads (table6 is reported from table5's sweep)
SWEEP_OF = {"table6": "table5"}
TITLES = {
    "table2": "Table 2: open-loop vs closed-loop bias compensation",
    "table3": "Table 3: fixed CBF rate delta (TCM selection)",
    "fig11": "Figure 11: initial heading theta0 (TCM selection)",
    "table5": "Table 5: optimizer comparison, localization error",
    "table6": "Table 6: optimizer comparison, front quality (GD, IGD)",
}
#: what decides each experiment's outcome, beyond the readings screened (docs/bearing_only.md has them all)
NOTES = {
    "table2": "The modes differ in the bearing the planner sees (closed: h - b_hat, open: h); the EKF input is "
    "a reading: raw h (the default) or the literal eq. 50 h - b_hat (literal reading), which double-counts the bias.",
    "table3": "delta enters only the CBF constraint and only loosens it; a fixed delta removes it from the search; "
    "TCM (CRITIC + TOPSIS) selection at every step, as in the paper's sec. 5.3.",
    "fig11": "lambda = wrap(alpha - theta); positive lambda and turn rate mean a counter-clockwise orbit. At 45 deg the "
    "UAV starts pointing at the target (lambda = 0).",
    "table5": "Every optimizer gets the same per-step problem, evaluation budget (1100 per step), decision rule and "
    "measurement noise (paired seeds).",
    "table6": "GD and IGD in Van Veldhuizen's form, sqrt(sum d^2)/n, against a dense-grid reference front of each "
    "scored step problem, averaged over the scored steps.",
}


def preset_report(name: str) -> dict:
    """The ``report`` settings of the preset ``name``, as the composed config has them."""
    from omegaconf import OmegaConf

    return OmegaConf.to_container(compose([f"+experiment={name}"]).report)


def _arm_cell(rows: pd.DataFrame, metric: str, stat: str) -> str:
    if metric not in rows.index:
        return MISSING
    row = rows.loc[metric]
    centre, spread = (row.get("mc_time"), row.get("mc_time_std")) if stat == "mc_time" else (row["mean"], row["std"])
    text = centre_spread(centre, spread)
    mark = str(row.get("mark") or "")
    return f"{text} {mark}" if mark and text != MISSING and stat == "mean" else text


def markdown_table(summary: pd.DataFrame, key: str, metrics: list[str]) -> str:
    """Arms as rows; per metric ours (mean (std) over runs, with the mark), ours as the Monte Carlo RMSE over
    time where the metric is an error curve's, and the paper's."""
    mc = [m for m in metrics if "mc_time" in summary and summary.loc[summary["metric"] == m, "mc_time"].notna().any()]
    paper = [m for m in metrics if "reference_mean" in summary
             and summary.loc[summary["metric"] == m, "reference_mean"].notna().any()]
    header = [key]
    for m in metrics:
        header += [f"{m} ours"] + ([f"{m} ours, MC over time"] if m in mc else []) + ([f"{m} paper"] if m in paper else [])
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for arm, rows in summary.groupby(key, sort=False):
        rows = rows.set_index("metric")
        cells = [value_text(arm)]
        for m in metrics:
            cells.append(_arm_cell(rows, m, "mean"))
            if m in mc:
                cells.append(_arm_cell(rows, m, "mc_time"))
            if m in paper:
                cells.append(reference_cell(rows.loc[m], "mean") if m in rows.index else MISSING)
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def experiment_section(name: str, runs: StudyRuns, readings: list[str]) -> tuple[str, dict[str, list[Claim]]]:
    out = Path(runs.out)
    sweep = SWEEP_OF.get(name, name)
    settings = preset_report(name)
    by, metrics = settings["by"], settings["metrics"]
    control = None if settings.get("control") is None else str(settings["control"])
    lines, claims = [f"## {TITLES[name]}", "", NOTES[name], ""], {}
    for reading in readings:
        records, ok = runs.ok(reading, sweep)
        lines += [f"### Reading `{reading}`", ""]
        if not len(ok):
            lines += [f"No records under `{reading}/{sweep}/`.", ""]
            continue
        try:
            summary = report.build_summary(records, by, metrics, control=control, reference=settings.get("reference"))
        except report.ReportError as err:  # a sweep still running: its control arm not reached yet
            held = ", ".join(f"{value_text(arm)}: {n}" for arm, n in ok.groupby(by[-1], sort=False).size().items())
            lines += [f"Not reported yet ({err}); runs so far (ok, per arm): {held}.", ""]
            continue
        (out / reading / name).mkdir(parents=True, exist_ok=True)
        report.write_tables(summary, out / reading / name)
        arms = ", ".join(f"{value_text(arm)}: {n}" for arm, n in ok.groupby(by[-1], sort=False).size().items())
        failed = sum(r["status"] != "ok" for r in records)
        lines += [f"Runs (ok, per arm): {arms}" + (f"; {failed} failed" if failed else "") + ".", ""]
        lines += [markdown_table(summary, by[-1], metrics), ""]
        claims[reading] = experiment_claims(name, ok, records)
        lines += [f"- **{c.verdict}**: {c.statement}. {c.evidence}." for c in claims[reading]] + [""]
        if reading == readings[0] and name != "table6":
            lines += _figures(runs.results(reading, sweep), out / "figures" / name, out)
    lines += [
        f"Cells: mean (std) over runs, and for error metrics the Monte Carlo RMSE over runs and time (its std over "
        f"time); marks against the control `{control or 'first arm'}`: `+` better, `-` worse, `=` no difference, "
        "by the paired signed-rank test, Holm-corrected, alpha 0.05, and only where the runs' A12 lies outside "
        "[0.44, 0.56] (docs/report.md).", "",
    ]
    return "\n".join(lines), claims


def _figures(results, target: Path, out: Path) -> list[str]:
    from harness.report import draw as plot

    paths = [p for p in plot.plot_records(results.records, results.settings, target, results.path.name)
             if p.suffix == ".png"]
    return [f"![{p.stem}]({p.relative_to(out)})" for p in paths] + [""]


def claims_table(claims: dict[str, dict[str, list[Claim]]], readings: list[str]) -> list[str]:
    """Claims as rows, readings as columns: the verdict in bold, then its evidence."""
    lines = ["| claim | " + " | ".join(f"reading `{r}`" for r in readings) + " |", "|---|" + "---|" * len(readings)]
    for name, by_reading in claims.items():
        statements = list(dict.fromkeys(c.statement for r in readings for c in by_reading.get(r, [])))
        for statement in statements:
            cells = []
            for reading in readings:
                match = [c for c in by_reading.get(reading, []) if c.statement == statement]
                cells.append(f"**{match[0].verdict}**: {match[0].evidence}" if match else "not run")
            lines.append(f"| {name}: {statement} | " + " | ".join(cells) + " |")
    return lines


def held(runs: StudyRuns, reading: str, directories: list[str]) -> tuple[list[str], float]:
    """What one reading's records hold, in one pass over them: per sweep directory, how many ``ok`` seeds each
    arm has per optimizer (``min-max`` over its arms), and the CPU minutes its ``ok`` jobs spent
    (``timings.cpu_s``): a resumed or partial run reports what it has, whatever else shared the machine."""
    lines, seconds = [], 0.0
    for directory in directories:
        found = runs.results(reading, directory)
        ok = [r for r in (found.records if found else []) if r.get("status") == "ok"]
        seconds += sum((r.get("timings") or {}).get("cpu_s") or 0.0 for r in ok)
        arms: dict[tuple, set] = {}
        for r in ok:
            arm = (r["optimizer"], *sorted(o for o in r.get("overrides", []) if not o.startswith("seed=")))
            arms.setdefault(arm, set()).add(r["seed"])
        by_optimizer: dict[str, list[int]] = {}
        for arm, seeds in arms.items():
            by_optimizer.setdefault(arm[0], []).append(len(seeds))
        counts = ", ".join(f"{name} {min(n)}" + (f"-{max(n)}" if max(n) != min(n) else "")
                           for name, n in by_optimizer.items())
        lines.append(f"{directory}: {counts or 'none'}")
    return lines, seconds / 60


def write_reproduction(out: Path, directories: list[str], timings: dict[str, float], settings: dict) -> Path:
    """Write ``out/REPRODUCTION.md`` (and the experiments' tables and figures under ``out``) from the sweeps of
    ``out``, and where it has none and ``settings["archive"]`` allows, from the archive's parts."""
    runs = StudyRuns(out, archive=settings.get("archive", True))
    readings = settings["readings"]
    names = [n for n in EXPERIMENTS if SWEEP_OF.get(n, n) in directories]
    sections, claims = [], {}
    for name in names:
        text, claims[name] = experiment_section(name, runs, readings)
        sections.append(text)
    minutes = {r: sum(v for k, v in timings.items() if k.startswith(f"{r}/")) / 60 for r in readings}
    holdings = {r: held(runs, r, directories) for r in readings}
    cpu = ", ".join(f"{r} {holdings[r][1]:.1f} min" for r in readings)
    archived = any(runs.from_archive(r, d) for r in readings for d in directories)
    if any(minutes.values()) and not archived:
        made = (f"{settings['jobs']} parallel jobs on {settings['machine']}; the sweeps took "
                + ", ".join(f"{r} {m:.1f} min" for r, m in minutes.items())
                + f" (total {sum(minutes.values()):.1f} min of wall time, with whatever else the machine ran); the "
                f"jobs' own CPU time, from their records: {cpu}.")
    else:
        made = ("runs read from the archive of published runs (`results/archive/`, docs/archive.md) where the run "
                f"folder has none; the jobs' own CPU time, from their records: {cpu}.")
    header = [
        "# Reproduction of Peng et al. (2024), Biomimetics 9(9) 510",
        "",
        "Made by `python -m harness.reproduce" + (" --smoke" if settings["smoke"] else "") + "`: every arm "
        f"at the same evaluations per step, under the readings {', '.join(f'`{r}`' for r in readings)}; overrides "
        f"{settings['extra'] or 'none'}; " + made,
        "",
        "Seeds per arm, as the records hold them:",
        "",
        *[f"- `{r}`: " + "; ".join(holdings[r][0]) for r in readings],
        "",
        "Readings (docs/bearing_only.md lists every switch with the sentence it reads; docs/readings.md ranks them "
        "against the paper): `default` is the problem's defaults, the best consistent reading of the screening; "
        "`literal` is `conf/reading/literal.yaml`, everything as printed and the textbook where the paper is silent.",
        "",
        f"## The claims under each reading", "", f"Rule: a difference holds when it is {RULE}.", "",
        *claims_table(claims, readings), "",
        *changes_section(claims, readings, None if settings["smoke"] else load()),
    ]
    path = out / "REPRODUCTION.md"
    path.write_text("\n".join(header + [discussion_section(runs, readings)] + sections), encoding="utf-8")
    return path


def publish(out: Path, repo: Path) -> Path:
    """Copy ``REPRODUCTION.md`` to ``repo`` and its PNG figures to ``repo/docs/figures``, fixing the links."""
    target_figures = repo / "docs" / "figures"
    target_figures.mkdir(parents=True, exist_ok=True)
    text = (out / "REPRODUCTION.md").read_text(encoding="utf-8")
    for png in sorted((out / "figures").rglob("*.png")):
        name = f"{png.parent.name}-{png.name}"
        shutil.copy2(png, target_figures / name)
        text = text.replace(str(png.relative_to(out)), f"docs/figures/{name}")
    destination = repo / "REPRODUCTION.md"
    destination.write_text(text, encoding="utf-8")
    return destination
