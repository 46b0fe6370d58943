"""``python benchmarks/pinned_kernels.py [--rounds N] [--optimizers ...] [overrides]``: what pinning numpy's and
OpenBLAS's kernels to AVX2's costs (harness.running.numerics), side by side: one episode of each optimizer with
the pinned kernels and one with the CPU's own (``HARNESS_NATIVE_KERNELS=1``), in turn, round after round after
a warm-up. Reads each record's ``timings.run_cpu_s`` (the closed loop's CPU seconds, start-up left out) and its
``versions.kernels``; prints the medians and the ratio pinned / native of each round's pair. On a CPU without
AVX-512 both arms run the same kernels and the ratio is noise.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from harness.running.numerics import PINNED_KERNELS

ARMS = {"pinned": {}, "native": {"HARNESS_NATIVE_KERNELS": "1"}}


def episode(optimizer: str, overrides: list[str], env: dict, out: Path) -> dict:
    """One run in a new process; its record."""
    clean = {k: v for k, v in os.environ.items() if k not in PINNED_KERNELS}  # the child pins, or not, itself
    subprocess.run([sys.executable, "-m", "harness", f"optimizer={optimizer}", *overrides, f"hydra.run.dir={out}",
                    "plot=false"], env={**clean, **env}, check=True, capture_output=True)
    return json.loads((out / "record.json").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--optimizers", nargs="+", default=["ncmogwo", "sqp", "nsga2"])
    parser.add_argument("overrides", nargs="*", default=["problem.duration=10"])
    args = parser.parse_args()
    cpu = {(opt, arm): [] for opt in args.optimizers for arm in ARMS}
    kernels = {}
    with tempfile.TemporaryDirectory(prefix="harness-kernels-") as scratch:
        for round_ in range(args.rounds + 1):  # round 0: the warm-up (numba's cache, the disk's)
            for opt in args.optimizers:
                for arm, env in ARMS.items():
                    record = episode(opt, args.overrides, env, Path(scratch) / f"{opt}-{arm}-{round_}")
                    kernels[arm] = record["versions"].get("kernels", "unknown")
                    if round_:
                        cpu[opt, arm].append(record["timings"]["run_cpu_s"])
    for arm, found in kernels.items():
        print(f"{arm}: {found}")
    for opt in args.optimizers:
        pinned, native = cpu[opt, "pinned"], cpu[opt, "native"]
        ratios = [p / n for p, n in zip(pinned, native)]
        print(f"{opt} ({' '.join(args.overrides)}): pinned {statistics.median(pinned):.3f} s, native "
              f"{statistics.median(native):.3f} s of CPU a run (medians of {args.rounds}); pinned / native "
              f"{statistics.median(ratios):.3f} (rounds: {', '.join(f'{r:.3f}' for r in ratios)})")


if __name__ == "__main__":
    main()
