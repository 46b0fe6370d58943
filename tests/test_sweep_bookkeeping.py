"""A user's sweep when a folder is reused or shared: counts of this sweep's jobs only, no pooling of configs,
one job once under concurrent sweeps (claims, stale claims of killed processes), files that follow the umask,
a log that holds the job's line, a help page of the harness's own."""

from __future__ import annotations

import json
import multiprocessing
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from harness.running import locks
from tests.conftest import checkout_env

FAKES = Path(__file__).resolve().parent / "fake_plugins"
FAKE = ("--config-dir", str(FAKES / "conf"), "problem=zdt1")
FAKE_ENV = {"PYTHONPATH": str(FAKES)}


def _summary(stdout: str) -> tuple[int, int, int, int]:
    """(jobs, ok, skipped, failed) of the sweep line."""
    found = re.search(r"(\d+) jobs, (\d+) ok \((\d+) skipped as already done\), (\d+) failed", stdout)
    assert found, stdout
    return tuple(int(g) for g in found.groups())


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_a_reused_folder_counts_this_sweeps_jobs_and_splits_the_configs(cli):
    first = cli(*FAKE, "optimizer=fails_on_seed", "-m", "seed=range(4)", "hydra.sweep.dir=s", env=FAKE_ENV)
    assert first.returncode == 1 and _summary(first.stdout) == (4, 3, 0, 1)
    fixed = cli(*FAKE, "optimizer=fails_on_seed", "optimizer.bad_seed=99", "-m", "seed=range(4)", "hydra.sweep.dir=s",
                env=FAKE_ENV)
    # the earlier sweep's failure is not this one's: nothing skipped, nothing failed, exit 0
    assert fixed.returncode == 0, fixed.stderr
    assert _summary(fixed.stdout) == (4, 4, 0, 0)
    assert "failed jobs" not in fixed.stderr
    # the two configs are not pooled into one arm, and the split is said in one line, not as a Python warning
    assert "note: records of different configs share an arm (they differ in optimizer.bad_seed)" in fixed.stderr
    assert "Warning" not in fixed.stderr and "warnings.warn" not in fixed.stderr
    lines = fixed.stdout.splitlines()
    head = next(i for i, line in enumerate(lines) if line.split()[:2] == ["bad_seed", "runs"])
    assert lines[head - 1] == "problem=zdt1, optimizer=fails_on_seed"
    assert [line.split()[:2] for line in lines[head + 1:head + 3]] == [["1", "3"], ["99", "4"]]  # one arm a config
    assert not (cli.cwd / "s" / ".harness").exists()  # the ledger is gone once the sweep is summarised


def test_terminal_table_at_the_end_of_a_sweep_and_in_the_report(cli):
    args = ("problem=zdt1", "-m", "optimizer=nsga2,mopso", "optimizer.n_iter=2", "seed=range(3)", "hydra.sweep.dir=s")
    out = cli(*args)
    assert out.returncode == 0, out.stderr
    head = next(line for line in out.stdout.splitlines() if line.lstrip().startswith("optimizer"))
    assert head.split()[:5] == ["optimizer", "runs", "igd", "(min)", "igd_mean"]  # the headline metrics only
    assert "n_evals" not in out.stdout.split("sweep ", 1)[1]
    assert re.search(r"nsga2 +3 +[0-9.]+ \([0-9.]+\) [-+=] ", out.stdout)  # the marks against the control
    assert "against the control mopso: + better, - worse, = no significant difference" in out.stdout
    report = cli(str(cli.cwd / "s"), module="harness.report")
    assert report.returncode == 0, report.stderr
    assert head in report.stdout and "summary.tex" in report.stdout


def _sweep(tmp_path: Path, *args: str) -> subprocess.Popen:
    command = [sys.executable, "-m", "harness", *FAKE, "optimizer=slow", *args]
    env = checkout_env(FAKE_ENV)
    return subprocess.Popen(command, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_two_sweeps_into_one_folder_run_each_job_once(tmp_path):
    args = ("optimizer.seconds=0.4", "-m", "seed=range(6)", "hydra.sweep.dir=s")
    first, second = _sweep(tmp_path, *args), _sweep(tmp_path, *args)
    outs = [p.communicate(timeout=300) for p in (first, second)]
    assert first.returncode == second.returncode == 0, [o[1][-2000:] for o in outs]
    ran = [sum(1 for line in out.splitlines() if re.search(r"seed=\d: ok ", line)) for out, _ in outs]
    left = [sum(1 for line in out.splitlines() if "running in another sweep" in line) for out, _ in outs]
    skipped = [sum(1 for line in out.splitlines() if "skipped (done)" in line) for out, _ in outs]
    assert sum(ran) == 6  # every job ran once, in one of the two sweeps
    assert all(r + l + s == 6 for r, l, s in zip(ran, left, skipped))
    assert sum(ran) + sum(left) + sum(skipped) == 12
    assert len(list((tmp_path / "s").glob("*/record.json"))) == 6
    assert not list((tmp_path / "s").glob("*/.claim"))  # every claim is given up when its job is done


def test_a_killed_claimant_leaves_a_stale_claim_the_next_sweep_takes_over(tmp_path):
    args = ("-m", "seed=0", "hydra.sweep.dir=s", "hydra.sweep.subdir=job")
    doomed = _sweep(tmp_path, "optimizer.seconds=60", *args)
    claim = tmp_path / "s" / "job" / locks.CLAIM_NAME
    deadline = time.time() + 60
    while time.time() < deadline and not (claim.exists() and claim.stat().st_size):
        time.sleep(0.05)
    holder = json.loads(claim.read_text())
    assert holder["pid"] == doomed.pid and holder["host"]
    doomed.send_signal(signal.SIGKILL)
    doomed.communicate(timeout=60)
    rerun = _sweep(tmp_path, "optimizer.seconds=0.01", *args)
    stdout, stderr = rerun.communicate(timeout=120)
    assert rerun.returncode == 0, stderr
    assert _summary(stdout) == (1, 1, 0, 0)
    log = (tmp_path / "s" / "job" / "app.log").read_text()
    assert f"took over the stale claim of {holder['host']}:{doomed.pid}" in log
    assert json.loads((tmp_path / "s" / "job" / "record.json").read_text())["status"] == "ok"


def _hold(job_dir: str, ready, release) -> None:
    with locks.acquire(Path(job_dir), "holder"):
        ready.set()
        release.wait(60)


def test_a_live_claim_is_named_and_a_dead_ones_is_taken_over(tmp_path):
    context = multiprocessing.get_context("spawn")
    ready, release = context.Event(), context.Event()
    holder = context.Process(target=_hold, args=(str(tmp_path), ready, release))
    holder.start()
    assert ready.wait(60)
    with pytest.raises(locks.Claimed) as held:
        locks.acquire(tmp_path)
    assert held.value.holder["pid"] == holder.pid and held.value.holder["sweep"] == "holder"
    os.kill(holder.pid, signal.SIGKILL)
    holder.join(60)
    with locks.acquire(tmp_path, "mine") as claim:
        assert claim.stale["pid"] == holder.pid
        assert json.loads((tmp_path / locks.CLAIM_NAME).read_text())["pid"] == os.getpid()
    assert not (tmp_path / locks.CLAIM_NAME).exists()


@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), pytest.param(0o077, 0o600, marks=pytest.mark.slow)])
def test_files_follow_the_umask_and_the_log_holds_the_job_line(cli, mask, mode):
    old = os.umask(mask)
    try:
        out = cli("problem=zdt1", "optimizer=nsga2", "optimizer.n_iter=2", "hydra.run.dir=run")
        sweep = cli("problem=zdt1", "optimizer=nsga2", "optimizer.n_iter=2", "-m", "seed=0,1", "hydra.sweep.dir=s")
    finally:
        os.umask(old)
    assert out.returncode == sweep.returncode == 0, out.stderr + sweep.stderr
    written = [p for p in [*(cli.cwd / "run").iterdir(), *(cli.cwd / "s").rglob("*")] if p.is_file()]
    assert {p.name for p in written} >= {"record.json", "summary.csv", "summary.tex", "app.log", "multirun.yaml"}
    assert {p.name: oct(p.stat().st_mode & 0o777) for p in written} == {p.name: oct(mode) for p in written}
    log = (cli.cwd / "run" / "app.log").read_text()
    assert "nsga2 on zdt1 seed=0: ok igd=" in log
    assert "seed=1: ok igd=" in next((cli.cwd / "s").glob("*seed=1/app.log")).read_text()


def test_help_says_what_the_harness_runs_without_importing_the_numerical_stack(tmp_path):
    probe = (
        "import runpy, sys; sys.argv = ['harness', '--help']; runpy.run_module('harness', run_name='__main__'); "
        "heavy = ('pandas', 'matplotlib', 'scipy', 'pymoo', 'moocore', 'numba'); "
        "print('HEAVY', sorted(m for m in heavy if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "HEAVY []" in out.stdout
    for expected in ("problem=", "optimizer=", "options: moaoa, mopso, ncmogwo, nsga2, pymoo, sqp", "+experiment=", "table5",
                     "hydra/launcher=", "-m 'seed=range(10)'", "python -m harness.report", "python -m harness.plot",
                     "python -m harness.bench", "python -m harness.reproduce", "--hydra-help"):
        assert expected in out.stdout, expected
    hydra = subprocess.run([sys.executable, "-m", "harness", "--hydra-help"], cwd=tmp_path, capture_output=True,
                           text=True, timeout=120)
    assert hydra.returncode == 0 and "Hydra (" in hydra.stdout, hydra.stderr
    assert not (tmp_path / "results").exists()
