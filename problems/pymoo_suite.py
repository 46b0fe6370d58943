"""pymoo's multi-objective test problems as benchmark problems: ``problem=pymoo problem.name=NAME``.

``name`` is any multi- or many-objective problem of pymoo's ``get_problem`` table (:func:`names`, read from
pymoo at run time: the classes of ``pymoo.problems.multi`` and ``pymoo.problems.many``); ``n_var``, ``n_obj``
and further keywords of the problem's class (``+problem.k=4`` for WFG, ``+problem.difficulty=3`` for
DAS-CMOP) pass through, checked against the class's signature before any job runs (:meth:`config_keys`,
with the config check's did-you-mean message). One ``minimize`` call per run, scored as
:class:`problems.validation.ValidationProblem` scores it (IGD, GD, IGD+, HV, ...) against the reference front
:func:`reference_front` gives, which is, in this order:

1. for the validation problems' names (``zdt1-3``, ``dtlz2``, ``bnh``, ``srn``): their true front
   (:func:`harness.indicators.standard_problems.true_front`), so that ``problem=pymoo problem.name=zdt1`` and
   ``problem=zdt1`` score alike;
2. for DTLZ5, DTLZ6 and DTLZ7: closed forms (:func:`analytic_front`), since pymoo downloads its
   three-objective fronts of them and its DTLZ7 sample keeps dominated points;
3. pymoo's own ``pareto_front()``, with Das-Dennis reference directions sized to about ``n_front_points``
   where it takes them (DTLZ, WFG, C-/DC-DTLZ, MW) and ``n_front_points`` points where it takes a count.
   WFG4-9's front is the concave sphere scaled by ``S_m = 2 m`` (:func:`wfg_sphere`; pymoo samples WFG4-8's
   instead) and WFG1-3's the non-dominated set of a seeded sample of their optimal set (:func:`wfg_sample`), so
   the front is the same in every process;
4. where pymoo's front is a file it would download (:func:`downloads_front`: never asked for here, the result
   must not depend on the network) or it has none: the non-dominated feasible points of a dense grid (10^6 points) over the box
   for problems of at most three variables (TNK, Kursawe, CTP1-8, ...);
5. otherwise none: the indicators are ``nan`` (CarSide, OSY, Welded Beam, MW5, 7, 9, 10, 11, 13 and 14,
   DAS-CMOP, ZCAT, MODAct, inverted DTLZ1; :func:`front_sources` says which for any keywords).

Fronts are computed once per (name, keywords, size) and process.
"""

from __future__ import annotations

import ast
import difflib
import functools
import importlib
import inspect
import itertools
import json
import textwrap

import numpy as np

from harness.checks import ConfigError, require
from harness.indicators.standard_problems import PROBLEMS as VALIDATION_PROBLEMS
from harness.indicators.standard_problems import PymooProblem, dense_front, true_front
from problems.validation import ValidationProblem

#: the modules of pymoo's multi- and many-objective problem classes
FAMILIES = ("pymoo.problems.multi", "pymoo.problems.many")
#: the problem's own keys (its constructor's named arguments)
OWN_KEYS = ("name", "n_var", "n_obj", "n_front_points", "max_evals")
#: evaluations of the dense grid a front of a problem of at most three variables is filtered from
GRID_POINTS = 10**6
#: the seed of WFG1-8's sample of the optimal set (pymoo draws it unseeded)
WFG_SEED = 0
#: n_obj of a problem whose class requires it and the config leaves null (WFG)
DEFAULT_N_OBJ = 2
#: WFG's distance parameter l when n_var is null (Huband et al. 2006: n_var = k + 20)
WFG_L = 20


@functools.cache
def registry() -> dict[str, type]:
    """``name -> class`` of pymoo's ``get_problem`` table, its multi- and many-objective problems only (read from
    the function's source, where the table is a local dict)."""
    from pymoo.problems import get_problem

    tree = ast.parse(textwrap.dedent(inspect.getsource(get_problem)))
    modules = {
        alias.asname or alias.name: node.module
        for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
        for alias in node.names
    }
    tables = [
        node.value for node in ast.walk(tree)
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Dict)
        and any(getattr(target, "id", None) == "PROBLEM" for target in node.targets)
    ]
    if len(tables) != 1:
        raise RuntimeError("pymoo.problems.get_problem has no PROBLEM table any more: see problems/pymoo_suite.py")
    found = {}
    for key, value in zip(tables[0].keys, tables[0].values):
        module = modules.get(getattr(value, "id", None), "")
        if module.startswith(FAMILIES):
            found[key.value] = getattr(importlib.import_module(module), value.id)
    return found


def names() -> list[str]:
    """The names ``problem.name`` takes, in pymoo's order."""
    return list(registry())


def _problem_class(name: str) -> type:
    known = registry()
    if name not in known:
        close = difflib.get_close_matches(str(name), list(known), n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise ConfigError("name", f"unknown pymoo problem {name!r}; {hint}names: {', '.join(known)}")
    return known[name]


def class_keywords(cls) -> dict[str, inspect.Parameter]:
    """The keyword parameters of a pymoo problem class and of its bases up to pymoo's ``Problem`` (whose own,
    such as ``xl`` or ``n_ieq_constr`` of every problem, are the problem's to set)."""
    from pymoo.core.problem import Problem

    found: dict[str, inspect.Parameter] = {}
    own = True  # the class's own __init__; a base's parameters without default are its subclass's to pass
    for klass in cls.__mro__:
        if klass is Problem or not issubclass(klass, Problem):
            break
        if "__init__" in vars(klass):
            params = inspect.signature(klass.__init__).parameters.values()
            for param in params:
                if param.kind in (param.POSITIONAL_OR_KEYWORD, param.KEYWORD_ONLY) and param.name != "self":
                    if not own and param.default is inspect.Parameter.empty:
                        param = param.replace(default=None)
                    found.setdefault(param.name, param)
            if not any(param.kind is param.VAR_KEYWORD for param in params):
                break  # nothing more reaches the bases
            own = False
    return found


def pymoo_options(name: str, n_var: int | None, n_obj: int | None, options: dict) -> dict:
    """The keyword arguments the pymoo class gets: ``n_var`` and ``n_obj`` where set (or required: WFG's
    ``n_obj`` defaults to 2 and its ``n_var`` to ``k + 20``), then the pass-through ``options``; a key the
    class does not take or a required one missing is a :class:`ConfigError` naming it."""
    cls = _problem_class(name)
    accepted = class_keywords(cls)
    for key in options:  # the config check has named these already; this is for Python callers
        require(key in accepted, key, f"not a keyword of pymoo's {cls.__name__} (its keywords: {', '.join(accepted)})")
    kwargs = {}
    for key, value in (("n_obj", n_obj), ("n_var", n_var)):
        if value is not None:
            require(key in accepted, key, f"pymoo's {cls.__name__} has a fixed {key} (it takes no {key}): leave it null")
            kwargs[key] = int(value)
    required = {key for key, param in accepted.items() if param.default is inspect.Parameter.empty}
    if "n_obj" in required and "n_obj" not in kwargs:
        kwargs["n_obj"] = DEFAULT_N_OBJ
    if "n_var" in required and "n_var" not in kwargs:
        k = options.get("k") or (4 if kwargs["n_obj"] == 2 else 2 * (kwargs["n_obj"] - 1))
        kwargs["n_var"] = int(k) + int(options.get("l") or WFG_L)
    kwargs.update(options)
    missing = [key for key in accepted if key in required and key not in kwargs]
    if missing:
        raise ConfigError(missing[0], f"required by pymoo's {cls.__name__}: add it with +problem.{missing[0]}=VALUE")
    return kwargs


def build(name: str, kwargs: dict):
    """pymoo's problem ``name`` built with ``kwargs``; its refusal as a :class:`ConfigError` on ``name``."""
    cls = _problem_class(name)
    try:
        problem = cls(**kwargs)
    except Exception as err:  # noqa: BLE001 - pymoo's checks raise what they raise: one line naming the class
        text = str(err).strip().splitlines()
        shown = ", ".join(f"{k}={v!r}" for k, v in kwargs.items())
        reason = text[0] if text else type(err).__name__
        raise ConfigError("name", f"pymoo's {cls.__name__}({shown}) refused: {reason}") from None
    require(problem.n_obj >= 2, "n_obj", f"must be >= 2 (a multi-objective problem), got {problem.n_obj}")
    require(not problem.n_eq_constr, "name", f"pymoo's {cls.__name__} has equality constraints (the harness has none)")
    return problem


@functools.cache
def downloads_front(cls: type) -> bool:
    """Whether pymoo's front of problems of class ``cls`` is a file it fetches from its server (its
    ``_calc_pareto_front`` loads one through ``pymoo.util.remote.Remote``): such a front is never asked for here,
    so no result depends on the network and nothing is written into pymoo's folder."""
    try:
        return "Remote" in inspect.getsource(cls._calc_pareto_front)
    except (AttributeError, OSError, TypeError):
        return False


def reference_directions(n_obj: int, n_points: int) -> np.ndarray:
    """Das-Dennis directions, their number the closest to ``n_points`` (pymoo's own sizing)."""
    from pymoo.util.ref_dirs import get_reference_directions
    from pymoo.util.reference_direction import get_partition_closest_to_points

    partitions = get_partition_closest_to_points(n_points, n_obj)
    return get_reference_directions("das-dennis", n_obj, n_partitions=partitions)


def _dtlz7_front(n_obj: int, n_points: int) -> np.ndarray:
    """DTLZ7: ``f_M = 2 M - sum_i phi(f_i)``, ``phi(t) = t (1 + sin 3 pi t)``; a point is non-dominated exactly when
    each free ``f_i`` lies where ``phi`` passes its running maximum ([0, 0.2514] and [0.6316, 0.8594]), so the
    front is the product of those sets: an even pick of a fine grid of them per axis, about ``n_points`` in all."""
    t = np.linspace(0.0, 1.0, 100_001)
    phi = t * (1 + np.sin(3 * np.pi * t))
    record = np.maximum.accumulate(phi)
    kept = t[phi >= record]
    per_axis = max(2, round(n_points ** (1 / (n_obj - 1))))
    axis = kept[np.unique(np.linspace(0, len(kept) - 1, per_axis).round().astype(int))]
    free = np.column_stack([a.ravel() for a in np.meshgrid(*[axis] * (n_obj - 1), indexing="ij")])
    last = 2 * n_obj - np.sum(free * (1 + np.sin(3 * np.pi * free)), axis=1)
    return np.column_stack([free, last])


def _dtlz5_curve(n_obj: int, n_points: int) -> np.ndarray:
    """DTLZ5 and DTLZ6: the degenerate curve ``theta_1`` in [0, pi/2], every other angle pi/4 (pymoo's formula
    for any number of objectives but 3, for which it downloads a file)."""
    theta = np.column_stack([np.linspace(0, np.pi / 2, n_points)] + [np.full(n_points, np.pi / 4)] * (n_obj - 2))
    front = np.zeros((n_points, n_obj))
    for i in range(n_obj):
        front[:, i] = np.prod(np.cos(theta[:, : n_obj - 1 - i]), axis=1)
        if i > 0:
            front[:, i] *= np.sin(theta[:, n_obj - 1 - i])
    return front


#: closed forms used instead of pymoo's front
ANALYTIC = {"dtlz5": _dtlz5_curve, "dtlz6": _dtlz5_curve, "dtlz7": _dtlz7_front}


def analytic_front(name: str, n_obj: int, n_points: int) -> np.ndarray:
    return ANALYTIC[name](n_obj, n_points)


def wfg_sphere(n_obj: int, n_points: int) -> np.ndarray:
    """WFG4-9's front (Huband et al. 2006): the concave sphere, objective m scaled by ``S_m = 2 m``, through
    Das-Dennis directions."""
    directions = reference_directions(n_obj, n_points)
    return directions / np.linalg.norm(directions, axis=1, keepdims=True) * (2.0 * np.arange(1, n_obj + 1))


def wfg_sample(problem, n_points: int) -> np.ndarray:
    """WFG1-3's front: the non-dominated set of their Pareto-optimal set sampled (Huband et al. 2006: every
    distance parameter at 0.35 of its range, the position parameters free: every corner of their box and a
    sample, WFG1's drawn as ``u^50``, as pymoo draws them, to reach its flat, biased region), seeded with :data:`WFG_SEED`, evaluated through pymoo's
    public ``evaluate``; thinned evenly to about ``n_points``."""
    from pymoo.problems.many.wfg import WFG1

    from harness.indicators.dominance import nondominated_mask

    rng = np.random.default_rng(WFG_SEED)
    k, n = problem.k, problem.n_var
    position = rng.random((max(20 * n_points, 20_000), k))
    if isinstance(problem, WFG1):
        position = position ** 50.0
    corners = np.array(list(itertools.product((0.0, 1.0), repeat=k)))  # the front's extremes, as pymoo adds them
    position = np.vstack([corners, position])
    X = np.column_stack([position, np.full((len(position), n - k), 0.35)]) * problem.xu
    F = np.asarray(problem.evaluate(X, return_values_of=["F"]), dtype=float)
    front = F[nondominated_mask(F)]
    front = front[np.lexsort(front.T[::-1])]
    keep = np.unique(np.linspace(0, len(front) - 1, min(n_points, len(front))).round().astype(int))
    return front[keep]


def _pymoo_front(problem, n_points: int) -> np.ndarray | None:
    """pymoo's ``pareto_front()`` sized to about ``n_points``, or ``None`` where it has none here."""
    from pymoo.problems.many.wfg import WFG, WFG4, WFG5, WFG6, WFG7, WFG8, WFG9

    params = inspect.signature(type(problem)._calc_pareto_front).parameters
    if "ref_dirs" in params:
        kwargs = {"ref_dirs": reference_directions(problem.n_obj, n_points)}
    elif "n_pareto_points" in params:
        kwargs = {"n_pareto_points": n_points}
    elif "n_points" in params:
        kwargs = {"n_points": n_points}
    else:
        kwargs = {}
    if isinstance(problem, WFG4 | WFG5 | WFG6 | WFG7 | WFG8 | WFG9):
        return wfg_sphere(problem.n_obj, n_points)
    if isinstance(problem, WFG):
        return wfg_sample(problem, n_points)
    if downloads_front(type(problem)):
        return None
    try:
        front = problem.pareto_front(**kwargs)
    except Exception:  # noqa: BLE001 - pymoo's front is broken for these keywords (inverted DTLZ1's)
        return None
    if front is None:
        return None
    front = np.asarray(front, dtype=float)
    if front.ndim != 2 or front.shape[1] != problem.n_obj or len(front) == 0 or not np.isfinite(front).all():
        return None
    return front


@functools.lru_cache(maxsize=32)
def _front(name: str, kwargs_json: str, n_points: int) -> tuple[np.ndarray | None, str]:
    problem = build(name, json.loads(kwargs_json))
    if name in VALIDATION_PROBLEMS:
        front, source = true_front(name, n_points, PymooProblem(problem)), "validation"
    elif name in ANALYTIC:
        front, source = analytic_front(name, problem.n_obj, n_points), "analytic"
    else:
        front, source = _pymoo_front(problem, n_points), "pymoo"
        if front is None and problem.n_var <= 3:
            per_axis = round(GRID_POINTS ** (1 / problem.n_var))
            with np.errstate(all="ignore"):  # CTP's objectives are 0/0 at some grid points
                front, source = dense_front(PymooProblem(problem), per_axis), "grid"
        if front is None or len(front) == 0:
            return None, "none"
    front = np.array(front, dtype=float)
    front.setflags(write=False)  # shared by every problem of this process with these keywords
    return front, source


def reference_front(name: str, kwargs: dict, n_points: int = 1000) -> tuple[np.ndarray | None, str]:
    """``(front, source)``: the reference front of pymoo's problem ``name`` built with ``kwargs`` and how it was
    made (``validation``, ``analytic``, ``pymoo``, ``grid``; ``none`` with ``front`` None): see the module."""
    return _front(name, json.dumps(kwargs, sort_keys=True), int(n_points))


def front_sources(n_points: int = 100) -> dict[str, str]:
    """``name -> source`` of the reference front of every name with pymoo's default keywords (those a name
    requires, such as DAS-CMOP's ``difficulty``, left out: ``"needs KEY"``)."""
    sources = {}
    for name in names():
        try:
            sources[name] = reference_front(name, pymoo_options(name, None, None, {}), n_points)[1]
        except ConfigError as err:
            sources[name] = f"needs {err.key}" if "required" in err.message else f"unavailable: {err.message}"
    return sources


class PymooSuiteProblem(ValidationProblem):
    """One ``minimize`` call on any of pymoo's multi-objective test problems, scored against its reference front.

    Parameters
    ----------
    name : a name of pymoo's ``get_problem`` with two or more objectives (:func:`names`).
    n_var : number of decision variables; ``None`` keeps pymoo's default (WFG: ``k + 20``).
    n_obj : number of objectives, where the class takes it; ``None`` keeps pymoo's default (WFG: 2).
    n_front_points : about the size of the reference front (see the module for how each is made).
    max_evals : the evaluation budget of the run's one ``minimize`` call; ``None`` leaves it to the
        optimizer's own settings.
    **options : further keyword arguments of the pymoo class (``k``, ``l``, ``alpha``, ``difficulty``...).
    """

    version = "1"

    def __init__(
        self,
        name: str,
        n_var: int | None = None,
        n_obj: int | None = None,
        n_front_points: int = 1000,
        max_evals: int | None = None,
        **options,
    ):
        require(n_var is None or n_var >= 1, "n_var", f"must be >= 1 or null, got {n_var}")
        require(n_obj is None or n_obj >= 2, "n_obj", f"must be >= 2 or null, got {n_obj}")
        require(n_front_points >= 2, "n_front_points", f"must be >= 2, got {n_front_points}")
        require(max_evals is None or max_evals >= 1, "max_evals", f"must be >= 1 or null, got {max_evals}")
        kwargs = pymoo_options(name, n_var, n_obj, options)
        self.name = name
        self.problem = PymooProblem(build(name, kwargs), max_evals)
        self.reference_front, self.front_source = reference_front(name, kwargs, n_front_points)
        self.problem.front = self.reference_front

    @classmethod
    def config_keys(cls, config: dict) -> list[str]:
        """Every key a config may have: the problem's own, then the keywords of the pymoo class
        ``config["name"]`` names (the config check calls this when a config has keys of the second kind)."""
        extra = [key for key in class_keywords(_problem_class(config.get("name"))) if key not in OWN_KEYS]
        return list(OWN_KEYS) + sorted(extra)
