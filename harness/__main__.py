"""``python -m harness [overrides] [-m|--multirun]``.

Stock Hydra only accepts ``-m`` before the overrides; users put it anywhere
(``python -m harness optimizer=nsga2 -m 'seed=range(3)'``), so it is moved to the front first.
Output directories must not depend on a worker's working directory (Ray workers have their own), so
relative ``hydra.run.dir`` / ``hydra.sweep.dir`` values are made absolute, and ``launch_dir`` (where the
default ``results/`` lives) is set to the directory the command was typed in. Before Hydra makes any folder,
every job of the command is composed and checked (:mod:`harness.running.preflight`), so a config error is one line and
leaves nothing behind. ``--help`` is the harness's own page (:mod:`harness.running.help`); Hydra's is ``--hydra-help``.
"""

from __future__ import annotations

import os
import sys

MULTIRUN_FLAGS = ("-m", "--multirun")
HELP_FLAGS = ("-h", "--help")
OUTPUT_DIR_KEYS = ("hydra.run.dir=", "hydra.sweep.dir=")


def _absolute_output_dir(arg: str) -> str:
    for key in OUTPUT_DIR_KEYS:
        if arg.startswith(key) and not os.path.isabs(arg[len(key):]) and "${" not in arg:
            return key + os.path.abspath(arg[len(key):])
    return arg


def normalize_argv(argv: list[str]) -> list[str]:
    """Move ``-m``/``--multirun`` (wherever it stands) right after the program name; add ``launch_dir`` (the
    directory the command was typed in) and, for a multirun, a new ``sweep_id`` (this command's jobs)."""
    program, rest = argv[:1], argv[1:]
    flags = [a for a in rest if a in MULTIRUN_FLAGS]
    others = [_absolute_output_dir(a) for a in rest if a not in MULTIRUN_FLAGS]
    # Hydra's own help composes its config without ours, which has no launch_dir
    if not any(a.startswith("launch_dir=") for a in others) and "--hydra-help" not in others:
        others.append(f"launch_dir={os.getcwd()}")
    if flags and not any(a.startswith("sweep_id=") for a in others):  # this command's jobs, for its counts
        from harness.running.ledger import new_sweep_id

        others.append(f"sweep_id={new_sweep_id()}")
    return program + flags[:1] + others


def parse_command(argv: list[str]):
    """The :class:`harness.running.preflight.Command` of a normalized command line, or ``None`` when it asks Hydra for
    something other than running jobs (``--cfg``, ``--info``, ``--hydra-help``, shell completion ...)."""
    from harness.running.preflight import Command

    command, rest = Command(overrides=[]), argv[1:]
    i = 0
    while i < len(rest):
        arg = rest[i]
        name, has_value, value = arg.partition("=")
        if arg in MULTIRUN_FLAGS:
            command.multirun = True
        elif not arg.startswith("-"):
            command.overrides.append(arg)
        elif name in ("--config-dir", "-cd", "--config-name", "-cn"):
            if not has_value:
                i += 1
                value = rest[i] if i < len(rest) else ""
            if name in ("--config-dir", "-cd"):
                command.config_dirs.append(value)
            else:
                command.config_name = value
        else:
            return None
        i += 1
    return command


def preflight(argv: list[str]) -> str | None:
    """The command's config error as one line (``error: optimizer.pop_size: must be >= 2, got 1``), or None."""
    command = parse_command(argv)
    if command is None:
        return None
    from hydra.errors import HydraException

    from harness.checks import ConfigError
    from harness.running.preflight import CommandError, check_command, one_line

    try:
        check_command(command)
    except (ConfigError, CommandError) as err:
        return f"error: {err}"
    except HydraException as err:
        return f"error: {one_line(err)}"
    return None


def main() -> None:
    if any(arg in HELP_FLAGS for arg in sys.argv[1:]):
        from harness.running.help import help_text

        print(help_text(), end="")
        return
    sys.argv = normalize_argv(sys.argv)
    problem = preflight(sys.argv)
    if problem:
        print(problem, file=sys.stderr)
        sys.exit(2)
    from harness.running import app
    from harness.running.multirun import SweepRun

    with SweepRun() as run:
        try:
            app.task()
        except KeyboardInterrupt:
            run.stop_progress()
            where = f" into {run.sweep_dir}" if run.sweep_dir else ""
            print(f"\ninterrupted: finished jobs kept their records; rerun the same command{where} to finish",
                  file=sys.stderr)
            sys.exit(130)
    if run.error is not None:
        print(f"error: {run.error}", file=sys.stderr)
        sys.exit(2)
    if run.failures:
        sys.exit(1)


if __name__ == "__main__":
    main()
