"""Repairing a stored path: replan only its invalid stretches (not from the paper).

OMPL's Lightning (Berenson et al. 2012) retrieves a stored path and repairs it instead of
planning anew: the segments that collide in the new problem are replanned with a
bidirectional planner between the last valid configuration before each and the first valid
one after it, and every other waypoint is kept. This module does that on a motion domain:

1. **End points.** A stored path runs between its own start and goal; on a domain whose
   problems have their own (MotionBenchMaker's), it is first moved onto the problem's with
   :func:`primsel.motion.retarget.retarget` (a path already on them is left bit for bit).
2. **Invalid stretches** (:func:`invalid_stretches`): every waypoint is checked with the
   domain's exact configuration check and every segment between two valid waypoints with
   its motion check (certified for the arm and the Panda). A stretch (a, b) starts at the
   last valid waypoint a before a blocked segment and ends at the first valid waypoint b
   after it.
3. **Replanning**: each stretch is planned with OMPL RRTConnect from ``path[a]`` to
   ``path[b]`` (:func:`primsel.motion.planning.plan` with ``endpoints``), on the domain's
   checks, with the planner's seed derived from the run's seed, the problem and a; the
   planned waypoints replace ``path[a+1 : b]``.
4. **Shortcut and certify**: the spliced path is shortcut with the planner's own
   simplifier (:func:`primsel.motion.planning.simplify_path`), which returns a path that
   passes the domain's path check.

A stretch that RRTConnect cannot plan within its budget, a start or goal that is not valid,
or a stop request (the other side of a race answered) ends the repair without a path; the
status says which.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from primsel.motion.planning import plan, simplify_path
from primsel.motion.retarget import retarget
from primsel.seeding import derive_seed

#: The ways a failed (or a perturbation-adapted) path is turned into a solution.
REPAIR_MODES = ("adapt", "repair", "adapt_then_repair")


@dataclass(frozen=True)
class RepairResult:
    """Outcome of :func:`repair_path`.

    ``path`` is the shortcut, certified path (None without one); ``spliced`` the path before
    shortcutting (the kept waypoints with the replanned stretches in between; None when a
    stretch failed); ``stretches`` the (a, b) waypoint index pairs replanned;
    ``n_blocked`` the number of segments that were not free; ``status`` one of
    ``"valid"`` (nothing to repair), ``"repaired"``, ``"invalid end point"``,
    ``"unsolved stretch"``, ``"stopped"``.
    """

    success: bool
    path: np.ndarray | None
    spliced: np.ndarray | None
    stretches: tuple[tuple[int, int], ...]
    n_blocked: int
    status: str


def on_endpoints(path: np.ndarray, problem, domain) -> np.ndarray:
    """``path`` moved onto the problem's start and goal (unchanged when already on them).

    Parameters
    ----------
    path : (m, state_dim) array
        A stored path, m >= 2.
    problem : object
        A problem of ``domain``.
    domain : PlanningSpace
        The robot (``endpoints``, ``state_bounds``).

    Returns
    -------
    (m, state_dim) float64 ndarray
    """
    path = np.asarray(path, dtype=np.float64)
    start, goal = (np.asarray(q, dtype=np.float64) for q in domain.endpoints(problem))
    if np.array_equal(path[0], start) and np.array_equal(path[-1], goal):
        return path
    lower, upper = domain.state_bounds()
    return retarget(path, start, goal, lower, upper)


def invalid_stretches(
    path: np.ndarray, state_free: Callable, motion_free: Callable
) -> tuple[list[tuple[int, int]], int, bool]:
    """The stretches of ``path`` to replan.

    Parameters
    ----------
    path : (m, state_dim) array
        Waypoints, m >= 2.
    state_free, motion_free : callable
        The domain's configuration and motion checks (``checkers``).

    Returns
    -------
    stretches : list of (int, int)
        Increasing (a, b) pairs: ``path[a]`` is the last valid waypoint before a blocked
        segment, ``path[b]`` the first valid one after it; the segments outside the
        stretches are free.
    n_blocked : int
        Segments that are not free (an invalid end or a colliding motion).
    ends_valid : bool
        Whether the first and the last waypoint are valid (otherwise there is no stretch
        to plan and the path cannot be repaired).
    """
    m = path.shape[0]
    valid = np.array([bool(state_free(q)) for q in path])
    free = np.zeros(m - 1, dtype=bool)
    for i in range(m - 1):
        free[i] = valid[i] and valid[i + 1] and bool(motion_free(path[i], path[i + 1]))
    n_blocked = int((~free).sum())
    if not (valid[0] and valid[-1]):
        return [], n_blocked, False
    stretches = []
    i = 0
    while i < m - 1:
        if free[i]:
            i += 1
            continue
        # path[i] is valid: it is the start, or the end of a free segment
        b = i + 1 + int(np.argmax(valid[i + 1 :]))
        stretches.append((i, b))
        i = b
    return stretches, n_blocked, True


def repair_path(
    path: np.ndarray,
    problem,
    domain,
    *,
    seed: int,
    problem_id: int,
    resolution: float,
    time_limit_s: float = 1.0,
    n_checks: int | None = None,
    stop: Callable[[], bool] | None = None,
    shortcut: bool = True,
) -> RepairResult:
    """Replan the invalid stretches of a stored path, shortcut it and certify it.

    Parameters
    ----------
    path : (m, state_dim) array
        The stored (or adapted) path, m >= 2.
    problem : object
        The new problem of ``domain``.
    domain : MotionDomain
        The robot: its checkers plan and test the stretches, its path check certifies.
    seed : int
        The run's seed; stretch (a, b) plans with ``derive_seed(seed, "repair",
        problem_id, a)``, the shortcut with ``derive_seed(seed, "repair-shortcut",
        problem_id)``.
    problem_id : int
        The problem's stable id.
    resolution : float
        Resolution e handed to the domain's checkers.
    time_limit_s : float
        RRTConnect's cap per stretch (the whole repair's budget when ``n_checks`` is
        None).
    n_checks : int, optional
        Cap RRTConnect by motion checks per stretch instead of time (repeatable).
    stop : callable, optional
        ``stop() -> bool``, polled between stretches and inside RRTConnect.
    shortcut : bool
        Shortcut the spliced path (``False`` returns the spliced path as ``path``, after the
        domain's path check).

    Returns
    -------
    RepairResult
    """
    path = on_endpoints(path, problem, domain)
    if path.ndim != 2 or path.shape[0] < 2:
        raise ValueError(f"path must be (m >= 2, state_dim), got shape {path.shape}")
    res = float(resolution)
    state_free, motion_free = domain.checkers(problem, res)
    stretches, n_blocked, ends_valid = invalid_stretches(path, state_free, motion_free)
    if not ends_valid:
        return RepairResult(False, None, None, (), n_blocked, "invalid end point")
    pieces = []
    kept_from = 0
    for a, b in stretches:
        if stop is not None and stop():
            return RepairResult(False, None, None, tuple(stretches), n_blocked, "stopped")
        r = plan(
            problem,
            domain,
            seed=derive_seed(int(seed), "repair", int(problem_id), int(a)) % (2**31 - 1),
            termination="time" if n_checks is None else "checks",
            time_limit_s=time_limit_s,
            n_checks=1 if n_checks is None else int(n_checks),
            resolution=res,
            simplify=False,
            planner="rrtconnect",
            endpoints=(path[a], path[b]),
            stop=stop,
        )
        if not r.solved:
            status = "stopped" if r.status == "stopped" else "unsolved stretch"
            return RepairResult(False, None, None, tuple(stretches), n_blocked, status)
        pieces += [path[kept_from : a + 1], r.path[1:-1]]
        kept_from = b
    pieces.append(path[kept_from:])
    spliced = np.concatenate(pieces)
    status = "repaired" if stretches else "valid"
    done = tuple(stretches)
    if not shortcut:
        if not domain.path_is_valid(spliced, problem, res):
            return RepairResult(False, None, spliced, done, n_blocked, "failed verification")
        return RepairResult(True, spliced, spliced, done, n_blocked, status)
    try:  # returns a path that passes the domain's path check, or raises
        short, _ = simplify_path(
            spliced,
            problem,
            domain,
            seed=derive_seed(int(seed), "repair-shortcut", int(problem_id)) % (2**31 - 1),
            resolution=res,
        )
    except ValueError:
        return RepairResult(False, None, spliced, done, n_blocked, "failed verification")
    return RepairResult(True, short, spliced, done, n_blocked, status)


__all__ = ["REPAIR_MODES", "RepairResult", "invalid_stretches", "on_endpoints", "repair_path"]
