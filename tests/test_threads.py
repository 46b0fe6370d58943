"""A job runs its numerical libraries on one thread (harness.running.threads): the ones loaded before it
(through threadpoolctl) and the ones a plugin loads during it (through the variables they read at load), so
that a run's results do not depend on the machine's cores. The caller's settings are back afterwards."""

from __future__ import annotations

import os

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

import harness
from harness.running.threads import VARIABLES, one_thread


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
