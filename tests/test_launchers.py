"""Parallel and cluster launchers: records from workers land in the sweep directory and the table sees them."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

FAKES = Path(__file__).resolve().parent / "fake_plugins"
SWEEP = ("problem=zdt1", "optimizer=nsga2", "optimizer.n_iter=3", "-m", "seed=range(4)", "hydra.sweep.dir=s")


def _check_sweep(cli, out):
    assert out.returncode == 0, out.stderr
    records = [json.loads(p.read_text()) for p in (cli.cwd / "s").glob("*/record.json")]
    assert sorted(r["seed"] for r in records) == [0, 1, 2, 3]
    assert all(r["status"] == "ok" for r in records)
    assert "4 jobs, 4 ok" in out.stdout
    assert (cli.cwd / "s" / "summary.csv").read_text().count("\nzdt1,nsga2,igd,4,") == 1


def test_joblib_launcher(cli):
    _check_sweep(cli, cli(*SWEEP, "hydra/launcher=parallel", "hydra.launcher.n_jobs=2"))


@pytest.mark.slow  # over 10 s on 2 cores: keeps the default suite under 5 minutes
def test_submitit_local_launcher(cli):
    _check_sweep(cli, cli(*SWEEP, "hydra/launcher=local_processes"))


def test_parallel_failures_still_reach_the_exit_code(cli):
    out = cli("--config-dir", str(FAKES / "conf"), "problem=zdt1", "optimizer=fails_on_seed", "-m", "seed=0,1",
              "hydra.sweep.dir=s", "hydra/launcher=parallel", "hydra.launcher.n_jobs=2", env={"PYTHONPATH": str(FAKES)})
    assert out.returncode == 1 and "failed jobs:" in out.stderr
    assert "2 jobs, 1 ok (0 skipped as already done), 1 failed" in out.stdout


def _ray(*args: str, env: dict, check: bool = True) -> subprocess.CompletedProcess:
    ray = shutil.which("ray", path=str(Path(sys.executable).parent))
    return subprocess.run([ray, *args], check=check, capture_output=True, text=True, timeout=180, env=env)


@pytest.fixture
def ray_env(tmp_path):
    """Ray as the README sets it up, in a home of its own: a token made by ``ray get-auth-token --generate``
    (~/.ray/auth_token, which the head and this client then read), a head on loopback."""
    pytest.importorskip("hydra_plugins.hydra_ray_launcher", reason="Ray needs its own environment: pip install -e '.[ray]'")
    home = tmp_path / "home"
    home.mkdir()
    # Ray replaces 127.0.0.1 by the machine's own address unless told this is a single-machine cluster
    env = {**os.environ, "HOME": str(home), "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}
    _ray("get-auth-token", "--generate", env=env)
    assert (home / ".ray" / "auth_token").stat().st_size > 0
    _ray("start", "--head", "--node-ip-address=127.0.0.1", "--port=6390", "--include-dashboard=false", "--num-cpus=2",
         "--disable-usage-stats", env=env)
    try:
        yield env
    finally:
        _ray("stop", "--force", env=env, check=False)


@pytest.mark.slow
def test_ray_launcher_on_a_loopback_cluster_with_token_authentication(cli, ray_env, tmp_path):
    ours = {k: ray_env[k] for k in ("HOME", "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER")}
    _check_sweep(cli, cli(*SWEEP, "hydra/launcher=ray_local", env=ours))
    # a client without the head's token is refused in one line, before any folder is made
    stranger = tmp_path / "stranger"
    stranger.mkdir()
    refused = cli(*SWEEP[:-1], "hydra.sweep.dir=refused", "hydra/launcher=ray_local", env={**ours, "HOME": str(stranger)})
    assert refused.returncode == 2
    assert refused.stderr.splitlines()[-1].startswith("error: the Ray cluster at 127.0.0.1:6390 refused this client")
    assert "Traceback" not in refused.stderr and not (cli.cwd / "refused").exists()


@pytest.mark.slow
def test_an_unreachable_ray_cluster_is_one_line(cli):
    pytest.importorskip("hydra_plugins.hydra_ray_launcher", reason="Ray needs its own environment: pip install -e '.[ray]'")
    out = cli(*SWEEP, "hydra/launcher=ray_local", "hydra.launcher.ray.init.address=127.0.0.1:6399", timeout=120)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr == "error: no Ray cluster answers at 127.0.0.1:6399 (Connection refused): start one with " \
        "`ray start --head --node-ip-address=127.0.0.1 --port=6390` (README, Parallel and cluster runs) or set " \
        "hydra.launcher.ray.init.address=HOST:PORT\n"
    assert not (cli.cwd / "s").exists()
