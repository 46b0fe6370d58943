"""Rankings across problems (``python -m harness.report DIR --ranks``): which arm is best over many problems.

One metric (default: the first headline metric with a declared direction), one arm key (default: the last
``--by`` key, ``optimizer``), one *block* per problem or per (problem, seed) pair:

- ``problem`` (default): on each problem, each arm's **mean** over its seeds is one value; the blocks are the
  problems, and the conclusion is about problems like these. A "problem" is the record's problem name plus
  every other config key that tells problems apart (``problem.n_obj``, ``problem.max_evals``, ...), found by
  :func:`harness.results.arms.varying_keys`, not named here;
- ``problem-seed``: every (problem, seed) pair is a block, the arms paired by seed (seed ``s`` gives every arm
  the same noise): more blocks, but the conclusion is about these problems and their seeds.

Only complete blocks count (every arm has a finite value); any left out are named in a note.

In each block the arms are ranked, 1 the best, by the metric's direction (ties share their mean rank). Then:

- the Friedman test that all arms have the same average rank: the chi-square statistic with the tie
  correction (the statistic :func:`scipy.stats.friedmanchisquare` computes; Demsar's example gives 9.28
  without the correction) and its Iman-Davenport F form, which Demsar (2006) recommends as less conservative;
- every pair of arms by the Wilcoxon signed-rank test on the blocks (:func:`harness.indicators.stats.signed_rank`, exact
  up to 50 blocks, ties included), Holm-corrected over the k(k-1)/2 pairs (:func:`harness.indicators.stats.holm`), as
  Benavoli et al. (2016) recommend instead of tests on the average ranks;
- the *cliques*: maximal runs of arms, neighbours in the order of their average ranks, no two of which differ
  significantly; the bars of the critical-difference (CD) diagram (``ranks_cd.png``, Demsar's style);
- with ``nemenyi``: the Nemenyi critical distance CD = q_alpha sqrt(k(k+1)/(6N)), q_alpha the studentized
  range's quantile over sqrt(2), drawn on the diagram and compared with each pair's rank difference;
- with ``rope``: the Bayesian signed-rank test of Benavoli et al. (2017) on each pair's block differences, a
  region of practical equivalence of +- ``rope`` in the metric's unit: P(A better), P(equivalent), P(B better),
  by Monte Carlo from a Dirichlet process with its prior pseudo-observation at 0 (weight 0.5), from a numpy
  Generator with a fixed seed (the same numbers every time). The test is baycomp's ``SignedRankTest``
  (Demsar, Benavoli and Corani) in vectorised numpy; ``tests/test_ranks.py`` checks it against baycomp.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from harness.results.arms import arm_label, config_row, value_text, varying_keys
from harness.results.records import atomic_write_csv
from harness.report.summary import ReportError, choose_metrics, directions, labels, units
from harness.indicators.stats import holm, paired_a12, signed_rank

BLOCKS = ("problem", "problem-seed")
#: a Bayesian probability above this decides a pair (Benavoli et al. 2017)
BAYES_DECIDES = 0.95
BAYES_SAMPLES = 50_000
BAYES_PRIOR = 0.5
BAYES_SEED = 0
CD_NAME = "ranks_cd"


@dataclass
class Ranking:
    """The rankings of ``arms`` over ``blocks`` on one metric (see the module's docstring)."""

    metric: str
    direction: str
    block: str
    #: the config keys that tell problems apart (and ``seed`` for ``problem-seed``): the blocks' columns
    block_keys: list[str]
    #: the arm keys (the arm key, and any of its own keys that split it further)
    arm_keys: list[str]
    #: one row per block, one column per arm (labels): the values ranked
    values: pd.DataFrame
    ranks: pd.DataFrame
    #: average rank per arm, best first
    average_ranks: pd.Series
    friedman: dict
    #: one row per pair of arms, a the better-ranked
    pairs: pd.DataFrame
    cliques: list[list[str]]
    alpha: float
    cd: float | None = None
    rope: float | None = None
    label: str = ""
    unit: str = ""
    notes: list[str] = field(default_factory=list)

    @property
    def n_blocks(self) -> int:
        return len(self.values)

    @property
    def k(self) -> int:
        return self.values.shape[1]


# --- the statistics, on plain arrays ---------------------------------------------------------------------------

def rank_blocks(values: np.ndarray, direction: str) -> np.ndarray:
    """Ranks within each row of ``values`` (blocks x arms): 1 the best by ``direction`` (``min``: the lowest),
    ties their mean rank."""
    from scipy.stats import rankdata

    values = np.asarray(values, dtype=float)
    return rankdata(values if direction == "min" else -values, axis=1)


def friedman(ranks: np.ndarray, tie_correction: bool = True) -> dict:
    """The Friedman test on ``ranks`` (blocks x arms, each row ranks 1..k): ``chi2`` (df k - 1) and its p-value,
    and the Iman-Davenport ``f`` (df k - 1 and (k - 1)(N - 1)) and its p-value. With ``tie_correction`` the
    chi-square is divided by 1 - sum(t^3 - t) / (N k (k^2 - 1)) over the groups of t tied ranks (as scipy's
    ``friedmanchisquare``); without it, it is Demsar's 12N/(k(k+1)) (sum R_j^2 - k(k+1)^2/4)."""
    from scipy import stats

    ranks = np.asarray(ranks, dtype=float)
    n, k = ranks.shape
    average = ranks.mean(axis=0)
    chi2 = 12 * n / (k * (k + 1)) * (np.sum(average**2) - k * (k + 1) ** 2 / 4)
    if tie_correction:
        ties = sum(float(np.sum(c**3 - c)) for c in (np.unique(row, return_counts=True)[1] for row in ranks))
        correction = 1 - ties / (n * k * (k * k - 1))
        chi2 = chi2 / correction if correction > 0 else 0.0  # every block all tied: no evidence
    chi2 = max(float(chi2), 0.0)
    df1, df2 = k - 1, (k - 1) * (n - 1)
    denominator = n * (k - 1) - chi2
    f = (n - 1) * chi2 / denominator if denominator > 1e-12 else math.inf
    p_f = float(stats.f.sf(f, df1, df2)) if math.isfinite(f) and df2 > 0 else (0.0 if df2 > 0 else math.nan)
    return {"chi2": chi2, "df": df1, "p": float(stats.chi2.sf(chi2, df1)), "f": float(f), "df1": df1, "df2": df2,
            "p_f": p_f}


def nemenyi_cd(k: int, n: int, alpha: float = 0.05) -> float:
    """Nemenyi's critical distance of average ranks, k arms over n blocks: q_alpha sqrt(k(k+1)/(6n)) with
    q_alpha the studentized range's 1 - alpha quantile (k groups, infinite df) over sqrt(2) (Demsar 2006:
    2.569 for k = 4 at 0.05, so CD 1.25 over 14 data sets)."""
    from scipy.stats import studentized_range

    q = studentized_range.ppf(1 - alpha, k, np.inf) / math.sqrt(2)
    return float(q * math.sqrt(k * (k + 1) / (6 * n)))


def bayes_signed_rank(a, b, rope: float, rng, n_samples: int = BAYES_SAMPLES,
                      prior: float = BAYES_PRIOR) -> tuple[float, float, float]:
    """The Bayesian signed-rank test (Benavoli et al. 2017) of paired ``a`` and ``b``: the posterior
    probabilities that a - b lies mostly below -rope, mostly within +- rope, mostly above rope, (P(left),
    P(rope), P(right)).

    A Dirichlet process on the differences z with a prior pseudo-observation z_0 = 0 of weight ``prior``: each
    of ``n_samples`` Monte Carlo draws weighs the observations w ~ Dirichlet(prior, 1, ..., 1) and gives
    theta_left, the weight w_i w_j of the Walsh averages (z_i + z_j) / 2 below -rope (a tie with the bound
    counting half), theta_right likewise above rope, theta_rope the rest; P(left) is the share of draws in which
    theta_left is the largest of the three, and so on. This is baycomp's ``SignedRankTest`` (its ``probs``),
    drawn from ``rng`` (a numpy Generator; a ``RandomState`` gives baycomp's own numbers)."""
    z = np.concatenate([[0.0], np.asarray(a, dtype=float) - np.asarray(b, dtype=float)])
    sums = z[:, None] + z[None, :]

    def heaviside(x, bound):
        return (x > bound) + 0.5 * (x == bound)

    below, above = heaviside(-sums, 2 * rope), heaviside(sums, 2 * rope)
    weights = np.full(len(z), 1.0)
    weights[0] = prior
    wins = np.zeros(3)
    chunk = max(1, min(n_samples, 2_000_000 // len(z)))  # bounded memory for many blocks
    for start in range(0, n_samples, chunk):
        w = rng.dirichlet(weights, min(chunk, n_samples - start))
        theta = np.empty((len(w), 3))
        theta[:, 0] = np.einsum("si,ij,sj->s", w, below, w, optimize=True)
        theta[:, 2] = np.einsum("si,ij,sj->s", w, above, w, optimize=True)
        theta[:, 1] = 1 - theta[:, 0] - theta[:, 2]
        wins += np.bincount(np.argmax(theta, axis=1), minlength=3)
    left, equivalent, right = wins / n_samples
    return float(left), float(equivalent), float(right)


def contiguous_cliques(order: list[str], differs: dict[frozenset, bool]) -> list[list[str]]:
    """The maximal runs of neighbours in ``order`` (arms by average rank) of two or more arms no two of which
    ``differs`` says differ: the bars of a CD diagram."""
    runs = []
    for i in range(len(order)):
        j = i
        while j + 1 < len(order) and not any(differs[frozenset((order[m], order[j + 1]))] for m in range(i, j + 1)):
            j += 1
        if j > i and not any(s <= i and j <= e for s, e in runs):
            runs.append((i, j))
    return [order[s:e + 1] for s, e in runs]


# --- from records ------------------------------------------------------------------------------------------------

def ranking_metric(records: list[dict], metrics: list[str] | None) -> str:
    """The metric to rank on: the first of ``metrics`` (each must exist) with a direction, else the first
    headline metric whose direction the problem declares."""
    chosen = choose_metrics(records, metrics)
    sense = directions(records, chosen)
    ranked = [m for m in chosen if sense[m] in ("min", "max")]
    if not ranked:
        raise ReportError(f"--ranks: no metric with a declared direction among {', '.join(chosen)} "
                          "(name one with --metrics)")
    return ranked[0]


def _keys(rows: list[dict], arm_key: str) -> tuple[list[str], list[str]]:
    """(arm keys, problem keys): the keys that tell the rows apart, the arm key's own (``optimizer.*``) with it."""
    chosen = [k for k in varying_keys(rows, [arm_key]) if k != arm_key]
    own = [k for k in chosen if k.startswith(f"{arm_key}.")]
    return [arm_key, *own], [k for k in chosen if k not in own] or ["problem"]


def build_ranking(
    records: list[dict], metric: str | None = None, arm_key: str = "optimizer", block: str = "problem",
    alpha: float = 0.05, nemenyi: bool = False, rope: float | None = None, seed: int = BAYES_SEED,
) -> Ranking:
    """The :class:`Ranking` of the ``ok`` records' arms (by ``arm_key``) on ``metric`` (default:
    :func:`ranking_metric`), blocked by ``block`` (``problem`` or ``problem-seed``). Raises
    :class:`~harness.report.summary.ReportError` (one line) when there is nothing to rank."""
    if block not in BLOCKS:
        raise ReportError(f"--block {block}: no such blocking unit (choose from {', '.join(BLOCKS)})")
    if rope is not None and not (math.isfinite(rope) and rope >= 0):
        raise ReportError(f"--rope {rope}: must be a finite width >= 0 in the metric's unit")
    ok = [r for r in records if r.get("status") == "ok"]
    if not ok:
        raise ReportError("--ranks: no ok records")
    metric = metric or ranking_metric(ok, None)
    direction = directions(ok, [metric])[metric]
    if direction not in ("min", "max"):
        raise ReportError(f"--ranks: metric {metric} declares no direction (min or max): nothing to rank by")
    rows = [config_row(r) for r in ok]
    if arm_key not in {k for row in rows for k in row}:
        raise ReportError(f"--ranks: no such arm key {arm_key} in the records")
    arm_keys, problem_keys = _keys(rows, arm_key)
    notes = []
    if len(arm_keys) > 1:
        notes.append(f"records of one {arm_key} differ in {', '.join(arm_keys[1:])}: each value is an arm of its own")
    block_keys = problem_keys + (["seed"] if block == "problem-seed" else [])
    table = pd.DataFrame([
        {"block": tuple(value_text(row.get(k)) for k in block_keys),
         "arm": arm_label(arm_keys, tuple(row.get(k) for k in arm_keys)),
         "value": _number((r.get("metrics") or {}).get(metric, (r.get("timings") or {}).get(metric)))}
        for r, row in zip(ok, rows)
    ])
    if block == "problem-seed":
        repeated = table.groupby(["block", "arm"]).size()
        if (repeated > 1).any():
            notes.append(f"{int((repeated > 1).sum())} (problem, seed, arm) cells hold more than one run: their mean "
                         "is the block's value")
    values = table.groupby(["block", "arm"], sort=False)["value"].mean().unstack("arm")
    arms = sorted(values.columns, key=_arm_order(ok, arm_keys))
    values = values[arms]
    complete = values.notna().all(axis=1)
    if not complete.all():
        left_out = [arm_label(block_keys, b) for b in values.index[~complete]]
        notes.append(f"{len(left_out)} block(s) without a value of every arm left out: {', '.join(left_out[:5])}"
                     + (", ..." if len(left_out) > 5 else ""))
    values = values[complete]
    if values.shape[1] < 2:
        raise ReportError(f"--ranks: {values.shape[1]} arm(s) of {arm_key}; ranking needs two or more")
    if len(values) < 2:
        raise ReportError(f"--ranks: {len(values)} complete block(s) of {block}; ranking needs two or more "
                          "(blocks spanning problems, or --block problem-seed)")
    values.index = pd.MultiIndex.from_tuples(list(values.index), names=block_keys)
    return rank_values(
        values.sort_index(), metric, direction, block=block, arm_keys=arm_keys, alpha=alpha, nemenyi=nemenyi,
        rope=rope, seed=seed, label=labels(ok, [metric])[metric], unit=units(ok, [metric])[metric], notes=notes,
    )


def rank_values(
    values: pd.DataFrame, metric: str, direction: str, *, block: str = "problem", arm_keys: list[str] | None = None,
    alpha: float = 0.05, nemenyi: bool = False, rope: float | None = None, seed: int = BAYES_SEED,
    label: str = "", unit: str = "", notes: list[str] | None = None,
) -> Ranking:
    """The :class:`Ranking` of a table of complete blocks: one row per block (its index names the blocking
    keys), one column per arm, the values of ``metric`` (better by ``direction``)."""
    ranks = pd.DataFrame(rank_blocks(values.to_numpy(), direction), index=values.index, columns=values.columns)
    average = ranks.mean().sort_values(kind="stable")
    order = list(average.index)
    pairs = _pairs(values, average, direction, alpha, rope, np.random.default_rng(seed))
    cd = nemenyi_cd(len(order), len(values), alpha) if nemenyi else None
    if cd is not None:
        pairs["beyond_cd"] = pairs["rank_difference"] > cd
    differs = {frozenset((a, b)): bool(s) for a, b, s in zip(pairs["a"], pairs["b"], pairs["significant"])}
    return Ranking(
        metric=metric, direction=direction, block=block, block_keys=[str(n) for n in values.index.names],
        arm_keys=list(arm_keys or ["arm"]), values=values, ranks=ranks, average_ranks=average,
        friedman=friedman(ranks.to_numpy()), pairs=pairs, cliques=contiguous_cliques(order, differs), alpha=alpha,
        cd=cd, rope=rope, label=label, unit=unit, notes=list(notes or []),
    )


def _number(value) -> float:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else np.nan


def _arm_order(records: list[dict], arm_keys: list[str]):
    """Arms in the order :func:`harness.results.arms.group_records` gives them (numerically, else by name)."""
    from harness.results.arms import group_records

    order = [arm.label for arm in group_records(records, arm_keys)]
    return lambda label: order.index(label) if label in order else len(order)


def _pairs(values: pd.DataFrame, average: pd.Series, direction: str, alpha: float, rope: float | None,
           rng: np.random.Generator) -> pd.DataFrame:
    """Every pair (a ranked above b), tested on the blocks: signed-rank, Holm over the pairs, and the Bayesian
    test with a ROPE."""
    order = list(average.index)
    rows = []
    for i, a in enumerate(order):
        for b in order[i + 1:]:
            x, y = values[a].to_numpy(), values[b].to_numpy()
            row = {"a": a, "b": b, "n_blocks": len(x), "rank_difference": float(average[b] - average[a]),
                   "p_signed_rank": signed_rank(x, y), "a12_paired": paired_a12(x, y)}
            if rope is not None:
                below, equivalent, above = bayes_signed_rank(x, y, rope, rng)
                better, worse = (below, above) if direction == "min" else (above, below)
                row.update(p_a_better=better, p_rope=equivalent, p_b_better=worse,
                           bayes=_verdict(better, equivalent, worse, a, b))
            rows.append(row)
    pairs = pd.DataFrame(rows)
    pairs["p_holm"] = holm(pairs["p_signed_rank"].to_numpy())
    pairs["significant"] = pairs["p_holm"] < alpha
    # which side: the effect that goes with the signed-rank test, read with the direction
    a_higher = pairs["a12_paired"] > 0.5
    a_better = a_higher == (direction == "max")
    pairs["better"] = np.where(pairs["significant"], np.where(a_better, pairs["a"], pairs["b"]), "")
    columns = ["a", "b", "n_blocks", "rank_difference", "p_signed_rank", "p_holm", "significant", "better",
               "a12_paired"]
    return pairs[columns + [c for c in pairs.columns if c not in columns]]


def _verdict(better: float, equivalent: float, worse: float, a: str, b: str) -> str:
    if better > BAYES_DECIDES:
        return f"{a} better"
    if worse > BAYES_DECIDES:
        return f"{b} better"
    if equivalent > BAYES_DECIDES:
        return "equivalent"
    return "undecided"


# --- text, tables, the diagram ---------------------------------------------------------------------------------

def _p(p: float) -> str:
    return "nan" if not np.isfinite(p) else f"{p:.2g}" if p < 0.001 else f"{p:.3f}"


def describe_unit(ranking: Ranking) -> str:
    """The blocking unit and how a block's value is made, in one sentence."""
    plain = ["problem"] if ranking.block == "problem" else ["problem", "seed"]
    keys = "" if ranking.block_keys == plain else f" ({' x '.join(ranking.block_keys)})"
    if ranking.block == "problem":
        return f"blocks: problems{keys}, each arm's mean {ranking.metric} over its seeds on the problem"
    return f"blocks: (problem, seed) pairs{keys}, the arms paired by seed"


def to_text(ranking: Ranking) -> str:
    """The rankings for the terminal: the blocking unit, N and k, the average ranks, Friedman, the CD, the pairs
    and the cliques."""
    f = ranking.friedman
    sense = "lower" if ranking.direction == "min" else "higher"
    width = max(map(len, ranking.average_ranks.index))
    lines = [
        f"Rankings across problems: {ranking.metric} ({sense} is better; rank 1 the best, ties share the mean rank)",
        f"{describe_unit(ranking)}: N = {ranking.n_blocks} blocks, k = {ranking.k} arms ({' '.join(ranking.arm_keys)})",
        "average rank:",
        *[f"  {arm:<{width}}  {rank:.3f}" for arm, rank in ranking.average_ranks.items()],
        f"Friedman chi2 = {f['chi2']:.3f} (df {f['df']}, tie-corrected), p = {_p(f['p'])}; "
        f"Iman-Davenport F = {f['f']:.3f} (df {f['df1']}, {f['df2']}), p = {_p(f['p_f'])}",
    ]
    if ranking.cd is not None:
        lines.append(f"Nemenyi critical distance CD = {ranking.cd:.3f} (alpha {ranking.alpha:g}, k {ranking.k}, "
                     f"N {ranking.n_blocks})")
    lines.append(f"pairs: two-sided Wilcoxon signed-rank test on the {ranking.n_blocks} blocks, Holm over "
                 f"{len(ranking.pairs)} pairs, * significant at alpha {ranking.alpha:g}"
                 + ("; > CD: the rank difference beyond Nemenyi's CD" if ranking.cd is not None else ""))
    if ranking.rope is not None:
        lines.append(f"Bayesian signed-rank test (Benavoli et al. 2017), ROPE +- {ranking.rope:g}"
                     f"{' ' + ranking.unit if ranking.unit else ''}: P(a better), P(rope), P(b better); a pair is "
                     f"decided where one exceeds {BAYES_DECIDES:g}")
    lines += _pairs_text(ranking).splitlines()
    lines.append("cliques (no significant difference within): " + cliques_text(ranking))
    return "\n".join(lines)


def cliques_text(ranking: Ranking) -> str:
    """``[a b]; [b c]``, or why there are none."""
    return "; ".join(f"[{' '.join(c)}]" for c in ranking.cliques) or "none (every neighbouring pair differs)"


def pairs_frame(ranking: Ranking) -> pd.DataFrame:
    """The pairwise table as shown (text and HTML): numbers formatted, the mark ``*`` where Holm rejects."""
    pairs = ranking.pairs
    shown = pd.DataFrame({
        "a": pairs["a"], "b": pairs["b"], "rank diff": pairs["rank_difference"].map("{:.3f}".format),
        "p": pairs["p_signed_rank"].map(_p), "p Holm": pairs["p_holm"].map(_p),
        "mark": np.where(pairs["significant"], "*", ""), "better": pairs["better"],
    })
    if "beyond_cd" in pairs:
        shown["> CD"] = np.where(pairs["beyond_cd"], "yes", "no")
    if "bayes" in pairs:
        shown["P(a better)"] = pairs["p_a_better"].map("{:.3f}".format)
        shown["P(rope)"] = pairs["p_rope"].map("{:.3f}".format)
        shown["P(b better)"] = pairs["p_b_better"].map("{:.3f}".format)
        shown["Bayes"] = pairs["bayes"]
    return shown


def _pairs_text(ranking: Ranking) -> str:
    return "\n".join(f"  {line}".rstrip() for line in pairs_frame(ranking).to_string(index=False).splitlines())


def ranks_frame(ranking: Ranking) -> pd.DataFrame:
    """``ranks.csv``: one row per arm, best first: its label, its average rank, its cliques, and what
    the ranking was made of and found (metric, blocking unit, N, k, Friedman, CD), repeated on every row."""
    f = ranking.friedman
    return pd.DataFrame([
        {"arm": arm, "metric": ranking.metric, "direction": ranking.direction, "block": ranking.block,
         "block_keys": " ".join(ranking.block_keys), "n_blocks": ranking.n_blocks, "k": ranking.k,
         "average_rank": rank, "position": i + 1,
         "cliques": ";".join(str(c + 1) for c, members in enumerate(ranking.cliques) if arm in members),
         "friedman_chi2": f["chi2"], "friedman_df": f["df"], "friedman_p": f["p"], "iman_davenport_f": f["f"],
         "iman_davenport_p": f["p_f"], "nemenyi_cd": ranking.cd, "alpha": ranking.alpha}
        for i, (arm, rank) in enumerate(ranking.average_ranks.items())
    ])


def cd_figure(ranking: Ranking):
    """The critical-difference diagram (Demsar 2006): an axis of average ranks, 1 (the best) on the left, each
    arm a tick joined to its name (the better half on the left, the rest on the right), a thick bar under each
    clique, and the Nemenyi CD as an interval over the axis where it was computed."""
    from harness.report.figures import new_figure, suptitle

    k = ranking.k
    average = ranking.average_ranks
    names = list(average.index)
    half = math.ceil(k / 2)
    n_cliques = len(ranking.cliques)
    width = 7.0 + 0.06 * max(map(len, names))
    # vertical layout in data units: the axis at 0, the cliques' bars under it, then the names, 0.55 a row
    rows_below = max(half, k - half)
    clique_space = 0.35 * n_cliques + 0.2
    top = 1.3 if ranking.cd is not None else 0.8
    bottom = -(clique_space + 0.55 * (rows_below + 0.5))
    fig = new_figure(figsize=(width, 1.1 + 0.42 * (top - bottom)), layout="constrained")
    ax = fig.subplots()
    ax.set_axis_off()
    lo, hi = 1, k
    margin = 0.12 * (hi - lo) + 0.9
    ax.set_xlim(lo - margin, hi + margin)
    ax.set_ylim(bottom, top)
    ax.plot([lo, hi], [0, 0], color="k", lw=1.2)
    for r in range(lo, hi + 1):
        ax.plot([r, r], [0, 0.12], color="k", lw=1.0)
        ax.text(r, 0.2, str(r), ha="center", va="bottom", fontsize=9)
    for r in np.arange(lo + 0.5, hi, 1.0):
        ax.plot([r, r], [0, 0.06], color="k", lw=0.7)
    for c, members in enumerate(ranking.cliques):
        y = -0.25 - 0.35 * c
        xs = [average[m] for m in members]
        ax.plot([min(xs) - 0.03, max(xs) + 0.03], [y, y], color="k", lw=3.2, solid_capstyle="round")
    for i, name in enumerate(names):
        left = i < half
        row = i if left else k - 1 - i
        y = -(clique_space + 0.55 * (row + 0.5))
        x = average[name]
        end = lo - 0.25 if left else hi + 0.25
        ax.plot([x, x, end], [0, y, y], color="0.25", lw=0.9)
        ax.plot([x], [0], marker="o", ms=3.5, color="k")
        label = f"{name} ({x:.2f})" if left else f"({x:.2f}) {name}"
        ax.text(end - 0.05 if left else end + 0.05, y, label, ha="right" if left else "left", va="center",
                fontsize=9)
    if ranking.cd is not None:
        y = 0.95
        ax.plot([lo, lo + ranking.cd], [y, y], color="k", lw=1.2)
        for x in (lo, lo + ranking.cd):
            ax.plot([x, x], [y - 0.07, y + 0.07], color="k", lw=1.2)
        ax.text(lo + ranking.cd / 2, y + 0.1, f"CD = {ranking.cd:.2f}", ha="center", va="bottom", fontsize=9)
    sense = "lower" if ranking.direction == "min" else "higher"
    suptitle(
        fig, f"Average ranks of {ranking.label or ranking.metric} ({sense} is better), {ranking.k} arms over "
        f"{ranking.n_blocks} {'problems' if ranking.block == 'problem' else '(problem, seed) blocks'}\n"
        f"Friedman p = {_p(ranking.friedman['p'])}; bars: no significant difference (Wilcoxon signed-rank, Holm, "
        f"alpha {ranking.alpha:g})" + ("; CD: Nemenyi" if ranking.cd is not None else ""),
        fontsize=9,
    )
    return fig


def cd_png(ranking: Ranking) -> bytes:
    """The CD diagram as PNG bytes (for a page)."""
    import io

    from harness.report.figures import DPI

    buffer = io.BytesIO()
    cd_figure(ranking).savefig(buffer, format="png", dpi=DPI["png"])
    return buffer.getvalue()


def write_ranks(ranking: Ranking, out_dir: Path) -> list[Path]:
    """Write ``ranks.csv`` (per arm), ``ranks_pairs.csv`` (per pair) and ``ranks_cd.png`` into ``out_dir``."""
    from harness.report.figures import save

    out_dir = Path(out_dir)
    written = [out_dir / "ranks.csv", out_dir / "ranks_pairs.csv"]
    atomic_write_csv(written[0], ranks_frame(ranking))
    atomic_write_csv(written[1], ranking.pairs)
    return written + save(cd_figure(ranking), out_dir, CD_NAME)


__all__ = [
    "BLOCKS", "Ranking", "bayes_signed_rank", "build_ranking", "cd_figure", "cd_png", "contiguous_cliques",
    "cliques_text", "describe_unit", "friedman", "nemenyi_cd", "pairs_frame", "rank_blocks", "rank_values",
    "ranking_metric", "ranks_frame", "to_text", "write_ranks",
]
