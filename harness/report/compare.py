"""Every arm against a control arm: paired and unpaired tests, Holm correction, effect sizes and marks.

Arms are told apart by the last grouping key; the other keys form strata (for example the problem), and an
arm is only compared with the control of its own stratum, run for run by seed. The tests are in
:mod:`harness.indicators.stats`; docs/report.md explains the choice.
"""

from __future__ import annotations

import pandas as pd

from harness.indicators import stats
from harness.results.arms import Arm, same_value, value_text
from harness.report.summary import ReportError, values

#: per arm and metric, against the control: the number of seed pairs, raw and Holm-adjusted p-values, the
#: effect sizes (unpaired and paired), the mark and the test that decided it
COMPARISONS = (
    "n_pairs", "p_rank_sum", "p_signed_rank", "p_rank_sum_holm", "p_signed_rank_holm", "a12", "a12_paired",
    "mark", "mark_test",
)
#: the effect size that says on which side of the control an arm lies, per deciding test
SIDE_EFFECT = {"signed_rank": "a12_paired", "rank_sum": "a12"}
TEST_DESCRIPTIONS = {
    "signed_rank": "two-sided Wilcoxon signed-rank test on the runs paired by seed",
    "rank_sum": "two-sided Wilcoxon rank-sum test",
}


def _stratum(arm: Arm) -> tuple:
    # as text, so that NaN key values compare equal
    return tuple(map(value_text, arm.values[:-1]))


def _names(arm: Arm) -> tuple[str, ...]:
    """What a control may be called: the arm's value of the last key, its label, its values joined by ``/``."""
    return (arm.values[-1], arm.label, "/".join(map(value_text, arm.values)))


def control_arms(arms: list[Arm], control: str | None) -> dict[tuple, int]:
    """The control of each stratum, as ``{stratum: arm index}``.

    ``control`` names an arm by the value of the last key (the control then exists in every stratum that has
    it) or one arm by its full label (then only in that arm's stratum); ``None`` picks the first arm's value.
    """
    if not arms:
        return {}
    if control is None:
        control = value_text(arms[0].values[-1])
    full = [i for i, arm in enumerate(arms) if any(same_value(n, control) for n in _names(arm)[1:])]
    chosen = full or [i for i, arm in enumerate(arms) if same_value(arm.values[-1], control)]
    if not chosen:
        names = ", ".join(dict.fromkeys(value_text(arm.values[-1]) for arm in arms))
        raise ReportError(f"--control {control}: no such arm (arms: {names})")
    strata: dict[tuple, int] = {}
    for i in chosen:
        strata.setdefault(_stratum(arms[i]), i)
    return strata


def _pairable(arm: Arm) -> bool:
    """Whether the arm's runs can be paired by seed: each seed at most once."""
    return len(set(map(str, arm.seeds))) == len(arm.seeds)


def compare_pair(table: pd.DataFrame, arm: Arm, control: Arm, metric: str, paired: bool) -> dict:
    """Arm against control on one metric: ``n_pairs``, ``p_rank_sum``, ``p_signed_rank``, ``a12`` and
    ``a12_paired`` (of the arm against the control; the paired ones NaN without pairs)."""
    ours, theirs = values(table, arm, metric), values(table, control, metric)
    result = {
        "p_rank_sum": stats.rank_sum(ours, theirs),
        "a12": stats.a12(ours, theirs),
        "n_pairs": 0,
        "p_signed_rank": float("nan"),
        "a12_paired": float("nan"),
    }
    if paired:
        by_seed = dict(zip(map(str, control.seeds), theirs))
        common = [(value, by_seed[str(seed)]) for seed, value in zip(arm.seeds, ours) if str(seed) in by_seed]
        a, b = stats.paired_finite([c[0] for c in common], [c[1] for c in common]) if common else ([], [])
        result["n_pairs"] = len(a)
        if len(a):
            result["p_signed_rank"] = stats.signed_rank(a, b)
            result["a12_paired"] = stats.paired_a12(a, b)
    return result


def compare_family(results: list[dict], direction: str | None, alpha: float, negligible: float = 0.0) -> list[dict]:
    """Holm-adjust the p-values of all arms compared with one control on one metric, and mark each arm.

    The signed-rank test decides the marks when every arm shares seeds with the control (the paired design
    of the sweeps); otherwise the rank-sum test decides for all of them, so one family uses one test. The
    side (better or worse) comes from the effect size that goes with the deciding test
    (:data:`SIDE_EFFECT`), so a mark never contradicts its test. With ``negligible > 0`` a significant
    difference with an unpaired A12 within ``0.5 +- negligible`` is marked ``=`` (practical significance).
    """
    for name in ("p_rank_sum", "p_signed_rank"):
        for result, adjusted in zip(results, stats.holm([r[name] for r in results])):
            result[f"{name}_holm"] = adjusted
    test = "signed_rank" if all(r["n_pairs"] > 0 for r in results) else "rank_sum"
    for result in results:
        result["mark_test"] = test
        result["mark"] = stats.mark(
            result[f"p_{test}_holm"], result[SIDE_EFFECT[test]], direction, alpha, result["a12"], negligible
        )
    return results


def compare_with_control(
    table: pd.DataFrame, arms: list[Arm], metrics: list[str], directions: dict[str, str | None],
    control: str | None = None, alpha: float = 0.05, negligible: float = 0.0,
) -> pd.DataFrame:
    """``control`` and :data:`COMPARISONS` for every arm and metric, in :func:`~harness.report.summary.describe`'s
    row order; the control's own rows and the strata without a control have empty comparisons. What the reader
    should know (runs that cannot be paired) is in ``attrs["notes"]``, one line each."""
    controls = control_arms(arms, control)
    notes = []
    unpairable = [arm.label for arm in arms if not _pairable(arm)]
    if unpairable:
        notes.append(
            f"seeds repeat within {', '.join(unpairable)}: runs are not paired, the rank-sum test decides "
            "the marks (add the key that varies to --by)"
        )
    compared: dict[tuple[int, str], dict] = {}
    for stratum, control_index in controls.items():
        members = [i for i, arm in enumerate(arms) if _stratum(arm) == stratum and i != control_index]
        control_arm = arms[control_index]
        for metric in metrics:
            results = [
                compare_pair(table, arms[i], control_arm, metric, _pairable(control_arm) and _pairable(arms[i]))
                for i in members
            ]
            results = compare_family(results, directions.get(metric), alpha, negligible)
            compared.update(((i, metric), r) for i, r in zip(members, results))
    rows = []
    for i, arm in enumerate(arms):
        control_index = controls.get(_stratum(arm))
        name = "" if control_index is None else value_text(arms[control_index].values[-1])
        rows.extend({"control": name, **compared.get((i, metric), {})} for metric in metrics)
    frame = pd.DataFrame(rows, columns=["control", *COMPARISONS])
    frame["n_pairs"] = frame["n_pairs"].astype("Int64")
    for column in ("mark", "mark_test"):
        frame[column] = frame[column].astype(object).where(frame[column].notna(), "")
    frame.attrs["notes"] = notes
    return frame


def rule_description(alpha: float, negligible: float) -> str:
    """The rule behind a mark, in words (for captions)."""
    rule = f"significant at $\\alpha = {alpha:g}$ after Holm correction across the arms compared with the control"
    if negligible > 0:
        low, high = 0.5 - negligible, 0.5 + negligible
        rule += (f", and not negligible: the Vargha-Delaney $A_{{12}}$ of the runs outside [{low:g}, {high:g}] "
                 "(a significant but negligible difference is marked $=$)")
    return rule


def test_description(summary: pd.DataFrame) -> str:
    """The test behind the marks of ``summary``, in words."""
    tests = set(summary.loc[summary["mark"] != "", "mark_test"]) if "mark" in summary.columns else set()
    text = TEST_DESCRIPTIONS["signed_rank" if "signed_rank" in tests else "rank_sum"]
    if tests == {"signed_rank", "rank_sum"}:
        text += " (the rank-sum test where an arm shares no seed with the control)"
    return text
