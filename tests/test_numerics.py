"""A run's numbers do not depend on the machine (harness.running.numerics): importing harness pins the kernels
numpy and OpenBLAS pick for the CPU before they load, every record says which kernels ran, and a job runs its
numerical libraries on one thread: the ones loaded before it (through threadpoolctl) and the ones a plugin loads
during it (through the variables they read at load). The caller's settings are back afterwards."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

import harness
import pytest

from harness.running import numerics
from harness.running.numerics import PINNED_KERNELS, VARIABLES, one_thread
from tests.conftest import REPO, checkout_env


class ThreadProbe:
    """Uniform samples; notes the thread counts it runs under."""

    seen: list = []

    def __init__(self, n: int = 10):
        self.n = n

    def minimize(self, problem, rng):
        pools = {pool["filepath"]: pool["num_threads"] for pool in threadpool_info()}
        ThreadProbe.seen.append((pools, {name: os.environ.get(name) for name in VARIABLES}))
        X = problem.xl + rng.random((self.n, problem.n_var)) * (problem.xu - problem.xl)
        return harness.Front.from_evaluation(problem, X)


def test_one_thread_limits_the_pools_and_sets_the_variables_then_restores_them(monkeypatch):
    np.ones((2, 2)) @ np.ones((2, 2))  # numpy's BLAS is loaded
    monkeypatch.setenv("OMP_NUM_THREADS", "7")
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    with threadpool_limits(limits=2):
        with one_thread():
            assert all(pool["num_threads"] == 1 for pool in threadpool_info())
            assert all(os.environ[name] == "1" for name in VARIABLES)
        assert os.environ["OMP_NUM_THREADS"] == "7" and "OPENBLAS_NUM_THREADS" not in os.environ
        assert all(pool["num_threads"] == 2 for pool in threadpool_info() if pool["user_api"] == "blas")


def test_a_job_runs_its_optimizer_on_one_thread(cli, monkeypatch):
    monkeypatch.chdir(cli.cwd)
    ThreadProbe.seen.clear()
    with threadpool_limits(limits=2):
        result = harness.run(ThreadProbe(), problem="zdt1", seed=0, out="threads")
    assert result.status == "ok", result.error
    assert ThreadProbe.seen, "the probe was not called"
    for pools, variables in ThreadProbe.seen:
        assert pools and set(pools.values()) == {1}
        assert set(variables.values()) == {"1"}


def test_pinning_sets_the_kernel_variables_but_keeps_the_users(monkeypatch):
    monkeypatch.setattr(numerics, "_has_avx2", lambda: True)
    monkeypatch.delenv("HARNESS_NATIVE_KERNELS", raising=False)
    monkeypatch.delenv("OPENBLAS_CORETYPE", raising=False)
    monkeypatch.setenv("NPY_DISABLE_CPU_FEATURES", "")  # the user's: numpy's AVX-512 kernels
    numerics.pin_kernels()
    assert os.environ["OPENBLAS_CORETYPE"] == PINNED_KERNELS["OPENBLAS_CORETYPE"]
    assert os.environ["NPY_DISABLE_CPU_FEATURES"] == ""


@pytest.mark.parametrize("why", ["HARNESS_NATIVE_KERNELS", "no AVX2"])
def test_nothing_is_pinned_when_asked_not_to_or_on_a_cpu_without_avx2(monkeypatch, why):
    monkeypatch.setattr(numerics, "_has_avx2", lambda: why != "no AVX2")
    if why == "HARNESS_NATIVE_KERNELS":
        monkeypatch.setenv("HARNESS_NATIVE_KERNELS", "1")
    for name in PINNED_KERNELS:
        monkeypatch.delenv(name, raising=False)
    numerics.pin_kernels()
    assert not set(PINNED_KERNELS) & set(os.environ)


KERNELS_IN_A_NEW_PROCESS = "import harness, numpy; from harness.running import numerics; print(numerics.kernels())"


def _kernels_in_a_new_process(**env) -> str:
    clean = {k: v for k, v in checkout_env(env).items() if k not in PINNED_KERNELS or k in env}
    done = subprocess.run([sys.executable, "-c", KERNELS_IN_A_NEW_PROCESS], cwd=REPO, env=clean,
                          capture_output=True, text=True, check=True)
    return done.stdout.strip()


@pytest.mark.skipif(not numerics._has_avx2(), reason="the kernels are pinned on x86-64 CPUs with AVX2")
def test_importing_harness_first_runs_numpy_and_openblas_on_avx2_kernels():
    found = _kernels_in_a_new_process()
    assert "X86_V4" not in found and "AVX512" not in found and "openblas Haswell" in found, found


@pytest.mark.skipif(not numerics._has_avx2() or "avx512f" not in open("/proc/cpuinfo").read(),
                    reason="shows a difference only on a CPU with AVX-512")
def test_native_kernels_are_the_cpus_own():
    found = _kernels_in_a_new_process(HARNESS_NATIVE_KERNELS="1")
    assert "openblas Haswell" not in found, found


def test_a_record_says_which_kernels_ran(cli, monkeypatch):
    monkeypatch.chdir(cli.cwd)
    result = harness.run(ThreadProbe(), problem="zdt1", seed=0, out="kernels")
    assert result.status == "ok", result.error
    record = json.loads((cli.cwd / "kernels" / "record.json").read_text())
    assert record["versions"]["kernels"] == numerics.kernels() and record["versions"]["kernels"].startswith("numpy ")
