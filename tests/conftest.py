"""Shared helpers: run the CLI as a user would, in a scratch directory."""

from __future__ import annotations

import harness  # noqa: F401 - first: pins the kernels numpy and OpenBLAS pick before they load (harness.running.numerics)

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


#: one short episode of each archive optimizer with its reference fronts: every compiled kernel runs once
COMPILE_ALL = """
import sys, tempfile
import harness
with tempfile.TemporaryDirectory() as out:
    for name in ("ncmogwo", "mopso", "moaoa"):
        harness.run(name, problem="bearing_only", seed=0, duration=1.0, out=f"{out}/{name}", plot=False)
"""


@pytest.hookimpl(tryfirst=True)
def pytest_sessionstart(session):
    """Compile the numba kernels once, in one process, before any test (or pytest-xdist worker) starts: on a
    fresh checkout every process that ran a kernel before its cache was written compiled it again, a minute of
    CPU in the default suite. An xdist worker finds the cache its controller wrote."""
    if hasattr(session.config, "workerinput") or os.environ.get("HARNESS_SKIP_COMPILE"):
        return
    subprocess.run([sys.executable, "-c", COMPILE_ALL], cwd=REPO, env=checkout_env(), capture_output=True, check=False)


def checkout_env(env: dict | None = None) -> dict:
    """This process's environment with ``env`` on top, this checkout's packages first on ``PYTHONPATH``
    (whichever checkout the environment has installed), for a ``python -m`` subprocess."""
    full_env = {**os.environ, **(env or {})}
    full_env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), full_env.get("PYTHONPATH")]))
    return full_env


def run_cli(*args: str, cwd: Path, module: str = "harness", env: dict | None = None, timeout: float = 600):
    """``python -m <module> args...`` in ``cwd``; returns the CompletedProcess (text output)."""
    full_env = checkout_env({"HYDRA_FULL_ERROR": "", **(env or {})})
    full_env.pop("HYDRA_FULL_ERROR")
    return subprocess.run(
        [sys.executable, "-m", module, *args], cwd=cwd, env=full_env, capture_output=True, text=True, timeout=timeout
    )


@pytest.fixture
def cli(tmp_path):
    """Run ``python -m harness`` (or another module) from a fresh directory that is not the repo."""

    def call(*args: str, module: str = "harness", env: dict | None = None, timeout: float = 600):
        return run_cli(*args, cwd=tmp_path, module=module, env=env, timeout=timeout)

    call.cwd = tmp_path
    return call
