"""The evaluation budget of a task: how many evaluations one ``minimize`` call may spend.

The budget belongs to the task, never to the optimizer: a problem carries it as ``MOProblem.max_evals``
(``None``: the optimizer's own settings decide), the runner's counting wrapper
(:class:`harness.running.measure.CountingProblem`) refuses any evaluation past it, and an optimizer plugin spends it
(every bundled one spends it exactly). :func:`batch_sizes` is the schedule a population-based plugin can
follow: the initial population, then one batch per iteration, the last one truncated.
"""

from __future__ import annotations


class BudgetExceeded(RuntimeError):
    """A plugin asked for evaluations past the problem's ``max_evals``; ``str()`` is one line naming both."""


def validated_budget(max_evals) -> int | None:
    """``max_evals`` as a positive int, or ``None``; ValueError naming the fault."""
    if max_evals is None:
        return None
    if isinstance(max_evals, bool) or int(max_evals) != max_evals or max_evals < 1:
        raise ValueError(f"max_evals must be a positive integer or None, got {max_evals!r}")
    return int(max_evals)


def batch_sizes(pop_size: int, n_iter: int, max_evals: int | None) -> list[int]:
    """Rows per ``evaluate`` call of a population-based optimizer: ``[initial, iteration 1, ..., iteration T]``.

    Without a budget: ``pop_size`` for the initial population and for each of ``n_iter`` iterations. With one,
    as many iterations as the budget pays for, the last batch truncated, so that the sizes sum to
    ``max_evals`` exactly (``n_iter`` is then not used); a budget below ``pop_size`` buys only part of the
    initial population. 1100 at ``pop_size = 100`` gives the initial 100 and 10 iterations of 100.
    """
    if max_evals is None:
        return [pop_size] * (n_iter + 1)
    initial = min(pop_size, max_evals)
    full, last = divmod(max_evals - initial, pop_size)
    return [initial] + [pop_size] * full + ([last] if last else [])
