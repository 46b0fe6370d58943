"""``python benchmarks/anytime_cost.py [--optimizers ncmogwo mopso] [--rounds N] [overrides]``: what the anytime
scoring (harness/anytime.py) costs a whole bearing-only episode: the run's CPU seconds with ``anytime=true`` and
``anytime=false`` side by side, the two interleaved round by round after a warm-up run (the compiled kernels
loaded), medians over the rounds, and the CPU time the scoring itself measured (``anytime_cpu_s``) with its share
of the run's. CPU seconds, so that the machine's other load moves the figures less than it moves wall time.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

import harness


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--optimizers", nargs="+", default=["ncmogwo", "mopso"])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("overrides", nargs="*", default=[])
    args = parser.parse_args()
    print(f"{'optimizer':<10} {'anytime cpu s':>14} {'without cpu s':>14} {'ratio':>7} {'scoring cpu s':>13} "
          f"{'share':>7} {'calls':>6}")
    with tempfile.TemporaryDirectory(prefix="harness-anytime-cost-") as scratch:
        count = 0
        for optimizer in args.optimizers:
            cpu = {True: [], False: []}
            own, calls = [], 0.0
            for round_ in range(args.rounds + 1):  # round 0: the warm-up
                for flag in (True, False):
                    count += 1
                    run = harness.run(optimizer, problem="bearing_only", seed=round_, out=Path(scratch) / str(count),
                                      plot=False, anytime=flag, overrides=args.overrides)
                    if run.status != "ok":
                        raise SystemExit(f"{optimizer}: {run.error}")
                    if round_:
                        cpu[flag].append(run.timings["run_cpu_s"])
                        if flag:
                            own.append(run.timings["anytime_cpu_s"])
                            calls = run.metrics["anytime_calls"]
            on, off = statistics.median(cpu[True]), statistics.median(cpu[False])
            scoring = statistics.median(own)
            print(f"{optimizer:<10} {on:>14.2f} {off:>14.2f} {on / off:>7.3f} {scoring:>13.3f} "
                  f"{scoring / on:>7.2%} {calls:>6.0f}")


if __name__ == "__main__":
    main()
