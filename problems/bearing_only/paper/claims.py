"""The paper's claims (sec. 5; docs/model.md, "The paper's experiments and claims"), each judged on our records:
holds, does not hold, or not judged.

Every verdict comes with its evidence: the arms' means, the paired Wilcoxon signed-rank p-value (runs paired by
seed, so every arm saw the same measurement noise) and the Vargha-Delaney A12 effect size (the probability that
a run of the first arm has the larger value; below 0.5 means it tends lower). The rule (:data:`RULE`): a
difference holds only when it is significant (p < 0.05) and not negligible (A12 outside [0.44, 0.56]), so that
many paired seeds cannot turn a centimetre into a verdict.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from harness.results.arms import same_value
from harness.indicators.stats import NEGLIGIBLE_A12, a12, holm, negligible, signed_rank

ALPHA = 0.05
RULE = (f"significant by the paired signed-rank test at alpha = {ALPHA:g} and not negligible "
        f"(A12 outside [{0.5 - NEGLIGIBLE_A12:g}, {0.5 + NEGLIGIBLE_A12:g}])")
PAPERS_FOUR = ["ncmogwo", "mopso", "moaoa", "sqp"]
#: the position error (m) under which a run's localization counts as converged, for the convergence claim: Figure 12
#: shows the error falling from tens of metres to centimetres; 1 m is where every arm's RMSE(t) curve flattens
SETTLED_M = 1.0


@dataclass
class Claim:
    experiment: str
    statement: str
    holds: bool | None
    evidence: str

    @property
    def verdict(self) -> str:
        return {True: "holds", False: "does not hold", None: "not judged"}[self.holds]


def _rows(table: pd.DataFrame, key: str, value) -> pd.DataFrame:
    return table[table[key].map(lambda v: same_value(v, value)).astype(bool)] if key in table else table.iloc[:0]


def _by_seed(table: pd.DataFrame, key: str, value, metric: str) -> pd.Series:
    return _rows(table, key, value).groupby("seed")[metric].mean()


def lower_than(table: pd.DataFrame, key: str, lower, higher, metric: str) -> tuple[bool | None, str]:
    """Is ``metric`` lower for ``key == lower`` than for ``key == higher``, significantly and not negligibly?"""
    a, b = _by_seed(table, key, lower, metric), _by_seed(table, key, higher, metric)
    seeds = a.index.intersection(b.index)
    if len(seeds) < 2:
        return None, f"too few paired runs ({len(seeds)})"
    a, b = a.loc[seeds].to_numpy(float), b.loc[seeds].to_numpy(float)
    p, effect = signed_rank(a, b), a12(a, b)
    holds = bool(np.nanmean(a) < np.nanmean(b) and p < ALPHA and not negligible(effect))
    evidence = (
        f"{metric}: {lower} {np.nanmean(a):.3g} vs {higher} {np.nanmean(b):.3g} (means over {len(seeds)} paired seeds); "
        f"signed-rank p = {p:.2g}, A12 = {effect:.2f}" + (" (negligible)" if negligible(effect) else "")
    )
    return holds, evidence


def lowest(table: pd.DataFrame, key: str, arm, metric: str, among: list) -> tuple[bool | None, str]:
    """Does ``arm`` have the lowest mean ``metric`` among ``among``, lower than each other arm by the rule?"""
    present = [other for other in among if len(_rows(table, key, other))]
    if arm not in present or len(present) < 2:
        return None, f"arms missing (have {', '.join(map(str, present))})"
    means = {other: float(np.nanmean(_by_seed(table, key, other, metric))) for other in present}
    verdicts, tests = [], []
    for other in present:
        if other != arm:
            holds, evidence = lower_than(table, key, arm, other, metric)
            verdicts.append(holds)
            # the test's part of the evidence (after the means), or why there is none (too few paired runs)
            tests.append(f"vs {other}: {evidence.split('; ', 1)[-1]}")
    ranking = ", ".join(f"{k} {v:.3g}" for k, v in sorted(means.items(), key=lambda kv: kv[1]))
    holds = None if None in verdicts else all(verdicts)
    return holds, f"{metric} means: {ranking}; {arm} " + "; ".join(tests)


def orbit_claims(table: pd.DataFrame) -> list[Claim]:
    """Figure 11: the orbit direction by initial heading, from the runs' last 10 s (tail metrics)."""
    claims = []
    for side, sign, name in (("< 45", 1, "counter-clockwise, lambda -> +90 deg"), ("> 45", -1, "clockwise, lambda -> -90 deg")):
        runs = table[(table["problem.theta0"] < 45) if sign > 0 else (table["problem.theta0"] > 45)]
        if runs.empty:
            claims.append(Claim("fig11", f"theta0 {side}: {name}", None, "no runs"))
            continue
        agree = (np.sign(runs["tail_separation_deg"]) == sign) & (np.sign(runs["tail_omega_deg"]) == sign)
        evidence = (
            f"{int(agree.sum())} of {len(runs)} runs end (last 10 s) with separation angle and turn rate of sign "
            f"{sign:+d}; mean final separation {runs['tail_separation_deg'].mean():+.1f} deg"
        )
        claims.append(Claim("fig11", f"theta0 {side}: {name}", bool(agree.mean() >= 0.9), evidence))
    at45, others = _rows(table, "problem.theta0", 45), table[~table["problem.theta0"].map(lambda v: same_value(v, 45))]
    if len(at45) and len(others):
        unobservable = float(at45["unobservable_steps"].median())
        worse = float(at45["pos_rmse"].median()) > float(others["pos_rmse"].median())
        evidence = (
            f"median unobservable steps at 45 deg: {unobservable:.0f} of {at45['n_steps'].median():.0f} (others "
            f"{others['unobservable_steps'].median():.0f}); median pos_rmse {at45['pos_rmse'].median():.3g} m vs "
            f"{others['pos_rmse'].median():.3g} m"
        )
        claims.append(Claim("fig11", "theta0 = 45 deg: unobservable", bool(unobservable > 0 and worse), evidence))
    return claims


def orbit_at_r_safe(table: pd.DataFrame) -> Claim:
    """Figure 8: the default run approaches R_safe and orbits there (closest approach and last 10 s within
    10 % of R_safe, in at least 90 % of the runs)."""
    runs = _rows(table, "optimizer", "ncmogwo")
    if runs.empty:
        return Claim("fig8", "the UAV approaches R_safe and orbits there", None, "no NCMOGWOA runs")
    r_safe = runs["problem.r_safe"].astype(float)
    inside = ((runs["min_range"] >= 0.9 * r_safe) & (runs["min_range"] <= 1.1 * r_safe)
              & (runs["tail_range_min"] >= 0.9 * r_safe) & (runs["tail_range_max"] <= 1.1 * r_safe))
    evidence = (f"{int(inside.sum())} of {len(runs)} NCMOGWOA runs have their closest approach and last 10 s within "
                f"10 % of R_safe = {r_safe.iloc[0]:g} m; median closest approach {runs['min_range'].median():.1f} m, "
                f"median last-10-s range {runs['tail_range_min'].median():.1f}-{runs['tail_range_max'].median():.1f} m")
    return Claim("fig8", "the UAV approaches R_safe and orbits there (Figure 8)", bool(inside.mean() >= 0.9), evidence)


def settle_time(trace: pd.DataFrame | None, threshold: float = SETTLED_M) -> float:
    """The time (s) from which a run's position error stays under ``threshold`` to the end of its episode; a run
    that never settles, or whose last step is not under it, counts as settling one step after its end (so its
    paired comparisons rank it last: a censored value, not a number of seconds); NaN without a trace."""
    if trace is None or "pos_err" not in trace or "t" not in trace:
        return float("nan")
    t, error = trace["t"].to_numpy(float), trace["pos_err"].to_numpy(float)
    if not len(t):
        return float("nan")
    above = np.nonzero(~(error < threshold))[0]
    if not len(above):
        return float(t[0])
    step = float(t[1] - t[0]) if len(t) > 1 else 0.0
    return float(t[above[-1] + 1]) if above[-1] + 1 < len(t) else float(t[-1] + step)


def with_settle_times(records: list[dict], table: pd.DataFrame) -> pd.DataFrame:
    """``table`` (the ok rows of ``records_table(records)``) with ``settle_s``: each run's :func:`settle_time`,
    from its trace (a run folder's or the archive's)."""
    from harness.results.records import run_table

    by_run = {(r.get("config_hash"), r.get("seed")): r for r in records if r.get("status") == "ok"}
    if not len(table) or "config_hash" not in table:
        return table.assign(settle_s=np.nan)
    times = [settle_time(run_table(by_run[key], "trace", ("t", "pos_err"))) if key in by_run else np.nan
             for key in zip(table["config_hash"], table["seed"])]
    return table.assign(settle_s=times)


def convergence_claim(table: pd.DataFrame) -> Claim:
    """Sec. 5.5's "the proposed NCMOGWOA converged more rapidly", read as the localization error's convergence
    over the flight (Figure 12): NCMOGWOA's error settles under :data:`SETTLED_M` first."""
    statement = (f"NCMOGWOA's localization converges first: its position error stays under {SETTLED_M:g} m from "
                 "the earliest time of the paper's four optimizers (sec. 5.5, Figure 12)")
    if "settle_s" not in table:
        return Claim("table5", statement, None, "no traces to time the convergence on")
    holds, evidence = lowest(table, "optimizer", "ncmogwo", "settle_s", PAPERS_FOUR)
    return Claim("table5", statement, holds, evidence.replace("settle_s means", "time to stay under "
                                                              f"{SETTLED_M:g} m (s), means"))


#: the anytime metrics (harness.anytime) a step's convergence is judged on, and which way is better
ANYTIME_AUC = {"anytime_igd_plus_auc": ("min", "normalised IGD+"), "anytime_hv_auc": ("max", "HV ratio")}


def faster_within_step(table: pd.DataFrame, metric: str, arm: str = "ncmogwo", among=PAPERS_FOUR) -> tuple[bool | None, str]:
    """Does ``arm`` converge faster within a control step than every other arm of ``among`` that has anytime
    data: a better area under the anytime curve of ``metric`` (:data:`ANYTIME_AUC`) over the step's budget, on
    seeds paired between the two arms, by the paired signed-rank test Holm-corrected over the compared arms and
    with the unpaired A12 outside the negligible band? Not judged without anytime data (runs recorded before it)."""
    direction, _ = ANYTIME_AUC[metric]
    values = table[metric] if metric in table else pd.Series(np.nan, index=table.index)
    with_data = table[np.isfinite(pd.to_numeric(values, errors="coerce"))]
    present = [other for other in among if len(_rows(table, "optimizer", other))]
    scored = [other for other in present if len(_rows(with_data, "optimizer", other))]
    lacking = [other for other in present if other not in scored]
    missing = f"; no anytime data for {', '.join(lacking)} (runs recorded before it)" if lacking else ""
    if arm not in scored or len(scored) < 2:
        return None, (f"the records hold no anytime data for {arm if arm not in scored else 'any other arm'}: the runs "
                      f"were recorded before the anytime quality was (rerun the arms to judge){missing}")
    mine = _by_seed(with_data, "optimizer", arm, metric)
    tests = []
    for other in scored:
        if other == arm:
            continue
        theirs = _by_seed(with_data, "optimizer", other, metric)
        seeds = mine.index.intersection(theirs.index)
        a, b = mine.loc[seeds].to_numpy(float), theirs.loc[seeds].to_numpy(float)
        p = signed_rank(a, b) if len(seeds) >= 2 else float("nan")
        tests.append((other, len(seeds), float(np.mean(a)) if len(a) else np.nan,
                      float(np.mean(b)) if len(b) else np.nan, p, a12(a, b)))
    adjusted = holm([t[4] for t in tests])
    verdicts, parts = [], []
    for (other, n, mean_a, mean_b, p, effect), p_holm in zip(tests, adjusted):
        better = mean_a < mean_b if direction == "min" else mean_a > mean_b
        if n < 2:
            verdicts.append(None)
            parts.append(f"vs {other}: too few paired runs ({n})")
            continue
        verdicts.append(bool(better and p_holm < ALPHA and not negligible(effect)))
        parts.append(f"vs {other}: {mean_a:.4g} vs {mean_b:.4g} over {n} paired seeds, Holm-adjusted signed-rank "
                     f"p = {p_holm:.2g}, A12 = {effect:.2f}" + (" (negligible)" if negligible(effect) else ""))
    holds = None if None in verdicts else all(verdicts)
    return holds, f"{metric} ({'lower' if direction == 'min' else 'higher'} is better): {arm} " + "; ".join(parts) + missing


def step_convergence_claims(table: pd.DataFrame) -> list[Claim]:
    """Sec. 5.5's "the proposed NCMOGWOA converged more rapidly", read as the optimizer's convergence within a
    control step: the anytime quality of its feasible non-dominated set at equal evaluations, summarised by the
    area under its curve over the step's budget (harness.anytime), against each of the paper's other optimizers."""
    claims = []
    for metric, (direction, label) in ANYTIME_AUC.items():
        statement = (f"NCMOGWOA converges faster within a control step: a {'lower' if direction == 'min' else 'higher'} "
                     f"area under its anytime {label} curve over the step's budget than each of the paper's other "
                     "optimizers (sec. 5.5)")
        holds, evidence = faster_within_step(table, metric)
        claims.append(Claim("table5", statement, holds, evidence))
    return claims


def experiment_claims(name: str, table: pd.DataFrame, records: list[dict] | None = None) -> list[Claim]:
    """The claims of one experiment, judged on its records table (``harness.results.records.records_table``, ok rows);
    ``records`` (the table's records) give the traces the convergence claim times."""
    if name == "table2":
        holds, evidence = lower_than(table, "problem.mode", "closed", "open", "pos_rmse")
        return [Claim(name, "closed loop has lower position error than open loop (11.67 vs 14.71 m)", holds, evidence)]
    if name == "table3":
        per_delta = [_by_seed(table, "problem.delta", d, "pos_rmse") for d in (0.06, 0.08, 0.10)]
        means = [float(np.nanmean(v)) if len(v) else float("nan") for v in per_delta]  # an arm not run: NaN
        ordered = bool(means[0] < means[1] < means[2])
        holds, evidence = lower_than(table, "problem.delta", 0.06, 0.10, "pos_rmse")
        evidence = f"means 0.06/0.08/0.10: {means[0]:.3g}/{means[1]:.3g}/{means[2]:.3g} m (ordered: {ordered}); " + evidence
        verdict = (holds and ordered) if holds is not None else None
        return [Claim(name, "smaller delta, lower position error (10.04, 10.86, 11.77 m)", verdict, evidence)]
    if name == "fig11":
        return orbit_claims(table)
    if name in ("table5", "table6"):
        metrics = ("pos_rmse", "bias_rmse_deg") if name == "table5" else ("gd", "igd")
        claims = [orbit_at_r_safe(table)] if name == "table5" else []
        for metric in metrics:
            holds, evidence = lowest(table, "optimizer", "ncmogwo", metric, PAPERS_FOUR)
            claims.append(Claim(name, f"NCMOGWOA has the lowest mean {metric} of the paper's four optimizers", holds, evidence))
        if name == "table5" and records is not None:
            claims.append(convergence_claim(with_settle_times(records, table)))
        if name == "table5":
            claims += step_convergence_claims(table)
        return claims
    raise KeyError(name)


#: the experiments judged on one sweep: table6 reads table5's sweep (the same runs, other metrics)
SAME_SWEEP = {"table5": ("table5", "table6"), "table6": ("table5", "table6")}


def folder_claims(records: list[dict], results_dir: Path) -> list[dict]:
    """The claims of the experiments whose runs a results folder holds (each record names its preset in its
    overrides, ``+experiment=NAME``), as the rows the framework shows (``BenchmarkProblem.claims``)."""
    from harness.results.records import records_table

    ok = [r for r in records if r.get("status") == "ok"]
    named = dict.fromkeys(
        o.split("=", 1)[1] for r in ok for o in r.get("overrides") or [] if o.lstrip("+").startswith("experiment=")
    )
    rows: dict[tuple[str, str], dict] = {}
    for preset in named:
        table = records_table([r for r in ok if f"+experiment={preset}" in (r.get("overrides") or [])])
        for name in SAME_SWEEP.get(preset, (preset,)):
            try:
                claims = experiment_claims(name, table, ok)
            except KeyError:  # a preset that is none of the paper's experiments
                continue
            for c in claims:
                rows.setdefault((c.experiment, c.statement), {
                    "experiment": c.experiment, "claim": c.statement, "verdict": c.verdict, "evidence": c.evidence,
                })
    return list(rows.values())
