"""Scores, ranks and writes the screening of the readings (:mod:`.screening`): ``readings.md`` and its figures.

A reading is *consistent* when the truth is a plausible draw from its prior: with ``x0 = random`` always (the
first estimate is drawn around the truth), with ``x0 = fixed`` when the true bias lies within 3 prior standard
deviations of the prior's mean (:func:`problems.bearing_only.readings.consistency`). With ``x0 = random`` the
prior's mean plays no part, so ``zero_deg`` and ``printed`` (the same P0) are the same system there. Its score is the numbers distance to the
paper under the better of the two statistic readings, plus one point for every behaviour criterion fully
missed (each criterion contributes ``1 - share``; Table 6's order ``(1 - tau) / 2``): lower is better, and a
reading that fails a behaviour outright pays as much as one whose numbers are a factor e off.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from harness.results.arms import group_records, value_text
from harness.results.records import read_records
from problems.bearing_only.paper import scores
from problems.bearing_only.readings import PRIORS, consistency

TRUE_BIAS_DEG = 3.0  # Table 1
BEHAVIOUR_2 = ("figure8", "figure11", "closed_beats_open", "delta_order")


def _median(records: list[dict], metric: str) -> float:
    values = np.array([r["metrics"].get(metric, np.nan) for r in records], dtype=float)
    return float(np.nanmedian(values)) if np.isfinite(values).any() else float("nan")


def _numbers(by_experiment: dict) -> dict:
    found = {s: scores.numbers_distance(by_experiment, s) for s in scores.STATISTIC_READINGS}
    best = min(found, key=lambda s: found[s][0] if np.isfinite(found[s][0]) else np.inf)
    return {**{f"numbers_{s}": d for s, (d, _) in found.items()}, "cells": found[best][1], "statistic": best,
            "numbers": found[best][0]}


def _consistent(values: dict) -> tuple[bool, float]:
    """(consistent, how many prior standard deviations the true bias lies from the first estimate's mean)."""
    if values.get("problem.x0") == "random":
        return True, 0.0
    sigma = consistency(PRIORS[values["problem.prior"]], TRUE_BIAS_DEG)
    return sigma <= 3.0, sigma


def rank_stage1(records: list[dict], keys: list[str]) -> list[dict]:
    """One row per reading of the default run, best (lowest score) first."""
    rows = []
    for arm in group_records(records, keys):
        values = dict(zip(arm.keys, arm.values))
        consistent, sigma = _consistent(values)
        row = {"reading": values, "consistent": consistent, "sigma": sigma, "runs": len(arm.records),
               **_numbers({"table5": arm.records}), "figure8": scores.figure8_share(arm.records)}
        for metric in ("pos_rmse", "bias_rmse_deg", "min_range", "tail_range_max", "chatter_v", "chatter_omega_deg"):
            row[metric] = _median(arm.records, metric)
        row["score"] = row["numbers"] + (1.0 - row["figure8"])
        rows.append(row)
    return sorted(rows, key=lambda row: (np.inf if np.isnan(row["score"]) else row["score"]))


def rank_stage2(readings: dict) -> list[dict]:
    """One row per reading run on every experiment: label -> (Reading, its stage-2 folder)."""
    rows = []
    for label, (reading, folder) in readings.items():
        runs = {name: read_records(folder / name) if (folder / name).exists() else [] for name in scores.EXPERIMENTS}
        runs["fig11"] = read_records(folder / "fig11") if (folder / "fig11").exists() else []
        ncmogwo = [r for r in runs["table5"] if r.get("optimizer") == "ncmogwo" and r["status"] == "ok"]
        consistent, sigma = _consistent(reading.values)
        row = {"label": label, "reading": reading.values, "consistent": consistent, "sigma": sigma,
               **_numbers({k: v for k, v in runs.items() if k in scores.EXPERIMENTS}),
               "figure8": scores.figure8_share(ncmogwo), "figure11": scores.figure11_share(runs["fig11"]),
               "closed_beats_open": scores.closed_beats_open(runs["table2"]),
               "delta_order": scores.delta_order(runs["table3"]), "table6_tau": scores.table6_tau(runs["table5"])}
        missed = [1.0 - row[k] for k in BEHAVIOUR_2 if np.isfinite(row[k])]
        tau = row["table6_tau"]
        row["score"] = row["numbers"] + sum(missed) + ((1.0 - tau) / 2 if np.isfinite(tau) else 0.0)
        rows.append(row)
    return sorted(rows, key=lambda row: (np.inf if np.isnan(row["score"]) else row["score"]))


def _short(values: dict) -> str:
    return ", ".join(f"{k.split('.', 1)[-1]}={value_text(v)}" for k, v in values.items())


def _f(value: float, digits: int = 2) -> str:
    return "--" if value is None or not np.isfinite(value) else f"{value:.{digits}f}"


def _stage1_table(rows: list[dict]) -> list[str]:
    keys = list(rows[0]["reading"]) if rows else []
    header = [k.split(".", 1)[-1] for k in keys] + [
        "prior sigma", "pos_rmse median (m)", "bias median (deg)", "numbers per_run", "numbers mc_time",
        "Fig. 8 share", "closest (m)", "chatter dV (m/s)", "chatter domega (deg/s)", "score"]
    lines = ["| rank | " + " | ".join(header) + " |", "|" + "---|" * (len(header) + 1)]
    for rank, row in enumerate(rows, 1):
        cells = [value_text(row["reading"][k]) for k in keys] + [
            _f(row["sigma"], 1) + ("" if row["consistent"] else " (inconsistent)"), _f(row["pos_rmse"], 1),
            _f(row["bias_rmse_deg"]), _f(row["numbers_per_run"]), _f(row["numbers_mc_time"]), _f(row["figure8"]),
            _f(row["min_range"], 0), _f(row["chatter_v"]), _f(row["chatter_omega_deg"]), _f(row["score"])]
        lines.append(f"| {rank} | " + " | ".join(cells) + " |")
    return lines


def _main_effects(rows: list[dict]) -> list[str]:
    keys = list(rows[0]["reading"]) if rows else []
    lines = ["| factor | reading | mean score | best score | mean Fig. 8 share |", "|---|---|---|---|---|"]
    for key in keys:
        for value in dict.fromkeys(row["reading"][key] for row in rows):
            part = [row for row in rows if row["reading"][key] == value and np.isfinite(row["score"])]
            if part:
                lines.append(f"| {key.split('.', 1)[-1]} | {value_text(value)} | {_f(np.mean([r['score'] for r in part]))} | "
                             f"{_f(min(r['score'] for r in part))} | {_f(np.mean([r['figure8'] for r in part]))} |")
    return lines


def _stage2_table(rows: list[dict]) -> list[str]:
    header = ["reading", "consistent", "numbers per_run", "numbers mc_time", "cells", "Fig. 8", "Fig. 11",
              "closed < open", "delta order", "Table 6 tau", "score"]
    lines = ["| rank | " + " | ".join(header) + " |", "|" + "---|" * (len(header) + 1)]
    for rank, row in enumerate(rows, 1):
        cells = [f"`{row['label']}`", "yes" if row["consistent"] else "no", _f(row["numbers_per_run"]),
                 _f(row["numbers_mc_time"]), str(row["cells"]), _f(row["figure8"]), _f(row["figure11"]),
                 _f(row["closed_beats_open"], 0), _f(row["delta_order"], 0), _f(row["table6_tau"]), _f(row["score"])]
        lines.append(f"| {rank} | " + " | ".join(cells) + " |")
    return lines


def draw_scores(stage1: list[dict], stage2: list[dict], out_dir: Path) -> list[Path]:
    from harness.report.figures import new_figure, save

    fig = new_figure(figsize=(12, 4.6), layout="constrained")
    a, b = fig.subplots(1, 2)
    for prior, marker in zip(PRIORS, "osD"):
        part = [r for r in stage1 if r["reading"]["problem.prior"] == prior]
        a.scatter([r["numbers"] for r in part], [r["figure8"] for r in part], marker=marker, alpha=0.7,
                  label=f"prior {prior}")
    a.set(xlabel="numbers: mean |ln(ours / paper)|, Table 5 NCMOGWOA (better statistic)",
          ylabel="Figure 8 share (approach and orbit at R_safe +- 10 %)", title="(a) stage 1: every reading")
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    labels = [r["label"] for r in stage2]
    b.barh(range(len(stage2)), [r["score"] for r in stage2], color=["C2" if r["consistent"] else "C3" for r in stage2])
    b.set_yticks(range(len(stage2)), labels, fontsize=7)
    b.invert_yaxis()
    b.set(xlabel="score (numbers + missed behaviour; lower is better)", title="(b) stage 2: every experiment")
    b.grid(alpha=0.3, axis="x")
    return save(fig, out_dir, "readings_scores")


def _share_by(rows: list[dict], key: str, metric: str) -> str:
    """``value: mean metric`` for every value of one factor of the stage-1 rows."""
    values = dict.fromkeys(row["reading"][key] for row in rows)
    return ", ".join(f"{value_text(v)}: {_f(np.nanmean([r[metric] for r in rows if r['reading'][key] == v]))}"
                     for v in values)


def findings(stage1: list[dict], stage2: list[dict]) -> list[str]:
    """What the scores say, as sentences computed from the rows (so that they follow any rerun)."""
    if not stage1:
        return []
    lines = ["## What the screening says", ""]
    horizon = "problem.horizon"
    if horizon in stage1[0]["reading"]:
        lines.append(f"- **Figure 8 needs a look-ahead.** Mean Fig. 8 share by horizon: {_share_by(stage1, horizon, 'figure8')}; "
                     f"closest approach (median over cells, m) by horizon: {_share_by(stage1, horizon, 'min_range')}.")
    both = [r for r in stage1 if np.isfinite(r["numbers_per_run"]) and np.isfinite(r["numbers_mc_time"])]
    if both:
        closer = sum(r["numbers_mc_time"] < r["numbers_per_run"] for r in both)
        lines.append(f"- **The tables' statistic.** `mc_time` is closer to the paper's numbers than `per_run` in "
                     f"{closer} of {len(both)} cells (median numbers distance {_f(np.median([r['numbers_mc_time'] for r in both]))} "
                     f"against {_f(np.median([r['numbers_per_run'] for r in both]))}).")
    consistent = [r for r in stage1 if r["consistent"] and np.isfinite(r["score"])]
    inconsistent = [r for r in stage1 if not r["consistent"] and np.isfinite(r["score"])]
    if consistent and inconsistent:
        lines.append(f"- **Consistent priors.** Best consistent cell: {_short(consistent[0]['reading'])} (score "
                     f"{_f(consistent[0]['score'])}); best inconsistent: {_short(inconsistent[0]['reading'])} "
                     f"(score {_f(inconsistent[0]['score'])}).")
    chatter = [r for r in stage1 if np.isfinite(r["chatter_v"])]
    if chatter:
        calm = min(chatter, key=lambda r: r["chatter_v"])
        lines.append(f"- **Control chatter** (median over runs of the mean |dV| and |d omega| per 0.1 s step): "
                     f"from {_f(min(r['chatter_v'] for r in chatter))} to {_f(max(r['chatter_v'] for r in chatter))} m/s "
                     f"and {_f(min(r['chatter_omega_deg'] for r in chatter))} to "
                     f"{_f(max(r['chatter_omega_deg'] for r in chatter))} deg/s over the cells; the calmest cell "
                     f"({_short(calm['reading'])}, {_f(calm['chatter_v'])} m/s, {_f(calm['chatter_omega_deg'])} deg/s) "
                     f"scores {_f(calm['score'])}. Mean |dV| by horizon: {_share_by(chatter, horizon, 'chatter_v')} m/s.")
    if stage2:
        lines.append(f"- **Every experiment.** Stage 2 ranks `{stage2[0]['label']}` first (score {_f(stage2[0]['score'])}); "
                     + "; ".join(f"`{r['label']}` {_f(r['score'])}" for r in stage2[1:]) + ".")
    if len(stage2) > 1:
        lines.append("- **What separates the first two.** " + _difference(stage2[0], stage2[1]))
    return lines + [""]


def _difference(first: dict, second: dict) -> str:
    """The score's parts on which the first two stage-2 readings differ, so a reader can weigh the verdict."""
    parts = [("numbers", "numbers")] + [(k, k.replace("_", " ")) for k in BEHAVIOUR_2] + [("table6_tau", "Table 6 tau")]
    differ = [f"{label} {_f(first[k])} against {_f(second[k])}" for k, label in parts
              if np.isfinite(first[k]) and np.isfinite(second[k]) and abs(first[k] - second[k]) > 1e-9]
    return (f"`{first['label']}` against `{second['label']}`: " + ("; ".join(differ) or "nothing") +
            " (numbers: lower is closer to the paper; a behaviour share of 1 is met in every run or test).")


def write_readings(out: Path, stage1, stage1b, stage2, settings: dict, timings: dict, smoke: bool) -> Path:
    figures = draw_scores(stage1, stage2, out / "figures") if stage1 else []
    minutes = {k.split("/")[0]: 0.0 for k in timings}
    for k, v in timings.items():
        minutes[k.split("/")[0]] += v / 60
    best = next((row for row in stage2 if row["consistent"]), None)
    lines = [
        "# The paper's readings, screened against its results",
        "",
        f"Made by `python -m harness.reproduce --readings{' --smoke' if smoke else ''}` ({settings['seeds']} seeds a "
        f"stage-1 cell, {settings['stage2_seeds']} per stage-2 arm, SQP {settings['sqp_seeds']}); the sweeps' wall "
        "time, summed over the study processes that ran them (two processes into one folder each count theirs): "
        + ", ".join(f"{k} {v:.1f} min" for k, v in minutes.items()) + f" (total {sum(minutes.values()):.1f} min).",
        "",
        "Scores (`problems/bearing_only/paper/scores.py`): *numbers* is the mean |ln(ours / paper)| over the "
        "reported cells our runs cover (means and standard deviations; Tables 2, 3, 5), under each reading of the "
        "tables' statistic (`per_run`: mean and std over runs of each run's RMSE; `mc_time`: the Monte Carlo RMSE "
        "curve's RMS and std over time); *Fig. 8 share*: runs whose closest approach is within 10 % of R_safe and "
        "whose last 10 s stay inside R_safe +- 10 %; *Fig. 11*: runs orbiting in the paper's direction; *closed < "
        "open*, *delta order*: Tables 2 and 3's orders; *Table 6 tau*: Kendall's tau of our GD/IGD order of the "
        "four optimizers with the paper's. Score = numbers (better statistic) + the missed share of every "
        "behaviour (+ (1 - tau) / 2); lower is better. A prior is consistent when the true bias (3 deg) lies "
        "within 3 prior standard deviations of its mean.",
        "",
    ]
    if best:
        lines += [f"**Best consistent reading over every experiment:** `{best['label']}` (score {_f(best['score'])}, "
                  f"numbers {_f(best['numbers'])} under `{best['statistic']}`).", ""]
    lines += findings(stage1, stage2)
    lines += ["## Stage 1: every reading on the default run (NCMOGWOA, Table 5's settings)", ""]
    lines += _stage1_table(stage1) + ["", "Main effects (mean and best score of the cells with each reading):", ""]
    lines += _main_effects(stage1) + [""]
    if stage1b:
        lines += ["## Stage 1b: the literal EKF input (eq. 50) on the best consistent cells", ""]
        lines += _stage1_table(stage1b) + [""]
    lines += ["## Stage 2: every experiment under the best readings and the literal one", ""]
    lines += _stage2_table(stage2) + [""]
    lines += [f"![{p.stem}](figures/{p.name})" for p in figures] + [""]
    path = out / "readings.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def publish(out: Path, repo: Path) -> Path:
    """Copy ``readings.md`` to ``repo/docs`` and its figures to ``repo/docs/figures``."""
    target = repo / "docs" / "figures"
    target.mkdir(parents=True, exist_ok=True)
    for png in (out / "figures").glob("*.png"):
        shutil.copy2(png, target / png.name)
    destination = repo / "docs" / "readings.md"
    shutil.copy2(out / "readings.md", destination)
    return destination
