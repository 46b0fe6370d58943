"""Any of pymoo's multi-objective algorithms as a plugin: ``optimizer=pymoo optimizer.algorithm=NAME``.

``algorithm`` names one of :data:`ALGORITHMS` (pymoo 0.6.2's classes); further keyword arguments of that class
pass through (``+optimizer.n_neighbors=15`` for MOEA/D, ``+optimizer.n_offsprings=1`` for a steady-state
SMS-EMOA), checked against its signature so that a misspelled one is named. What the adapter sets itself:

- ``pop_size`` (where the class takes one) and, for the algorithms that need them, reference directions made
  for the problem's number of objectives: Das-Dennis directions with the most partitions whose count does not
  exceed ``pop_size`` (100 directions for two objectives, 91 for three at ``pop_size = 100``); MOEA/D's
  population is their count;
- the seed, drawn from the ``rng`` passed in (pymoo >= 0.6.2 keeps no global random state: its algorithms
  draw from their own ``numpy.random.Generator``);
- the budget: with ``problem.max_evals`` set, generations run until it is spent exactly, the last
  generation's offspring truncated (``n_offsprings`` set to what is left, so the survival still sees them);
  without one, ``n_iter`` generations after the initial population, ``pop_size * (n_iter + 1)`` evaluations
  (pymoo's ``("n_gen", n_iter + 1)``: pymoo counts the initial population as generation 1);
- duplicate elimination (``eliminate_duplicates``, pymoo's default True): see docs/optimizers.md for what
  it costs on the 3-variable step problem and what switching it off changes;
- a warm start (``warm_start=true``, :mod:`optimizers.warm_start`): the initial population handed to the
  class as its ``sampling=`` array, drawn uniformly from the ``rng`` passed in (after the seed) with its first
  rows replaced by seeds from the previous call's front; a cold call keeps pymoo's own sampling.

The answer is pymoo's optimum of the last population (its feasible non-dominated members, or its least
infeasible member when none is feasible; RVEA's niche representatives filtered to their non-dominated set)
with ``F`` and ``G`` as the problem gave them.

pymoo is imported when the first problem is solved (or when pass-through options are checked), never
when the plugin is configured without them: a config error elsewhere costs no pymoo import.
"""

from __future__ import annotations

import copy
import functools
import importlib
import inspect
import math
from dataclasses import dataclass

import numpy as np

from harness.api import Front, MOProblem
from harness.checks import ConfigError, require
from harness.indicators.dominance import constrained_nondominated_mask
from optimizers.warm_start import initial_population


@dataclass(frozen=True)
class Algorithm:
    """A pymoo algorithm class (``module:Class``) and what the adapter must give it."""

    target: str
    ref_dirs: bool = False  # needs reference directions
    pop_size: bool = True  # takes pop_size (MOEA/D's population is its number of directions)
    duplicates: bool = True  # takes eliminate_duplicates (MOEA/D never eliminates)
    constraints: bool = True  # handles inequality constraints

    def load(self):
        module, _, name = self.target.partition(":")
        return getattr(importlib.import_module(module), name)


_MOO = "pymoo.algorithms.moo."
#: the algorithms the adapter runs (every one passes the conformance suite or has its failures listed)
ALGORITHMS = {
    "nsga2": Algorithm(_MOO + "nsga2:NSGA2"),
    "nsga3": Algorithm(_MOO + "nsga3:NSGA3", ref_dirs=True),
    "unsga3": Algorithm(_MOO + "unsga3:UNSGA3", ref_dirs=True),
    "moead": Algorithm(_MOO + "moead:MOEAD", ref_dirs=True, pop_size=False, duplicates=False, constraints=False),
    "smsemoa": Algorithm(_MOO + "sms:SMSEMOA"),
    "rvea": Algorithm(_MOO + "rvea:RVEA", ref_dirs=True),
    "agemoea": Algorithm(_MOO + "age:AGEMOEA"),
    "agemoea2": Algorithm(_MOO + "age2:AGEMOEA2"),
    "ctaea": Algorithm(_MOO + "ctaea:CTAEA", ref_dirs=True, pop_size=False),
    "spea2": Algorithm(_MOO + "spea2:SPEA2"),
}

#: the adapter's own keys (its constructor's named arguments)
OWN_KEYS = ("algorithm", "pop_size", "n_iter", "eliminate_duplicates")
#: keywords the adapter sets itself, not passed through
_OWN = {"pop_size", "ref_dirs", "eliminate_duplicates", "seed", "termination", "verbose", "output", "display",
        "callback", "save_history", "evaluator", "archive", "return_least_infeasible"}


def _pymoo_keywords(cls) -> set[str]:
    """The keywords of a pymoo class and of its bases (each base's ``**kwargs`` swallows any other name), less
    those the adapter sets itself."""
    accepted = set()
    for klass in cls.__mro__:
        if "__init__" in vars(klass):
            accepted |= {
                name for name, p in inspect.signature(klass.__init__).parameters.items()
                if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) and name != "self"
            }
    return accepted - _OWN


class _AsPymoo:
    """A harness ``MOProblem`` seen through pymoo's vectorized ``Problem`` interface (built on first use,
    since its base class is pymoo's)."""

    @staticmethod
    @functools.cache
    def cls():
        from pymoo.core.problem import Problem

        class AsPymoo(Problem):
            def __init__(self, problem: MOProblem):
                super().__init__(
                    n_var=problem.n_var, n_obj=problem.n_obj, n_ieq_constr=problem.n_ieq, xl=problem.xl, xu=problem.xu
                )
                self.problem = problem

            def _evaluate(self, X, out, *args, **kwargs):
                F, G = self.problem.evaluate(X)
                out["F"] = F
                if self.problem.n_ieq:
                    out["G"] = G

        return AsPymoo


def reference_directions(n_obj: int, at_most: int) -> np.ndarray:
    """Das-Dennis directions with the most partitions whose count ``C(p + n_obj - 1, n_obj - 1)`` is at most
    ``at_most`` (at least one partition); a fresh copy (pymoo's survivals write into theirs)."""
    return _reference_directions(n_obj, at_most).copy()


@functools.lru_cache(maxsize=64)
def _reference_directions(n_obj: int, at_most: int) -> np.ndarray:
    from pymoo.util.ref_dirs import get_reference_directions

    partitions = 1
    while math.comb(partitions + 1 + n_obj - 1, n_obj - 1) <= at_most:
        partitions += 1
    return get_reference_directions("das-dennis", n_obj, n_partitions=partitions)


class PymooAlgorithm:
    """A pymoo multi-objective algorithm behind the harness contract.

    Parameters
    ----------
    algorithm : one of ``nsga2, nsga3, unsga3, moead, smsemoa, rvea, agemoea, agemoea2, ctaea, spea2``.
    pop_size : population size (>= 2); for the reference-direction algorithms the directions are at most this
        many (MOEA/D's and C-TAEA's population is their count).
    n_iter : generations after the initial population when the task sets no budget (>= 1).
    eliminate_duplicates : pymoo's duplicate elimination in mating (its default); ignored by MOEA/D, which
        has none.
    **options : further keyword arguments of the pymoo class (numbers, strings, booleans), passed through.
    """

    def __init__(
        self,
        algorithm: str = "nsga2",
        pop_size: int = 100,
        n_iter: int = 10,
        eliminate_duplicates: bool = True,
        **options,
    ):
        require(algorithm in ALGORITHMS, "algorithm", f"must be one of {', '.join(ALGORITHMS)}, got {algorithm!r}")
        require(pop_size >= 2, "pop_size", f"must be >= 2, got {pop_size}")
        require(n_iter >= 1, "n_iter", f"must be >= 1, got {n_iter}")
        require(isinstance(eliminate_duplicates, bool), "eliminate_duplicates", f"must be true or false, got {eliminate_duplicates!r}")
        self.algorithm = algorithm
        self.pop_size = int(pop_size)
        self.n_iter = int(n_iter)
        self.eliminate_duplicates = bool(eliminate_duplicates)
        self.options = dict(options)
        if self.options:
            self._check_options()

    @property
    def expected_failed_checks(self) -> dict[str, str]:
        """The conformance checks (:mod:`harness.testing`) this pymoo algorithm fails, with the cause."""
        if self.algorithm == "moead":
            reason = "pymoo's MOEA/D handles no constraints (MOEAD._setup asserts it); the adapter refuses them"
            return dict.fromkeys(("front", "feasible", "evaluated_in_bounds", "infeasible"), reason)
        if self.algorithm == "smsemoa":
            return {"spread": "pymoo's SMS-EMOA on ZDT2 at 5500 evaluations holds the end f1 = 0 only (18% of the "
                    "f1 extent, median of 3 seeds; 99% at 11000)"}
        return {}

    @classmethod
    def config_keys(cls, config: dict) -> list[str]:
        """Every key a config of the adapter may have: its own, then the keywords of the pymoo class that
        ``config["algorithm"]`` names (the config check calls this when a config has keys of the second kind)."""
        algorithm = config.get("algorithm", "nsga2")
        require(algorithm in ALGORITHMS, "algorithm", f"must be one of {', '.join(ALGORITHMS)}, got {algorithm!r}")
        return list(OWN_KEYS) + sorted(_pymoo_keywords(ALGORITHMS[algorithm].load()))

    def _check_options(self) -> None:
        """Every pass-through option must be a keyword of the pymoo class or of its bases (their ``**kwargs``
        swallow any other name silently)."""
        cls = ALGORITHMS[self.algorithm].load()
        accepted = _pymoo_keywords(cls)
        for key in self.options:
            if key in _OWN:
                raise ConfigError(key, f"is set by the adapter, not passed to pymoo's {cls.__name__}")
            if key not in accepted:
                raise ConfigError(
                    key,
                    f"not a key of the pymoo adapter ({', '.join(OWN_KEYS)}) nor a keyword of pymoo's "
                    f"{cls.__name__} (its keywords: {', '.join(sorted(accepted))})",
                )

    def population_size(self, problem: MOProblem) -> int:
        """The initial population's size on ``problem``: ``pop_size``, or the number of reference directions
        for the classes whose population is theirs (MOEA/D, C-TAEA)."""
        if ALGORITHMS[self.algorithm].pop_size:
            return self.pop_size
        return len(_reference_directions(problem.n_obj, self.pop_size))

    def _build(self, problem: MOProblem, sampling: np.ndarray | None = None):
        spec = ALGORITHMS[self.algorithm]
        if problem.n_ieq and not spec.constraints:
            raise ConfigError(
                "optimizer.algorithm", f"pymoo's {self.algorithm} handles no constraints; this problem has {problem.n_ieq}"
            )
        kwargs = dict(self.options)
        if spec.ref_dirs:
            kwargs["ref_dirs"] = reference_directions(problem.n_obj, self.pop_size)
        if spec.pop_size:
            kwargs["pop_size"] = self.pop_size
        if spec.duplicates:
            kwargs["eliminate_duplicates"] = self.eliminate_duplicates
        if sampling is not None:  # pymoo takes an array as the initial population itself
            kwargs["sampling"] = sampling
        # a copy, as pymoo's own minimize makes: the classes' default operators are single objects shared by
        # every instance, and some keep state (SPEA2's survival its normalisation) from one run to the next
        return copy.deepcopy(spec.load()(**kwargs))

    #: the initial population takes seeds from the previous call's front (optimizers.warm_start)
    supports_warm_start = True

    def minimize(self, problem: MOProblem, rng: np.random.Generator, warm_start: Front | None = None) -> Front:
        from pymoo.core.individual import Individual

        seed = int(rng.integers(2**31 - 1))
        sampling = None
        if warm_start is not None:
            sampling = initial_population(rng, self.population_size(problem), problem.xl, problem.xu, warm_start)
        algorithm = self._build(problem, sampling)
        budget = problem.max_evals
        pymoo_problem = _AsPymoo.cls()(problem)
        offspring = getattr(algorithm, "n_offsprings", None) or algorithm.pop_size
        if budget is None:
            n_gen = self.n_iter + 1
        else:  # RVEA's schedule reads the generation count: the generations the budget pays for
            n_gen = 1 + max(1, math.ceil((budget - algorithm.pop_size) / offspring))
        algorithm.setup(pymoo_problem, termination=("n_gen", n_gen), seed=seed, verbose=False)
        spent = 0
        while algorithm.has_next() if budget is None else spent < budget:
            if budget is not None and algorithm.is_initialized and hasattr(algorithm, "n_offsprings"):
                algorithm.n_offsprings = min(offspring, budget - spent)  # the last generation's, truncated
            infills = algorithm.ask()
            if infills is None:  # the mating found no new offspring (all duplicates)
                break
            size = 1 if isinstance(infills, Individual) else len(infills)  # MOEA/D asks for one at a time
            if size == 0:
                break
            if budget is not None and size > budget - spent:  # a budget below the initial population
                infills, size = infills[: budget - spent], budget - spent
            algorithm.evaluator.eval(pymoo_problem, infills, algorithm=algorithm)
            algorithm.tell(infills=infills)
            spent += size
        opt = algorithm.opt
        X, F = np.asarray(opt.get("X"), dtype=float), np.asarray(opt.get("F"), dtype=float)
        G = np.asarray(opt.get("G"), dtype=float) if problem.n_ieq else np.zeros((len(X), 0))
        # pymoo's optimum is not always non-dominated (RVEA's is its niches' representatives): the contract's is
        keep = constrained_nondominated_mask(F, G)
        return Front(X[keep], F[keep], G[keep])
