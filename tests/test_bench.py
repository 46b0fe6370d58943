"""The benchmark script runs every part and prints its tables (a functional check, not a timed test)."""

import pytest

from harness import bench


@pytest.mark.slow  # times every bundled arm: 25 s
def test_bench_prints_every_part_for_each_arm(capsys):
    assert bench.main(["problem.duration=0.5", "--states", "2", "--repeats", "1", "--episodes", "1", "--sweep-jobs", "2",
                       "--optimizers", "moaoa", "nsga2", "--no-warmup"]) == 0
    text = capsys.readouterr().out
    for heading in ("## Start-up", "## Per control step", "## Episode jobs", "## A single run", "## Sweeps"):
        assert heading in text
    for arm in ("| moaoa |", "| nsga2 |", "| floor |", "| sequential |", "| joblib |"):
        assert arm in text
    assert "x floor" in text and "fronts_s" in text and "Parallel efficiency" in text and "commit" in text


def test_the_floor_arm_keeps_the_non_dominated_set_of_its_batch():
    import numpy as np

    from harness.indicators.dominance import nondominated_mask
    from harness.running.measure import CountingProblem
    from harness.indicators.standard_problems import standard_problem

    problem = CountingProblem(standard_problem("zdt1", n_var=3))
    front = bench.RandomBatch(budget=200).minimize(problem, np.random.default_rng(0))
    assert problem.n_evals == 200 and nondominated_mask(front.F).all() and len(front) >= 3


def test_bench_refuses_a_problem_without_benchmark_steps(capsys):
    assert bench.main(["problem=zdt1", "--skip", "startup"]) == 2
    assert "declares no benchmark_steps" in capsys.readouterr().err


def test_the_default_times_no_episode_predicted_longer_than_the_limit():
    stepped = {name: {"cpu_ms": bench.Samples([ms])} for name, ms in (("fast", 2.0), ("slow", 90.0))}
    chosen, line = bench.quick_arms(["fast", "slow", "untimed"], stepped, calls=1000)
    assert chosen == ["fast", "untimed"]
    assert "slow (about 90 s)" in line and "--full" in line
    assert bench.quick_arms(["fast"], stepped, calls=1000) == (["fast"], "")
