"""Running a study: a list of sweeps of experiment presets, each exactly as a user would type it
(``python -m harness +experiment=NAME -m ...``), in parallel with the joblib launcher and into fixed sweep
directories, so that an interrupted study resumes where it stopped. The sweeps' seconds are kept in
``timings.json`` beside them (a rerun adds its own), so a report written later can still say what the run cost.

A problem's study (declared as :class:`harness.api.BenchmarkProblem`'s ``study``) lists its sweeps and writes
its report; ``python -m harness.reproduce`` finds and runs it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

from harness.results.records import atomic_write_text


@dataclass(frozen=True)
class Sweep:
    """One call of a preset (or, without ``experiment``, a plain sweep): its overrides, the sweep directory it
    writes (several sweeps may share one, the arms of one table; relative to the study's folder) and the number
    of seeds."""

    experiment: str | None
    directory: str
    overrides: tuple[str, ...] = ()
    seeds: int = 100
    #: the seeds to run, when not all of ``range(seeds)`` (those an archive does not hold yet)
    only_seeds: tuple[int, ...] | None = None

    @property
    def seed_override(self) -> str:
        if self.only_seeds is None:
            return f"seed=range({self.seeds})"
        return "seed=" + ",".join(str(s) for s in self.only_seeds)


def chunked(sweeps: list[Sweep], size: int) -> list[Sweep]:
    """``sweeps`` cut into sweeps of at most ``size`` seeds each, in rounds: the first seeds of every sweep, then
    the next ones of every sweep, ... so that a study stopped at any point has advanced every arm alike."""
    pieces = []
    for sweep in sweeps:
        seeds = list(range(sweep.seeds)) if sweep.only_seeds is None else list(sweep.only_seeds)
        pieces.append([replace(sweep, only_seeds=tuple(seeds[i:i + size])) for i in range(0, len(seeds), size)])
    return [piece[k] for k in range(max((len(p) for p in pieces), default=0)) for piece in pieces if k < len(piece)]


def sweep_command(sweep: Sweep, sweep_dir: Path, jobs: int, extra: list[str]) -> list[str]:
    preset = [f"+experiment={sweep.experiment}"] if sweep.experiment else []
    return [
        sys.executable, "-m", "harness", *preset, "-m",
        "hydra/launcher=parallel", f"hydra.launcher.n_jobs={jobs}", f"hydra.sweep.dir={sweep_dir}",
        sweep.seed_override, *sweep.overrides, *extra,
    ]


def _run(command: list[str], log: Path) -> tuple[int, float]:
    """Run one sweep, streaming its output into ``log``; return (exit code, seconds)."""
    start = time.perf_counter()
    with open(log, "a", encoding="utf-8") as handle:
        handle.write("$ " + " ".join(command) + "\n")
        handle.flush()
        env = {**os.environ, "OMP_NUM_THREADS": "1"}
        code = subprocess.run(command, stdout=handle, stderr=subprocess.STDOUT, env=env).returncode
    return code, time.perf_counter() - start


def recorded_timings(out: Path) -> dict[str, float]:
    """The seconds per sweep directory that earlier runs of the study spent (``timings.json``)."""
    path = Path(out) / "timings.json"
    return json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}


def run_sweeps(sweeps: list[Sweep], out: Path, jobs: int, extra: list[str]) -> tuple[dict[str, float], list[str]]:
    """Run ``sweeps`` into ``out/<directory>`` one after the other (each in parallel over ``jobs`` cores);
    returns the seconds per directory, this run's and earlier ones' together, and the directories with
    failed jobs. Output goes to ``out/sweeps.log``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    log = out / "sweeps.log"
    total = recorded_timings(out)
    failures: list[str] = []
    for sweep in sweeps:
        if sweep.only_seeds == ():
            print(f"{sweep.directory} ({' '.join(sweep.overrides) or 'all arms'}): every seed archived, skipped",
                  flush=True)
            continue
        sweep_dir = out / sweep.directory
        count = sweep.seeds if sweep.only_seeds is None else len(sweep.only_seeds)
        print(f"{sweep.directory} ({' '.join(sweep.overrides) or 'all arms'}, {count} seeds): running into "
              f"{sweep_dir} (log: {log})", flush=True)
        code, seconds = _run(sweep_command(sweep, sweep_dir, jobs, extra), log)
        total = recorded_timings(out)  # read again: another study may have written into this folder meanwhile
        total[sweep.directory] = total.get(sweep.directory, 0.0) + seconds
        atomic_write_text(out / "timings.json", json.dumps(total, indent=1))
        print(f"{sweep.directory}: exit {code} after {seconds:.0f} s", flush=True)
        if code != 0 and sweep.directory not in failures:
            failures.append(sweep.directory)
    return total, failures


def archived_seeds(sweep: Sweep, extra: list[str] = (),
                   archive: Path | None = None) -> tuple[set[int], set[int], str | None]:
    """The seeds of ``range(sweep.seeds)`` all of whose jobs the archive's part ``<reading>/<experiment>`` holds
    (:mod:`harness.results.archive`); of the others, those whose jobs are all archived but some without a metric
    that other runs of the same arm have (recorded before it was measured, such as the anytime quality: a rerun
    supplements them); and a note when that part ran another problem than the sweep would now (its runs are then
    not counted: they are run again)."""
    from hydra.utils import get_class
    from omegaconf import OmegaConf

    from harness.results.archive import ArchiveError, differences, find_part, read_part, read_part_file
    from harness.config import compose, sweep_jobs

    if not sweep.experiment:
        return set(), None
    reading = next((o.split("=", 1)[1] for o in sweep.overrides if o.startswith("+reading=")), "default")
    try:
        path = find_part(f"{reading}/{sweep.experiment}", archive)
    except ArchiveError:
        return set(), None
    preset = f"+experiment={sweep.experiment}"
    params = OmegaConf.to_container(compose([preset], with_hydra=True).hydra.sweeper.params) or {}
    params.pop("seed", None)
    jobs = sweep_jobs(params, [*sweep.overrides, *extra, f"seed=range({sweep.seeds})"])
    first = compose([preset, *jobs[0]])
    info = read_part_file(path)
    now = {"problem": info["fingerprint"]["problem"], "config": {"problem": OmegaConf.to_container(first.problem, resolve=True)},
           "declarations": {"version": getattr(get_class(first.problem._target_), "version", None)}}
    difference = differences(info["fingerprint"], [now], "now", f"in archive part {info['name']}")
    if difference:
        return set(), set(), f"{sweep.directory}: the archived runs are not reused ({difference})"
    def arm(run: frozenset) -> frozenset:  # a run's overrides but its seed
        return frozenset(o for o in run if not o.startswith("seed="))

    metrics: dict[frozenset, set[str]] = {}  # per archived run, and per arm the union over its runs
    for record in read_part(path):
        run = frozenset(record["overrides"])
        metrics[run] = set(record["metrics"])
        metrics.setdefault(arm(run), set()).update(record["metrics"])
    runs = [(int(next(o for o in job if o.startswith("seed=")).split("=", 1)[1]), frozenset([preset, *job]))
            for job in jobs]
    missing = {seed for seed, run in runs if run not in metrics}
    short = {seed for seed, run in runs if run in metrics and metrics[arm(run)] - metrics[run]} - missing
    return set(range(sweep.seeds)) - missing - short, short, None


def finish(path: Path, publish, failures: list[str], out: Path, repo: Path) -> int:
    """The end of a study's command: say what was written, ``publish(out, repo)`` it if given, and return 1
    (naming the sweeps) if any job failed."""
    print(f"wrote {path}")
    if publish is not None:
        print(f"published {publish(out, repo)}")
    if failures:
        print(f"error: some jobs failed in {', '.join(failures)} (see {out / 'sweeps.log'})", file=sys.stderr)
        return 1
    return 0
