"""Rankings across problems (``python -m harness.report DIR --ranks``): the numbers against Demsar's (2006)
worked example, scipy's Friedman test, Demsar's table of Nemenyi's q and baycomp's Bayesian signed-rank test;
the blocks, directions and cliques on synthetic records; the command line end to end."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from harness.api import declarations
from harness.results.records import write_record
from harness.report import ranks
from harness.report.summary import ReportError
from problems.validation import ValidationProblem

# Demsar (2006), Table 6: AUC of four C4.5 variants on 14 data sets. The printed values are rounded: on voting
# C4.5+cf and C4.5+m+cf both print 0.975, but the table's ranks are 2 and 3, so C4.5+cf is given 0.97501.
DEMSAR_ARMS = ["C4.5", "C4.5+m", "C4.5+cf", "C4.5+m+cf"]
DEMSAR_AUC = np.array([
    [0.763, 0.768, 0.771, 0.798], [0.599, 0.591, 0.590, 0.569], [0.954, 0.971, 0.968, 0.967],
    [0.628, 0.661, 0.654, 0.657], [0.882, 0.888, 0.886, 0.898], [0.936, 0.931, 0.916, 0.931],
    [0.661, 0.668, 0.609, 0.685], [0.583, 0.583, 0.563, 0.625], [0.775, 0.838, 0.866, 0.875],
    [1.000, 1.000, 1.000, 1.000], [0.940, 0.962, 0.965, 0.962], [0.619, 0.666, 0.614, 0.669],
    [0.972, 0.981, 0.97501, 0.975], [0.957, 0.978, 0.946, 0.970],
])


@pytest.fixture(scope="module")
def demsar() -> ranks.Ranking:
    values = pd.DataFrame(DEMSAR_AUC, columns=DEMSAR_ARMS, index=pd.Index(range(14), name="data set"))
    return ranks.rank_values(values, "auc", "max", nemenyi=True)


def test_demsars_example_average_ranks_friedman_and_critical_distance(demsar):
    assert demsar.average_ranks[DEMSAR_ARMS].round(3).tolist() == [3.143, 2.000, 2.893, 1.964]
    plain = ranks.friedman(demsar.ranks.to_numpy(), tie_correction=False)
    assert round(plain["chi2"], 2) == 9.28 and round(plain["f"], 2) == 3.69  # Demsar's chi2_F and F_F
    assert (plain["df1"], plain["df2"]) == (3, 39)
    # with the tie correction (the default): scipy's own Friedman test on the same data
    scipy = stats.friedmanchisquare(*DEMSAR_AUC.T)
    assert demsar.friedman["chi2"] == pytest.approx(scipy.statistic)
    assert demsar.friedman["p"] == pytest.approx(scipy.pvalue)
    assert demsar.cd == pytest.approx(2.569 * math.sqrt(4 * 5 / (6 * 14)), abs=1e-3) and round(demsar.cd, 2) == 1.25


@pytest.mark.parametrize("k, q", [(2, 1.960), (3, 2.343), (4, 2.569), (5, 2.728), (6, 2.850), (10, 3.164)])
def test_nemenyi_q_is_demsars_table(k, q):
    q_alpha = ranks.nemenyi_cd(k, 6, 0.05) / math.sqrt(k * (k + 1) / 36)
    assert q_alpha == pytest.approx(q, abs=1e-3)  # the table's three decimals


def test_demsars_example_pairs_and_cliques(demsar):
    # only C4.5+m beats C4.5 after Holm; neighbours C4.5+cf and C4.5 are joined, as the three best are
    significant = demsar.pairs[demsar.pairs["significant"]]
    assert significant[["a", "b", "better"]].values.tolist() == [["C4.5+m", "C4.5", "C4.5+m"]]
    assert demsar.cliques == [["C4.5+m+cf", "C4.5+m", "C4.5+cf"], ["C4.5+cf", "C4.5"]]
    # Holm over the six pairs: the smallest p times 6
    assert demsar.pairs["p_holm"].min() == pytest.approx(6 * demsar.pairs["p_signed_rank"].min())


def test_cliques_are_maximal_runs_of_neighbours():
    differs = {frozenset(p): d for p, d in [(("a", "b"), False), (("b", "c"), False), (("a", "c"), True),
                                            (("c", "d"), True), (("b", "d"), True), (("a", "d"), True)]}
    assert ranks.contiguous_cliques(["a", "b", "c", "d"], differs) == [["a", "b"], ["b", "c"]]


def test_the_bayesian_signed_rank_test_is_baycomps():
    baycomp = pytest.importorskip("baycomp", reason="baycomp (pip install baycomp) checks the Bayesian test")
    rng = np.random.default_rng(1)
    a = rng.normal(size=12)
    b = a + rng.normal(0.05, 0.2, size=12)
    # baycomp's p_left is P(b - a < -rope): our P(right)
    theirs = baycomp.SignedRankTest.probs(a, b, rope=0.05, random_state=3, nsamples=20_000)[::-1]
    ours = ranks.bayes_signed_rank(a, b, 0.05, np.random.RandomState(3), n_samples=20_000)
    assert ours == pytest.approx(theirs, abs=1e-12)  # the same draws: the same numbers
    generator = ranks.bayes_signed_rank(a, b, 0.05, np.random.default_rng(0), n_samples=20_000)
    assert generator == ranks.bayes_signed_rank(a, b, 0.05, np.random.default_rng(0), n_samples=20_000)
    assert generator == pytest.approx(theirs, abs=0.02)  # other draws: within the Monte Carlo error
    assert sum(generator) == pytest.approx(1)


def test_the_bayesian_test_sees_equivalence_inside_a_wide_rope():
    a = np.linspace(0, 1, 10)
    left, rope, right = ranks.bayes_signed_rank(a, a + 0.001, 0.1, np.random.default_rng(0), n_samples=5000)
    assert rope > 0.95 and left < 0.05 and right < 0.05


# --- synthetic records: three problems (one of them in two sizes), three optimizers, five seeds ----------------

DECLARED = declarations(ValidationProblem("zdt1", n_front_points=2))
#: an arm's IGD is the problem's scale times its factor (good < mid < bad); HV the other way round except bad,
#: which has the highest HV everywhere (a max metric ranks it first)
FACTORS = {"good": 1.0, "mid": 1.5, "bad": 2.2}
HV = {"good": 0.5, "mid": 0.4, "bad": 0.9}


def _record(problem: str, optimizer: str, seed: int, scale: float, n_obj=None) -> dict:
    noise = 0.01 * ((seed * 7 + len(optimizer)) % 5)
    return {
        "problem": problem, "optimizer": optimizer, "seed": seed, "status": "ok", "error": None,
        "metrics": {"igd": scale * FACTORS[optimizer] + noise, "hv": HV[optimizer] - noise, "evals_per_call": 500.0},
        "config": {"seed": seed, "problem": {"name": problem, "n_obj": n_obj, "max_evals": 500},
                   "optimizer": {"pop_size": {"good": 10, "mid": 20, "bad": 30}[optimizer]}},
        "declarations": DECLARED,
    }


def _records(skip=()) -> list[dict]:
    problems = [("zdt1", 1.0, None), ("zdt2", 3.0, None), ("dtlz2", 0.2, 2), ("dtlz2", 0.5, 3)]
    return [_record(p, o, s, scale, n_obj) for p, scale, n_obj in problems for o in FACTORS for s in range(5)
            if (p, n_obj, o) not in skip]


def test_problems_are_blocks_told_apart_by_their_config_and_ranked_by_direction():
    ranking = ranks.build_ranking(_records())
    assert ranking.metric == "igd" and ranking.direction == "min"  # the first headline metric with a direction
    assert ranking.block_keys == ["problem", "problem.n_obj"] and ranking.n_blocks == 4  # dtlz2 twice
    assert ranking.average_ranks.to_dict() == {"good": 1.0, "mid": 2.0, "bad": 3.0}
    assert ranking.friedman["chi2"] == pytest.approx(8.0) and ranking.friedman["p"] == pytest.approx(math.exp(-4))
    # four blocks: the smallest two-sided signed-rank p is 0.125, nothing differs, one clique of all
    assert not ranking.pairs["significant"].any() and ranking.cliques == [["good", "mid", "bad"]]
    hv = ranks.build_ranking(_records(), "hv")
    assert hv.direction == "max" and list(hv.average_ranks.index) == ["bad", "good", "mid"]


def test_problem_seed_blocks_pair_the_seeds():
    ranking = ranks.build_ranking(_records(), block="problem-seed", nemenyi=True, rope=0.01)
    assert ranking.block_keys == ["problem", "problem.n_obj", "seed"] and ranking.n_blocks == 20
    n, k = 20, 3
    assert ranking.friedman["chi2"] == pytest.approx(n * (k - 1))  # the same order in every block
    assert ranking.friedman["p"] == pytest.approx(stats.chi2.sf(40, 2)) and ranking.friedman["p_f"] == 0.0
    assert ranking.pairs["significant"].all() and ranking.cliques == []
    assert ranking.pairs["better"].tolist() == ["good", "good", "mid"]
    assert (ranking.pairs["p_a_better"] > 0.95).all() and (ranking.pairs["bayes"].str.endswith("better")).all()
    assert ranking.cd == pytest.approx(ranks.nemenyi_cd(3, 20)) and ranking.pairs["beyond_cd"].tolist() == [
        True, True, True]


def test_an_incomplete_block_is_left_out_with_a_note():
    ranking = ranks.build_ranking(_records(skip={("zdt2", None, "mid")}))
    assert ranking.n_blocks == 3
    assert "1 block(s) without a value of every arm left out: zdt2, n_obj=None" in ranking.notes[0]


def test_nothing_to_rank_is_one_line():
    one_problem = [r for r in _records() if r["problem"] == "zdt1"]
    with pytest.raises(ReportError, match="1 complete block"):
        ranks.build_ranking(one_problem)
    with pytest.raises(ReportError, match="no metric with a declared direction among n_front"):
        ranks.build_ranking([{**r, "metrics": {"n_front": 1.0}} for r in _records()])


def test_the_command_line_prints_the_ranks_and_writes_the_diagram(tmp_path, cli):
    for i, record in enumerate(_records()):
        write_record(tmp_path / "runs" / f"job{i}", record)
    out = cli(str(tmp_path / "runs"), "--ranks", "--nemenyi", module="harness.report")
    assert out.returncode == 0, out.stderr
    assert "Rankings across problems: igd" in out.stdout and "N = 4 blocks, k = 3 arms" in out.stdout
    assert f"Friedman chi2 = 8.000 (df 2, tie-corrected), p = {math.exp(-4):.3f}" in out.stdout
    assert "Nemenyi critical distance CD = " in out.stdout
    assert "cliques (no significant difference within): [good mid bad]" in out.stdout
    assert out.stdout.index("igd (min)") < out.stdout.index("Rankings across problems")  # the summary still runs
    png = tmp_path / "runs" / "ranks_cd.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    table = pd.read_csv(tmp_path / "runs" / "ranks.csv")
    assert table["arm"].tolist() == ["good", "mid", "bad"] and table["average_rank"].tolist() == [1.0, 2.0, 3.0]
    assert len(pd.read_csv(tmp_path / "runs" / "ranks_pairs.csv")) == 3


def test_the_page_has_the_rankings_and_their_diagram():
    from harness.report.html import ranks_html

    section = "\n".join(ranks_html(ranks.build_ranking(_records(), rope=0.01)))
    assert section.startswith("<h2>Rankings across problems</h2>") and section.count("<table") == 2
    assert "N = 4 blocks, k = 3 arms" in section and "Friedman &chi;<sup>2</sup> = 8.000" in section
    assert "P(rope)" in section and 'alt="ranks_cd" src="data:image/png;base64,' in section


def test_ranking_options_without_ranks_are_refused(tmp_path, capsys):
    from harness.report.__main__ import main

    with pytest.raises(SystemExit) as refused:
        main([str(tmp_path), "--nemenyi"])
    assert refused.value.code == 2 and "--block, --nemenyi and --rope go with --ranks" in capsys.readouterr().err


@pytest.mark.slow
def test_ranks_of_a_real_sweep_over_three_problems(cli):
    # problem.max_evals as a one-value sweep: the preflight composes the fixed overrides with the default problem
    sweep = cli("-m", "problem=zdt1,zdt2,dtlz2", "optimizer=nsga2,mopso,moaoa", "seed=range(5)",
                "problem.max_evals=choice(500)", "hydra.sweep.dir=s")
    assert sweep.returncode == 0, sweep.stderr
    out = cli(str(cli.cwd / "s"), "--ranks", module="harness.report")
    assert out.returncode == 0, out.stderr
    assert "Friedman chi2 = " in out.stdout and "N = 3 blocks, k = 3 arms" in out.stdout
    assert (cli.cwd / "s" / "ranks_cd.png").is_file()
