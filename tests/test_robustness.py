"""The bad-input catalogue at run time: broken plugins are named, sweeps finish, nothing is lost."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import checkout_env

FAKES = Path(__file__).resolve().parent / "fake_plugins"
FAKE_ARGS = ("--config-dir", str(FAKES / "conf"), "problem=zdt1")
FAKE_ENV = {"PYTHONPATH": str(FAKES)}


def _records(directory: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in directory.glob("*/record.json")}


@pytest.mark.parametrize(
    "plugin, message",
    [
        ("returns_nan", "optimizer 'returns_nan' returned non-finite values (NaN or inf) in F"),
        ("wrong_shape", "optimizer 'wrong_shape' returned X of shape (10, 1), expected (10, 30)"),
        ("out_of_bounds", "optimizer 'out_of_bounds' returned 1 of 10 points outside the bounds"),
    ],
)
def test_a_plugin_breaking_the_contract_is_named(cli, plugin, message):
    out = cli(*FAKE_ARGS, f"optimizer={plugin}", "hydra.run.dir=run", env=FAKE_ENV)
    assert out.returncode == 1
    assert out.stderr.splitlines()[0] == f"error: {message}"
    assert "Traceback" not in out.stderr
    record = json.loads((cli.cwd / "run" / "record.json").read_text())
    assert record["status"] == "failed" and record["error"] == message


def test_a_plugin_spending_three_times_its_budget_fails_with_one_line_naming_the_budget(cli):
    out = cli(*FAKE_ARGS, "optimizer=overspends", "problem.max_evals=100", "hydra.run.dir=run", env=FAKE_ENV)
    message = "optimizer 'overspends' exceeded the evaluation budget of 100 per call (max_evals): asked for 100 more after 100"
    assert out.returncode == 1
    assert out.stderr.splitlines()[0] == f"error: {message}"
    assert "Traceback" not in out.stderr
    record = json.loads((cli.cwd / "run" / "record.json").read_text())
    assert record["status"] == "failed" and record["error"] == message and "traceback" not in record


def test_a_plugin_raising_on_one_seed_fails_only_that_job(cli):
    out = cli(*FAKE_ARGS, "optimizer=fails_on_seed", "-m", "seed=range(3)", "hydra.sweep.dir=s", env=FAKE_ENV)
    assert out.returncode == 1
    statuses = {r["seed"]: r["status"] for r in _records(cli.cwd / "s").values()}
    assert statuses == {0: "ok", 1: "failed", 2: "ok"}
    assert (cli.cwd / "s" / "summary.csv").exists()
    failed_line = [line for line in out.stderr.splitlines() if line.startswith("failed jobs:")]
    assert len(failed_line) == 1 and "seed=1" in failed_line[0] and "boom on seed 1" in failed_line[0]


def test_rerun_skips_done_jobs_and_resume_false_forces_them(cli):
    args = ("problem=zdt1", "optimizer=nsga2", "optimizer.n_iter=2", "-m", "seed=range(3)", "hydra.sweep.dir=s")
    assert cli(*args).returncode == 0
    before = {name: r["finished"] for name, r in _records(cli.cwd / "s").items()}
    again = cli(*args)
    assert again.returncode == 0
    assert "3 ok (3 skipped as already done)" in again.stdout
    assert {name: r["finished"] for name, r in _records(cli.cwd / "s").items()} == before
    forced = cli(*args, "resume=false")
    assert "(0 skipped as already done)" in forced.stdout


def test_rerun_reruns_a_job_whose_config_changed_in_place(cli):
    # the same job directory, but a different config: its record is not reused
    args = ("problem=zdt1", "optimizer=nsga2", "-m", "seed=0", "hydra.sweep.dir=s", "hydra.sweep.subdir=job")
    assert cli(*args, "optimizer.n_iter=2").returncode == 0
    out = cli(*args, "optimizer.n_iter=3")
    assert "1 ok (0 skipped" in out.stdout
    assert _records(cli.cwd / "s")["job"]["metrics"]["n_evals"] == 400


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_ctrl_c_leaves_only_complete_records_and_the_rerun_finishes(tmp_path):
    # a second a job: the interrupt lands mid-sweep however loaded the machine (at 0.5 s a loaded CI machine once
    # finished all eight before the signal came)
    command = [sys.executable, "-m", "harness", *FAKE_ARGS, "optimizer=slow", "optimizer.seconds=1.0", "-m",
               "seed=range(8)", "hydra.sweep.dir=s"]
    env = checkout_env(FAKE_ENV)
    # SIGINT at its default in the sweep, as at a terminal: a runner started in the background (nohup, `cmd &`)
    # hands its children SIGINT ignored, and the sweep would never see the Ctrl-C
    process = subprocess.Popen(command, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 60
    while time.time() < deadline and len(list(tmp_path.glob("s/*/record.json"))) < 2:
        time.sleep(0.05)
    assert process.poll() is None, "the sweep ended before it could be interrupted"
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr[-2000:]
    assert "Traceback" not in stderr
    assert "interrupted" in stderr.splitlines()[-1]
    done = _records(tmp_path / "s")
    assert 2 <= len(done) < 8 and all(r["status"] == "ok" for r in done.values())
    rerun = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert rerun.returncode == 0
    assert f"8 jobs, 8 ok ({len(done)} skipped as already done)" in rerun.stdout
