"""Parameter checks with messages that name the offending key.

Plugins call :func:`require` in ``__init__``; the runner turns a :class:`ConfigError` into one line that
names the config group too (``optimizer.pop_size: must be >= 2, got 1``).
"""

from __future__ import annotations


class ConfigError(ValueError):
    """A configuration value is impossible; ``key`` names it (without the group prefix)."""

    def __init__(self, key: str, message: str):
        self.key = key
        self.message = message
        super().__init__(f"{key}: {message}")


def require(condition: bool, key: str, message: str) -> None:
    """Raise :class:`ConfigError` for ``key`` unless ``condition`` holds."""
    if not condition:
        raise ConfigError(key, message)


def require_range(low: float, high: float, key: str) -> None:
    """A ``[low, high]`` range must not be empty."""
    require(low <= high, key, f"empty range: min {low:g} > max {high:g}")


def require_probability(p: float, key: str) -> None:
    require(0.0 <= p <= 1.0, key, f"must be a probability in [0, 1], got {p:g}")
