"""The online pipeline's run loops: select -> adapt once -> plan from scratch on failure.

Readings and choices:

* Random numbers: the adaptation trial is keyed by (seed, ``stream``, problem id, primitive
  id, ``trial``); the default stream ``"online"`` differs from the cost streams, so the
  online attempt is a fresh trial, not one of the 100 that estimated the failure rates.
  The planners are seeded per problem with ``derive_seed(seed, "online-plan", problem id)``
  (:func:`plan_seed`), the same in the fallback and in the baseline, so a fallback plan *is*
  the baseline plan of that problem (up to PRM*'s timing nondeterminism).
* Times are wall clock (``time.perf_counter``) around each stage, including its Python
  overhead; one untimed warm-up per run loads the numba kernels and OMPL first, so no
  problem pays for compilation or imports.
* Selection is a callable ``select(i) -> primitive index`` (``i`` = position in
  ``problems``), so feature-space selectors and collision-count selectors (which need the
  geometry) run through the same loop; :func:`make_select_fn` builds it.
* The robot is a :class:`~primsel.motion.domain.MotionDomain` (an
  :class:`~primsel.motion.arm.Arm` is taken as the planar-arm domain of that arm):
  problems and paths are the domain's, adapted by ``domain.adapt_once`` and planned by
  :func:`~primsel.motion.planning.plan` in the domain. The collision-count selectors count
  collisions of the planar arm and refuse other domains.
* Planners (:mod:`primsel.online.planners`, which also holds the from-scratch
  baselines; :func:`run_planner_baseline` and :func:`plan_seed` are re-exported here): the
  fallback is :func:`primsel.motion.planning.plan` with ``planner="prmstar"`` (for
  ``plan_time_s``, or to a fixed roadmap size; the default) or ``planner="rrtconnect"``
  (stopped at the first solution, ``plan_time_s`` only a cap); both simplify and verify the
  path with the domain's ``path_is_valid`` (for the arm: every motion certified free).
* Simplified lengths (``simplify=True``): an adapted solution is shortcut with
  :func:`~primsel.motion.planning.simplify_path`, the calls ``plan`` applies to its own
  paths, after the timed stages (its time is ``simplify_s``), so the pipeline's shortest
  deliverable path can be set against a planner's.
* Certification of an adaptation: the adaptation decides success with checks at its
  resolution e (the paper's semantics, which the failure-rate costs keep). An adapted path
  is returned as a solution only when it also passes ``domain.path_is_valid`` (for the arm
  every dense motion certified free, :mod:`primsel.motion.certify`); one that passed at e
  but is not certified falls back to planning like a failed adaptation and is counted
  (``adapt_certified`` False with ``adapt_success`` True). Its time is part of
  ``adapt_s``.

Every OMPL object stays inside :mod:`primsel.motion.planning`; only numpy arrays and dicts
leave.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np

from primsel.motion.domain import MotionDomain
from primsel.motion.planning import PLANNERS, path_length, simplify_path
from primsel.online.planners import (
    check_planner,
    check_problems,
    plan_seed,
    run_planner,
    run_planner_baseline,
    warm_adaptation,
    warm_planner,
)
from primsel.selection.simple import RandomSelector

# --------------------------------------------------------------------------- selection


def _is_geometry_selector(selector) -> bool:
    """True for a selector that reads the library's paths and the problems, not features
    (the collision-count selectors: ``prepare`` and ``select_problems``)."""
    return hasattr(selector, "prepare") and hasattr(selector, "select_problems")


def make_select_fn(
    selector,
    *,
    X=None,
    paths: Sequence[np.ndarray] | None = None,
    problems: Sequence | None = None,
    domain: MotionDomain | None = None,
    query_ids=None,
) -> Callable[[int], int]:
    """A ``select(i) -> primitive index`` callable for the i-th online problem.

    Parameters
    ----------
    selector : selector or callable
        * a :class:`~primsel.selection.base.PrimitiveSelector` (anything with
          ``select(X)`` taking features): ``select(i)`` runs ``selector.select(X[i:i+1])``,
          one query as online (a global metric queries its k-d tree);
        * a selector of the geometry, with ``prepare(paths, problems, domain, query_ids)``
          and ``select_problems`` (the collision-count selectors of
          :mod:`primsel.selection.collision_count`, Lightning and the full scan, which
          need the planar_arm domain): its ``prepare`` densifies the library and makes
          Lightning's candidate draws here, outside any timing, as ``select_problems``
          does; ``select(i)`` is then the timed part of ``select_problems`` for problem i
          (obstacle tables, invalid-state counts, argmin), with the same result;
        * the ``random`` learner: its draw depends only on the number of queries (one
          query always gets the same primitive), so the selection of all of ``X`` is
          drawn once here, as in the study's evaluation, and ``select(i)`` returns its
          i-th entry;
        * a plain callable ``select(i) -> index``, returned unchanged.
    X : (n, d) array, optional
        The problems' features (feature-space selectors).
    paths : sequence of (m_j, state_dim) arrays, optional
        The library's waypoint paths (geometry selectors).
    problems : sequence, optional
        The online problems of ``domain`` (geometry selectors).
    domain : MotionDomain, optional
        The robot (geometry selectors: needed, and it must be the planar_arm domain).
    query_ids : sequence of int, optional
        The problems' stable ids, keying Lightning's candidate draw (default 0..n-1).

    Returns
    -------
    callable
        ``select(i) -> int``, the library index chosen for problem ``i``.
    """
    if _is_geometry_selector(selector):
        if paths is None or problems is None or domain is None:
            raise ValueError("a collision-count selector needs paths, problems and the domain")
        query = selector.prepare(paths, problems, domain, query_ids)

        def select_cc(i: int) -> int:
            return query(i)[0]

        return select_cc
    if hasattr(selector, "select"):
        if X is None:
            raise ValueError("a feature-space selector needs the features X")
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2:
            raise ValueError(f"X must be (n, d), got shape {X.shape}")
        if isinstance(selector, RandomSelector):
            # RandomSelector's draw depends only on the number of queries, so one query at
            # a time would give the same primitive for every problem; draw for the whole
            # set once (the study's evaluation does the same) and hand out its entries.
            drawn = np.asarray(selector.select(X), dtype=np.int64)

            def select_random(i: int) -> int:
                return int(drawn[i])

            return select_random

        def select_feat(i: int) -> int:
            return int(selector.select(X[i : i + 1])[0])

        return select_feat
    if callable(selector):
        return selector
    raise TypeError(
        "selector must be a PrimitiveSelector, a CollisionCountSelector or a callable "
        f"select(i) -> index, got {type(selector).__name__}"
    )


# --------------------------------------------------------------------------- pipeline


def run_online(
    selector,
    problems: Sequence,
    problem_ids=None,
    X=None,
    paths: Sequence[np.ndarray | None] | None = None,
    domain: MotionDomain | None = None,
    *,
    adapt_params=None,
    plan_time_s: float = 1.0,
    seed: int = 0,
    fallback: str | None = "prmstar",
    stream: str = "online",
    trial: int = 0,
    warmup: bool = True,
    return_paths: bool = False,
    progress: Callable[[int, dict], None] | None = None,
    fallback_vertices: int | None = None,
    simplify: bool = False,
) -> dict:
    """Run select -> adapt once -> (on failure) plan from scratch on every problem.

    Parameters
    ----------
    selector : selector or callable
        A selector object or a callable ``select(i)``; an object is wrapped by
        :func:`make_select_fn` with ``X``, ``paths``, ``problems``, ``domain`` and
        ``problem_ids``.
    problems : sequence of n problems
        The online problems (of ``domain``).
    problem_ids : (n,) int array, optional
        Their stable ids, keying the adaptation and planner random numbers (default 0..n-1).
    X : (n, d) array, optional
        Their features (feature-space selectors).
    paths : sequence of (m_j, state_dim) arrays
        The library's waypoint paths (index = primitive id).
    domain : MotionDomain
        The robot (required; its default only keeps the positional order).
    adapt_params : object, optional
        The adaptation's settings, ``domain.adapt_params`` of a ``motion.adapt`` section
        (its round budget and resolution e); None: the domain's defaults.
    plan_time_s : float
        The PRM* fallback's time, or RRTConnect's cap.
    seed : int
        Seed of the adaptation trial and (through :func:`plan_seed`) of the planner.
    fallback : {"prmstar", "rrtconnect", None}
        The planner run when the adaptation fails; None: failures stay failures.
    stream : str
        The adaptation trial's random stream (with seed, problem and primitive id).
    trial : int
        The adaptation trial's index in that stream.
    warmup : bool
        Call ``select(0)``, one adaptation and one path check in
        ``domain.empty_problem()`` (and, with ``simplify``, one shortcut) and the fallback
        planner once, untimed, before the loop.
    return_paths : bool
        Also return the final paths.
    progress : callable, optional
        ``progress(done, out)``, called after each problem (untimed) with the number of
        problems done and the arrays filled so far, e.g. to log.
    fallback_vertices : int, optional
        Stop the PRM* fallback at this roadmap size instead of after ``plan_time_s``
        (repeatable whatever the machine's speed; the tests use it).
    simplify : bool
        Also shortcut each adapted solution with
        :func:`~primsel.motion.planning.simplify_path` (the shortcutting the planners apply
        to their own paths; seeded with :func:`plan_seed`), timed apart from ``total_s``,
        so a pipeline path and a planned one can be compared like with like.

    Returns
    -------
    dict of (n,) arrays
        ``problem_id``, ``selected``, ``select_s``, ``adapt_s`` (the adaptation and the
        check of its path), ``adapt_success`` (the adaptation succeeded at e),
        ``adapt_certified`` (and its path passed ``domain.path_is_valid``: only then is it
        the solution), ``adapt_rounds``, ``adapt_checks``, ``fallback_ran``,
        ``fallback_success``,
        ``fallback_s`` (wall time of the planner call, 0 when it did not run),
        ``fallback_solve_s`` (time inside OMPL's solve), ``total_s`` (sum of the stages),
        ``success`` (a verified path came out), ``path_length`` (state-space length of the
        final path, NaN without one); with ``return_paths`` also ``paths``, a list of the
        final (m, state_dim) paths (None without one). With ``simplify`` also
        ``path_length_simplified`` (the adapted path's length after
        :func:`~primsel.motion.planning.simplify_path`; a planned path's ``path_length``,
        which ``plan`` has already shortcut unless the shortcut failed verification; NaN
        without a path) and ``simplify_s`` (wall
        time of that call, 0 for a planned path: ``total_s + simplify_s`` is the time to
        the shortcut path), and with ``return_paths`` ``paths_simplified``.
    """
    if fallback_vertices is not None and (
        isinstance(fallback_vertices, bool)
        or not isinstance(fallback_vertices, (int, np.integer))
        or fallback_vertices < 3
    ):
        raise ValueError(f"fallback_vertices must be an integer >= 3, got {fallback_vertices!r}")
    if domain is None:
        raise TypeError("run_online needs the motion domain")
    if adapt_params is None:
        adapt_params = domain.adapt_params()
    if not plan_time_s > 0:
        raise ValueError(f"plan_time_s must be positive, got {plan_time_s}")
    fallback = check_planner(fallback, allow_none=True)
    problems, ids = check_problems(problems, problem_ids)
    if paths is None or isinstance(paths, np.ndarray) or len(paths) == 0:
        raise ValueError("paths must be a non-empty sequence of library waypoint paths")
    paths = list(paths)
    n = len(problems)
    if X is not None and np.shape(X)[0] != n:
        raise ValueError(f"X has {np.shape(X)[0]} rows for {n} problems")
    select = make_select_fn(
        selector, X=X, paths=paths, problems=problems, domain=domain, query_ids=ids
    )
    res = adapt_params.resolution

    if warmup:
        select(0)
        some, empty = warm_adaptation(domain, paths, stream, adapt_params)
        if simplify:
            try:
                simplify_path(some, empty, domain, resolution=res)
            except ValueError:  # invalid in the empty problem: OMPL is loaded all the same
                pass
        if fallback is not None:
            warm_planner(fallback, domain, res)

    out = {
        "problem_id": ids.copy(),
        "selected": np.zeros(n, dtype=np.int64),
        "select_s": np.zeros(n),
        "adapt_s": np.zeros(n),
        "adapt_success": np.zeros(n, dtype=bool),
        "adapt_certified": np.zeros(n, dtype=bool),
        "adapt_rounds": np.zeros(n, dtype=np.int64),
        "adapt_checks": np.zeros(n, dtype=np.int64),
        "fallback_ran": np.zeros(n, dtype=bool),
        "fallback_success": np.zeros(n, dtype=bool),
        "fallback_s": np.zeros(n),
        "fallback_solve_s": np.zeros(n),
        "total_s": np.zeros(n),
        "success": np.zeros(n, dtype=bool),
        "path_length": np.full(n, np.nan),
    }
    if simplify:
        out["path_length_simplified"] = np.full(n, np.nan)
        out["simplify_s"] = np.zeros(n)
    final: list[np.ndarray | None] = [None] * n
    short: list[np.ndarray | None] = [None] * n
    for i, problem in enumerate(problems):
        t0 = time.perf_counter()
        j = select(i)
        t1 = time.perf_counter()
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)):
            raise TypeError(f"select({i}) returned {j!r}, not a primitive index")
        if not 0 <= j < len(paths) or paths[j] is None:
            raise ValueError(f"select({i}) returned {j}, which is not a library path")
        ok, adapted, rounds, checks = domain.adapt_once(
            paths[j],
            problem,
            seed=seed,
            stream=stream,
            problem_id=int(ids[i]),
            primitive_id=int(j),
            trial=trial,
            params=adapt_params,
        )
        # success at e is the paper's; a solution must also pass the domain's path check
        certified = bool(ok) and bool(domain.path_is_valid(adapted, problem, res))
        t2 = time.perf_counter()
        out["selected"][i] = j
        out["select_s"][i] = t1 - t0
        out["adapt_s"][i] = t2 - t1
        out["adapt_success"][i] = ok
        out["adapt_certified"][i] = certified
        out["adapt_rounds"][i] = rounds
        out["adapt_checks"][i] = checks
        if certified:
            out["success"][i] = True
            out["path_length"][i] = path_length(adapted)
            final[i] = adapted
        elif fallback is not None:
            r = run_planner(
                fallback,
                problem,
                domain,
                plan_seed(seed, ids[i]),
                plan_time_s,
                res,
                fallback_vertices if fallback == "prmstar" else None,
            )
            out["fallback_s"][i] = time.perf_counter() - t2
            out["fallback_ran"][i] = True
            out["fallback_solve_s"][i] = r.seconds
            out["fallback_success"][i] = r.solved
            if r.solved:
                out["success"][i] = True
                out["path_length"][i] = r.cost
                final[i] = r.path
        out["total_s"][i] = out["select_s"][i] + out["adapt_s"][i] + out["fallback_s"][i]
        if simplify and final[i] is not None:
            short[i], out["path_length_simplified"][i] = final[i], out["path_length"][i]
            if certified:  # an adapted path; a planned one is already shortcut
                t3 = time.perf_counter()
                short[i], out["path_length_simplified"][i] = simplify_path(
                    adapted, problem, domain, seed=plan_seed(seed, ids[i]), resolution=res
                )
                out["simplify_s"][i] = time.perf_counter() - t3
        if progress is not None:
            progress(i + 1, out)
    if return_paths:
        out["paths"] = final
        if simplify:
            out["paths_simplified"] = short
    return out


__all__ = [
    "PLANNERS",
    "make_select_fn",
    "plan_seed",
    "run_online",
    "run_planner_baseline",
]
