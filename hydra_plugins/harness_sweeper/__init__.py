"""The harness's Hydra plugins (Hydra finds plugins in the ``hydra_plugins`` namespace package only): the
sweeper ``hydra/sweeper=harness`` and the launcher ``hydra/launcher=harness``, the defaults of
``conf/config.yaml``. Their configs are stored by :mod:`harness.config.schema`; their work is in :mod:`harness.running.sweeper`.
Light on purpose: Hydra imports this module in any Hydra app of the environment when it scans for plugins, so
it imports nothing of the harness until a sweep runs.
"""

from __future__ import annotations

from typing import Any, Optional

from hydra.plugins.launcher import Launcher
from hydra.plugins.sweeper import Sweeper


class HarnessSweeper(Sweeper):
    """Hydra's basic sweep whose jobs are composed and checked once before any runs (:mod:`harness.running.sweeper`)."""

    def __init__(self, max_batch_size: Optional[int] = None, params: Optional[dict] = None) -> None:
        super().__init__()
        self.max_batch_size = max_batch_size
        self.params = dict(params or {})
        self.hydra_context = self.config = self.launcher = None

    def setup(self, *, hydra_context, task_function, config) -> None:
        from hydra.core.plugins import Plugins

        self.hydra_context, self.config = hydra_context, config
        self.launcher = Plugins.instance().instantiate_launcher(
            hydra_context=hydra_context, task_function=task_function, config=config
        )

    def sweep(self, arguments: list[str]) -> Any:
        from harness.running.sweeper import sweep

        return sweep(self, arguments)


class HarnessLauncher(Launcher):
    """The jobs one after the other in this process, a job the sweeper composed not composed again."""

    def __init__(self) -> None:
        self.config = self.hydra_context = self.task_function = None

    def setup(self, *, hydra_context, task_function, config) -> None:
        self.config, self.hydra_context, self.task_function = config, hydra_context, task_function

    def launch(self, job_overrides, initial_job_idx: int):
        from harness.running.sweeper import launch

        return launch(self, job_overrides, initial_job_idx)
