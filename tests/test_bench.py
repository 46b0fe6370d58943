"""The benchmark script runs and prints its ratios (a functional check, not a timed test)."""

from harness import bench


def test_bench_prints_ratios_for_each_optimizer(capsys):
    assert bench.main(["--states", "2", "--repeats", "1", "--episode-duration", "1", "--sweep-seeds", "0",
                       "--optimizers", "moaoa", "nsga2"]) == 0
    text = capsys.readouterr().out
    assert "| moaoa |" in text and "| nsga2 |" in text and "x floor" in text
    assert "overhead (all but optimizer)" in text
