"""``python -m harness [overrides] [-m|--multirun]``.

Stock Hydra only accepts ``-m`` before the overrides; users put it anywhere
(``python -m harness optimizer=nsga2 -m 'seed=range(3)'``), so it is moved to the front first.
Output directories must not depend on a worker's working directory (Ray workers have their own), so
relative ``hydra.run.dir`` / ``hydra.sweep.dir`` values are made absolute, and ``launch_dir`` (where the
default ``results/`` lives) is set to the directory the command was typed in.
"""

from __future__ import annotations

import os
import sys

MULTIRUN_FLAGS = ("-m", "--multirun")
OUTPUT_DIR_KEYS = ("hydra.run.dir=", "hydra.sweep.dir=")


def _absolute_output_dir(arg: str) -> str:
    for key in OUTPUT_DIR_KEYS:
        if arg.startswith(key) and not os.path.isabs(arg[len(key):]) and "${" not in arg:
            return key + os.path.abspath(arg[len(key):])
    return arg


def normalize_argv(argv: list[str]) -> list[str]:
    """Move ``-m``/``--multirun`` (wherever it stands) right after the program name."""
    program, rest = argv[:1], argv[1:]
    flags = [a for a in rest if a in MULTIRUN_FLAGS]
    others = [_absolute_output_dir(a) for a in rest if a not in MULTIRUN_FLAGS]
    if not any(a.startswith("launch_dir=") for a in others):
        others.append(f"launch_dir={os.getcwd()}")
    return program + flags[:1] + others


def main() -> None:
    sys.argv = normalize_argv(sys.argv)
    from harness import app

    try:
        app.task()
    except KeyboardInterrupt:
        where = f" into {app.sweep_dir}" if app.sweep_dir else ""
        print(f"\ninterrupted: finished jobs kept their records; rerun the same command{where} to finish", file=sys.stderr)
        sys.exit(130)
    if app.failures:
        sys.exit(1)


if __name__ == "__main__":
    main()
