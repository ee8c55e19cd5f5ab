"""The online study's planners from scratch: seeds, warm-up, the baselines, and the time a
planner needs to reach a given path length (not from the paper).

* :func:`run_planner_baseline` plans every problem with PRM* for a fixed time (the paper's
  1 s baseline) or with RRTConnect to its first solution; the pipeline's fallback plans
  with the same seeds (:func:`plan_seed`).
* :func:`run_cost_threshold` asks an asymptotically optimal planner (PRM*, BIT*, AIT* when
  the OMPL wheel has them) for a path no longer than a per-problem length, e.g. the length
  of the pipeline's simplified path (:func:`primsel.motion.planning.plan` with
  ``termination="cost"``; the threshold is compared with the planner's unsimplified
  solution, the cost OMPL's termination sees), capped in time.

Every OMPL object stays inside :mod:`primsel.motion.planning`; only arrays leave.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from primsel.motion.domain import MotionDomain
from primsel.motion.planning import (
    COST_PLANNERS,
    DEFAULT_RESOLUTION,
    PLANNERS,
    PlanResult,
    available_planners,
    plan,
)
from primsel.seeding import derive_seed


def plan_seed(seed: int, problem_id: int) -> int:
    """The planner seed of a problem, shared by the fallback and the from-scratch baseline.

    Parameters
    ----------
    seed : int
        The run's seed.
    problem_id : int
        The problem's stable id.

    Returns
    -------
    int
        ``derive_seed(seed, "online-plan", problem_id)`` reduced below 2**31 - 1 (OMPL's
        seed range).
    """
    return derive_seed(int(seed), "online-plan", int(problem_id)) % (2**31 - 1)


def run_planner(
    name: str,
    problem,
    domain: MotionDomain,
    seed: int,
    time_limit_s: float,
    resolution: float,
    n_vertices: int | None = None,
) -> PlanResult:
    """Plan one problem with planner ``name`` as the online pipeline and baselines do.

    Parameters
    ----------
    name : {"prmstar", "rrtconnect"}
        The planner.
    problem : object
        A problem of ``domain``.
    domain : MotionDomain
        The robot.
    seed : int
        The planner's seed (:func:`plan_seed`).
    time_limit_s : float
        PRM*'s time, or RRTConnect's cap.
    resolution : float
        The resolution e of the motion checks and the verification.
    n_vertices : int, optional
        Stop PRM* at this roadmap size instead (repeatable).

    Returns
    -------
    PlanResult
        Of :func:`primsel.motion.planning.plan`.
    """
    return plan(
        problem,
        domain,
        seed=seed,
        termination="time" if n_vertices is None else "vertices",
        time_limit_s=time_limit_s,
        n_vertices=n_vertices or 3,
        resolution=resolution,
        planner=name,
    )


def warm_planner(name: str, domain: MotionDomain, resolution: float) -> None:
    """Import OMPL and run planner ``name`` once on the domain's empty problem (untimed).

    Parameters
    ----------
    name : str
        A planner of :data:`~primsel.motion.planning.ALL_PLANNERS`.
    domain : MotionDomain
        The robot.
    resolution : float
        The resolution e.
    """
    empty = domain.empty_problem()
    if name == "prmstar":
        plan(empty, domain, termination="vertices", n_vertices=3, resolution=resolution)
    else:
        plan(empty, domain, time_limit_s=0.05, resolution=resolution, planner=name)


def warm_adaptation(domain: MotionDomain, paths, stream: str, params) -> tuple:
    """Run one adaptation and one path check in the domain's empty problem (untimed), so
    the compiled trial loop and checks are loaded before any problem is timed.

    Parameters
    ----------
    domain : MotionDomain
        The robot.
    paths : sequence
        The library's paths (the first that is not None is adapted).
    stream : str
        The adaptation's random stream.
    params : object
        The adaptation's settings (``domain.adapt_params``).

    Returns
    -------
    (path, empty_problem)
        The path used and the empty problem, for further warm-ups.

    Raises
    ------
    ValueError
        If every library path is None.
    """
    some = next((p for p in paths if p is not None), None)
    if some is None:
        raise ValueError("every library path is None")
    empty = domain.empty_problem()
    domain.adapt_once(
        some, empty, seed=0, stream=stream, problem_id=0, primitive_id=0, trial=0, params=params
    )
    domain.path_is_valid(some, empty, params.resolution)
    return some, empty


def check_problems(problems, problem_ids) -> tuple[list, np.ndarray]:
    """The problems as a list (opaque: only the domain reads them) and their ids.

    Parameters
    ----------
    problems : sequence
        At least one problem.
    problem_ids : (n,) array_like of int, optional
        Their stable non-negative ids (None: 0..n-1).

    Returns
    -------
    problems : list
    ids : (n,) int64 ndarray

    Raises
    ------
    ValueError
        For no problem or ids of the wrong shape, type or sign.
    """
    problems = list(problems)
    if not problems:
        raise ValueError("need at least one problem")
    if problem_ids is None:
        ids = np.arange(len(problems), dtype=np.int64)
    else:
        ids = np.asarray(problem_ids)
        if ids.shape != (len(problems),):
            raise ValueError(f"problem_ids must have shape ({len(problems)},), got {ids.shape}")
        if not np.issubdtype(ids.dtype, np.integer) or np.any(ids < 0):
            raise ValueError("problem_ids must be non-negative integers")
        ids = ids.astype(np.int64)
    return problems, ids


def check_planner(name, allow_none: bool = False) -> str | None:
    """``name`` if it is one of :data:`~primsel.motion.planning.PLANNERS` (or None if allowed).

    Parameters
    ----------
    name : str or None
        The planner's name.
    allow_none : bool
        Accept None (no planner).

    Returns
    -------
    str or None

    Raises
    ------
    ValueError
        For any other name.
    """
    if name is None and allow_none:
        return None
    if name not in PLANNERS:
        allowed = PLANNERS + ((None,) if allow_none else ())
        raise ValueError(f"planner must be one of {allowed}, got {name!r}")
    return name


def run_planner_baseline(
    problems: Sequence,
    domain: MotionDomain,
    planner: str = "prmstar",
    time_limit_s: float = 1.0,
    seed: int = 0,
    *,
    problem_ids=None,
    resolution: float = DEFAULT_RESOLUTION,
    warmup: bool = True,
    progress: Callable[[int, dict], None] | None = None,
) -> dict[str, np.ndarray]:
    """Plan every problem from scratch, seeded as the online fallback (:func:`plan_seed`).

    Parameters
    ----------
    problems : sequence of n problems
        The problems (of ``domain``).
    domain : MotionDomain
        The robot.
    planner : {"prmstar", "rrtconnect"}
        PRM* for ``time_limit_s`` (the paper's baseline, 1 s) or RRTConnect to its first
        solution.
    time_limit_s : float
        PRM*'s time, or RRTConnect's cap.
    seed : int
        The run's seed.
    problem_ids : (n,) int array, optional
        The problems' stable ids, keying the planner seeds (default 0..n-1).
    resolution : float
        The resolution e of the motion checks and the verification.
    warmup : bool
        Run the planner once in ``domain.empty_problem()``, untimed, before the loop.
    progress : callable, optional
        ``progress(done, out)``, called after each problem (untimed).

    Returns
    -------
    dict of (n,) arrays
        ``problem_id``, ``total_s`` (wall time of the whole call: set-up, solve,
        simplification, verification), ``solve_s`` (inside OMPL's solve), ``success``,
        ``path_length`` (NaN when unsolved), ``vertices``.
    """
    planner = check_planner(planner)
    if not time_limit_s > 0:
        raise ValueError(f"time_limit_s must be positive, got {time_limit_s}")
    problems, ids = check_problems(problems, problem_ids)
    n = len(problems)
    if warmup:
        warm_planner(planner, domain, resolution)
    out = {
        "problem_id": ids.copy(),
        "total_s": np.zeros(n),
        "solve_s": np.zeros(n),
        "success": np.zeros(n, dtype=bool),
        "path_length": np.full(n, np.nan),
        "vertices": np.zeros(n, dtype=np.int64),
    }
    for i, problem in enumerate(problems):
        t0 = time.perf_counter()
        r = run_planner(planner, problem, domain, plan_seed(seed, ids[i]), time_limit_s, resolution)
        out["total_s"][i] = time.perf_counter() - t0
        out["solve_s"][i] = r.seconds
        out["success"][i] = r.solved
        out["path_length"][i] = r.cost
        out["vertices"][i] = r.vertices
        if progress is not None:
            progress(i + 1, out)
    return out


def run_cost_threshold(
    problems: Sequence,
    thresholds,
    domain: MotionDomain,
    planner: str = "prmstar",
    cap_s: float = 1.0,
    seed: int = 0,
    *,
    problem_ids=None,
    resolution: float = DEFAULT_RESOLUTION,
    warmup: bool = True,
    progress: Callable[[int, dict], None] | None = None,
) -> dict[str, np.ndarray]:
    """Time an asymptotically optimal planner to a path no longer than each problem's length.

    Parameters
    ----------
    problems : sequence of n problems
        The problems (of ``domain``).
    thresholds : (n,) array_like
        The path length c of each problem (e.g. the pipeline's simplified length); a NaN
        (no target: the pipeline found no path) skips the problem.
    domain : MotionDomain
        The robot.
    planner : {"prmstar", "bitstar", "aitstar"}
        One of :data:`~primsel.motion.planning.COST_PLANNERS` in the installed wheel.
    cap_s : float
        Time cap of each call.
    seed : int
        The run's seed; problem i's planner seed is ``plan_seed(seed, id_i)``, as for the
        fallback and the baselines.
    problem_ids : (n,) int array, optional
        The problems' stable ids (default 0..n-1).
    resolution : float
        The resolution e of the motion checks and the verification.
    warmup : bool
        Run the planner once in ``domain.empty_problem()``, untimed, before the loop.
    progress : callable, optional
        ``progress(done, out)``, called after each problem (untimed).

    Returns
    -------
    dict of (n,) arrays
        ``problem_id``, ``threshold``, ``ran`` (False for a NaN threshold), ``reached``
        (the unsimplified solution was within the threshold before the cap), ``success``
        (a verified path came out, reached or not), ``total_s`` (wall time of the whole
        call: set-up, solve, simplification, verification; NaN when skipped), ``solve_s``
        (inside OMPL's solve: the time to the first solution within the threshold when
        reached, about ``cap_s`` otherwise; BIT* can overrun the cap), ``raw_length``
        (the unsimplified solution's length), ``path_length`` (the returned, simplified
        path's; NaN without one), ``vertices``.

    Raises
    ------
    ValueError
        For a planner not among the cost planners of the wheel, a non-positive ``cap_s``,
        thresholds of the wrong shape or a finite threshold that is not positive.
    """
    if planner not in COST_PLANNERS or planner not in available_planners():
        have = tuple(p for p in COST_PLANNERS if p in available_planners())
        raise ValueError(f"planner must be one of {have} (this OMPL wheel), got {planner!r}")
    if not cap_s > 0:
        raise ValueError(f"cap_s must be positive, got {cap_s}")
    problems, ids = check_problems(problems, problem_ids)
    n = len(problems)
    c = np.asarray(thresholds, dtype=np.float64)
    if c.shape != (n,):
        raise ValueError(f"thresholds must have shape ({n},), got {c.shape}")
    if np.any(~np.isnan(c) & ~(c > 0)) or np.any(np.isinf(c)):
        raise ValueError("every threshold must be positive and finite, or NaN to skip")
    if warmup:
        warm_planner(planner, domain, resolution)
    out = {
        "problem_id": ids.copy(),
        "threshold": c.copy(),
        "ran": ~np.isnan(c),
        "reached": np.zeros(n, dtype=bool),
        "success": np.zeros(n, dtype=bool),
        "total_s": np.full(n, np.nan),
        "solve_s": np.full(n, np.nan),
        "raw_length": np.full(n, np.nan),
        "path_length": np.full(n, np.nan),
        "vertices": np.zeros(n, dtype=np.int64),
    }
    for i, problem in enumerate(problems):
        if not math.isnan(c[i]):
            t0 = time.perf_counter()
            r = plan(
                problem,
                domain,
                seed=plan_seed(seed, ids[i]),
                termination="cost",
                cost_threshold=float(c[i]),
                time_limit_s=cap_s,
                resolution=resolution,
                planner=planner,
            )
            out["total_s"][i] = time.perf_counter() - t0
            out["solve_s"][i] = r.seconds
            out["reached"][i] = r.threshold_reached and r.solved
            out["success"][i] = r.solved
            out["raw_length"][i] = r.raw_cost
            out["path_length"][i] = r.cost
            out["vertices"][i] = r.vertices
        if progress is not None:
            progress(i + 1, out)
    return out


__all__ = [
    "check_planner",
    "check_problems",
    "plan_seed",
    "run_cost_threshold",
    "run_planner",
    "run_planner_baseline",
    "warm_adaptation",
    "warm_planner",
]
