"""The anytime quality in the reports: the runs' ``anytime`` tables pooled per arm, their figure, table and
terminal lines (the scoring: :mod:`harness.indicators.anytime`; docs/anytime.md)."""

from __future__ import annotations

import numpy as np

from harness.indicators.anytime import FRACTIONS, INDICATORS, TABLE


# --------------------------------------------------------------------------------------------- arms
#: what :func:`arm_curves` gives per arm and checkpoint, per indicator: the median over the arm's runs of each
#: run's median over its calls, the quartiles over the runs of the same, and the median over the runs of each
#: run's own quartiles over its calls (the spread within a run)
ARM_STATISTICS = ("median", "q25_runs", "q75_runs", "q25_calls", "q75_calls")


def run_tables(records: list[dict]) -> list:
    """The ``anytime`` tables of ``records`` (a folder's or the archive's), those that have one."""
    from harness.results.records import run_table

    tables = [run_table(r, TABLE) for r in records]
    return [t for t in tables if t is not None]


def arm_curves(arms) -> "pd.DataFrame":
    """One row per arm and checkpoint: the arm's key values, ``fraction``, ``evals`` (median over runs),
    ``runs``, ``calls`` (summed over the runs) and per indicator the :data:`ARM_STATISTICS`
    (``hv_median``, ``hv_q25_runs``, ...); empty when no run of any arm has anytime data."""
    import pandas as pd

    rows = []
    keys = list(arms[0].keys) if arms else []
    for arm in arms:
        tables = [t for t in run_tables(arm.records) if len(t) == len(FRACTIONS)]
        if not tables:
            continue
        for i, fraction in enumerate(tables[0]["fraction"].to_numpy()):
            row = {**dict(zip(arm.keys, arm.values)), "arm": arm.label, "fraction": float(fraction),
                   "evals": float(np.median([t["evals"].iloc[i] for t in tables])), "runs": len(tables),
                   "calls": int(sum(t["calls"].iloc[i] for t in tables))}
            for indicator in INDICATORS:
                medians = np.array([t[f"{indicator}_median"].iloc[i] for t in tables], dtype=float)
                row[f"{indicator}_median"] = float(np.median(medians))
                row[f"{indicator}_q25_runs"], row[f"{indicator}_q75_runs"] = np.quantile(medians, [0.25, 0.75])
                row[f"{indicator}_q25_calls"] = float(np.median([t[f"{indicator}_q25"].iloc[i] for t in tables]))
                row[f"{indicator}_q75_calls"] = float(np.median([t[f"{indicator}_q75"].iloc[i] for t in tables]))
            rows.append(row)
    columns = [*keys, "arm", "fraction", "evals", "runs", "calls",
               *(f"{indicator}_{stat}" for indicator in INDICATORS for stat in ARM_STATISTICS)]
    return pd.DataFrame(rows, columns=columns)


INDICATOR_LABELS = {"hv": "HV ratio (higher is better)", "igd_plus": "normalised IGD+ (lower is better)"}


def draw_curves(arms, out_dir, settings: dict) -> list:
    """``sweep_anytime``: per indicator, each arm's median curve over the budget with the quartiles over its runs
    (band) and the median of the runs' quartiles over calls (dotted); nothing when no run has anytime data."""
    from harness.report.figures import DEFAULT_FORMATS, colors, new_figure, save, suptitle, title

    table = arm_curves(arms)
    if not len(table):
        return []
    arm_colors = dict(zip([a.label for a in arms], colors(len(arms))))
    fig = new_figure(figsize=(11.5, 4.3), layout="constrained")
    axes = fig.subplots(1, len(INDICATORS))
    for ax, indicator in zip(axes, INDICATORS):
        for label, rows in table.groupby("arm", sort=False):
            color = arm_colors.get(label, "k")
            x = rows["fraction"].to_numpy() * 100
            ax.plot(x, rows[f"{indicator}_median"], color=color, lw=1.4, marker="o", ms=3,
                    label=f"{label} ({int(rows['runs'].iloc[0])} runs, {int(rows['calls'].iloc[0])} calls)")
            ax.fill_between(x, rows[f"{indicator}_q25_runs"], rows[f"{indicator}_q75_runs"], color=color, alpha=0.2,
                            lw=0)
            for stat in ("q25_calls", "q75_calls"):
                ax.plot(x, rows[f"{indicator}_{stat}"], color=color, lw=0.8, ls=":")
        if indicator == "igd_plus" and (table[f"{indicator}_median"] > 0).all():
            ax.set_yscale("log")
        ax.set(xlabel="evaluations (% of the call's budget)", ylabel=INDICATOR_LABELS[indicator])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    what = ("Anytime quality within an optimizer call (line: median over runs of the median over calls; band: "
            "quartiles over runs; dotted: quartiles over calls)")
    suptitle(fig, title(settings, what, int(table.groupby("arm")["runs"].first().sum())))
    return save(fig, out_dir, "sweep_anytime", settings.get("formats", DEFAULT_FORMATS))


def arm_table(curves: "pd.DataFrame", at=(0.1, 0.5, 1.0)) -> "pd.DataFrame":
    """Per arm of :func:`arm_curves`: runs, calls, the median HV ratio and normalised IGD+ at the fractions ``at``
    and the median over runs of the per-run AUC metrics (those of the arm's records, where given)."""
    import pandas as pd

    rows = []
    for label, group in curves.groupby("arm", sort=False):
        row = {"arm": label, "runs": int(group["runs"].iloc[0]), "calls": int(group["calls"].iloc[0])}
        for indicator in INDICATORS:
            for fraction in at:
                value = group.loc[np.isclose(group["fraction"], fraction), f"{indicator}_median"]
                row[f"{indicator} at {fraction:.0%}"] = float(value.iloc[0]) if len(value) else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def to_text(curves: "pd.DataFrame") -> str:
    """The terminal's lines of :func:`arm_table`."""
    table = arm_table(curves)
    return ("Anytime quality within a call (medians over runs of the median over calls; HV ratio higher, "
            "normalised IGD+ lower is better):\n" + table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
