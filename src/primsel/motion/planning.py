"""Planning the primitive library with OMPL's PRM* (paper V.B: 1 s cutoff, path length),
and shortcutting any path with the same OMPL set-up.

Facts about the ``ompl`` 2.0.1 wheel (nanobind bindings) that shape this module:

* A Python ``ob.MotionValidator`` subclass whose ``checkMotion(s1, s2)`` checks the whole edge
  in one compiled call gives far more roadmap vertices per second than a validity callback
  with OMPL's own discrete motion checking, so edges are checked by the planning space's
  motion checker (for the arm, :func:`primsel.motion.certify.motion_certified`: the whole
  straight motion proven free, not samples at a resolution; ``docs/certification.md``).
* Every OMPL object is created inside :func:`plan` or :func:`simplify_path` (one private
  set-up for both) and only numpy arrays leave them (nanobind prints "leaked ..." at exit
  otherwise); states allocated from Python are never freed; states are read as
  ``s[0] .. s[dim - 1]``.
* ``ompl.util.RNG.setSeed`` is called before any planner object exists, once per problem.
* A Python ``PlannerTerminationCondition`` passed to ``solve`` deadlocks PRM* (``solve``
  runs a second thread), so ``termination='vertices'`` grows the roadmap in the calling thread
  with ``growRoadmapPtc`` between two ``solve(plannerAlwaysTerminatingCondition())`` calls:
  the first adds start and goal, the second extracts the roadmap's shortest path (OMPL reports
  it as "approximate" with goal difference 0 because its solution-checking thread never runs
  under an always-terminating condition; we accept it only when it reaches the goal exactly).
  That mode is exactly repeatable; ``termination='time'`` (the paper's) is not.
* ``termination='checks'`` (RRTConnect only, not from the paper) caps the motion checks
  instead of the time: a counter of the motion validator's calls is the termination
  condition, evaluated by RRTConnect in the calling thread between its iterations, so the
  outcome (solved or not, and the path) is the same on any machine load.
* ``termination='cost'`` (not from the paper) sets the path-length objective's cost threshold
  and calls ``solve(time_limit_s)``: PRM*'s solution-checking thread returns as soon as a
  roadmap path satisfies the objective, BIT* and AIT* leave their loop likewise, so
  ``seconds`` is the time to the first solution within the threshold (PRM* checks for one
  every millisecond; BIT* tests the cap only between its iterations, so it can overrun
  it). OMPL's ``isSatisfied`` is strict (cost < threshold), so the threshold
  handed to OMPL is ``c (1 + COST_RTOL)``: a path exactly as long as c (e.g. the free straight
  motion, which PRM* connects first) stops the planner, and the summation-order difference
  between OMPL's path cost and :func:`path_length` cannot matter. The threshold is compared
  with the planner's *unsimplified* solution, the only cost the termination sees; the
  returned path is then shortcut like every other, so it is at most as long.

Every returned path is verified with the planning space's own path check
(``path_is_valid``: every segment passes the test its motion checker applies; for the arm,
certified); a path that fails (possible only after simplification) falls back to the
unsimplified roadmap path, and if that fails too the problem counts as unsolved.
:func:`simplify_path` applies the same shortcutting (``reduceVertices`` then
``partialShortcutPath``, every new edge through the same motion validator) to a given path,
e.g. an adapted primitive, so a planned and an adapted path are shortened alike.

The robot enters only through a :class:`PlanningSpace` (state dimension and bounds, each
problem's start and goal, checkers, path verification): the
:class:`~primsel.motion.arm.Arm` is one, and every
:class:`~primsel.motion.domain.MotionDomain` is one.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

#: Default joint-space resolution e of the adaptation's collision checks (paper V.B):
#: 0.05 rad = 2.9 degrees, below the 5 degree perturbation std so a perturbed configuration
#: is always re-densified. Between neighbouring checked configurations every joint turns by
#: at most e, and joint j moves the tip by at most e times the arm's length beyond it, so the
#: tip of the study's arm moves up to e x (1.0 + 0.75 + 0.5 + 0.25) m = 2.5 e = 12.5 cm per
#: step, more than the smallest obstacle: that is why the arm's planner motion checks and
#: path verification are certified (:mod:`primsel.motion.certify`) instead of sampled at e.
#: Here ``resolution`` is handed to the planning space, which may ignore it (the arm and
#: the point robot do).
DEFAULT_RESOLUTION = 0.05

#: the planners of the online pipeline (its fallback and baselines)
PLANNERS = ("prmstar", "rrtconnect")

#: the asymptotically optimal planners of ``termination="cost"`` (BIT* and AIT* only when the
#: installed wheel has them: :func:`available_planners`)
COST_PLANNERS = ("prmstar", "bitstar", "aitstar")

#: every planner :func:`plan` knows
ALL_PLANNERS = ("prmstar", "rrtconnect", "bitstar", "aitstar")

#: relative slack of the cost threshold handed to OMPL (its test is strict; module docstring)
COST_RTOL = 1e-9

_OMPL_CLASSES = {
    "prmstar": "PRMstar",
    "rrtconnect": "RRTConnect",
    "bitstar": "BITstar",
    "aitstar": "AITstar",
}


@runtime_checkable
class PlanningSpace(Protocol):
    """What :func:`plan` needs of a robot: a box-bounded real vector space and its checkers.

    Implemented by :class:`primsel.motion.arm.Arm` and by every motion domain
    (:class:`primsel.motion.domain.MotionDomain`).
    """

    @property
    def state_dim(self) -> int:
        """Dimension of a state (the OMPL ``RealVectorStateSpace`` dimension)."""

    def endpoints(self, problem: Any) -> tuple[np.ndarray, np.ndarray]:
        """The start and goal states (state_dim,) of ``problem`` (fixed for the paper's arm;
        each MotionBenchMaker problem has its own)."""

    def state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds (state_dim,) each of the state space."""

    def checkers(
        self, problem: Any, resolution: float
    ) -> tuple[Callable[[Any], bool], Callable[[Any, Any], bool]]:
        """Validity and motion checkers of ``problem`` for the planner.

        Parameters
        ----------
        problem : object
            A problem of this space.
        resolution : float
            Resolution e, for a space whose ``motion_free`` samples a straight motion; a
            space with exact or certified motion checks (the point robot, the arm)
            ignores it.

        Returns
        -------
        state_free, motion_free : callable
            ``state_free(s)`` and ``motion_free(s1, s2)``; states are indexable
            ``s[0] .. s[state_dim - 1]`` (OMPL states or arrays); True means collision-free.
        """

    def path_is_valid(self, path: np.ndarray, problem: Any, resolution: float) -> bool:
        """True when the waypoint path is collision-free in ``problem``.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoints (m, state_dim).
        problem : object
            A problem of this space.
        resolution : float
            Resolution e, as for :meth:`checkers`.

        Returns
        -------
        bool
            True when every segment passes the test ``motion_free`` applies to a motion.
        """


@dataclass(frozen=True)
class PlanResult:
    """Outcome of planning one problem.

    ``path`` is the (m, dim) waypoint path (None when unsolved); ``cost`` its length in the
    state space;
    ``vertices`` the roadmap size; ``seconds`` the wall time in OMPL; ``verified`` whether the
    path passed the space's ``path_is_valid`` (for the arm: certified); ``repaired`` whether
    simplification had to be dropped; ``raw_cost`` the length of the planner's unsimplified
    solution (NaN without one); ``threshold_reached`` whether that solution satisfied the
    cost threshold of ``termination="cost"`` (False in the other modes).
    """

    path: np.ndarray | None
    cost: float
    vertices: int
    seconds: float
    solved: bool
    verified: bool
    repaired: bool
    status: str
    raw_cost: float = math.nan
    threshold_reached: bool = False


def path_length(path: np.ndarray) -> float:
    """Euclidean state-space length of a waypoint path (OMPL's path-length objective).

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints (m, dim).

    Returns
    -------
    float
        Sum of the Euclidean distances between consecutive waypoints.
    """
    path = np.asarray(path, dtype=np.float64)
    return float(np.sum(np.sqrt(np.sum(np.diff(path, axis=0) ** 2, axis=1))))


def available_planners() -> tuple[str, ...]:
    """The planners of :data:`ALL_PLANNERS` whose class the installed OMPL wheel has.

    Returns
    -------
    tuple of str
        In the order of :data:`ALL_PLANNERS` (the ``ompl`` 2.0.1 wheel has no AIT*).
    """
    import ompl.geometric as og

    return tuple(name for name in ALL_PLANNERS if hasattr(og, _OMPL_CLASSES[name]))


# --------------------------------------------------------------------------- OMPL set-up


def _path_array(path, dim: int) -> np.ndarray:
    n = path.getStateCount()
    out = np.empty((n, dim))
    for i in range(n):
        s = path.getState(i)
        out[i] = [s[j] for j in range(dim)]
    return out


def _space_information(space: PlanningSpace, state_free, motion_free, seed: int):
    """Seed OMPL, then build the bounded state space and its space information with the
    space's validity checker and the one-call-per-edge motion validator.

    Returns ``(si, ompl_space)``; the one set-up of :func:`plan` and :func:`simplify_path`.
    """
    import ompl.base as ob
    import ompl.util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # OMPL seeds must be positive 32-bit

    dim = int(space.state_dim)
    ompl_space = ob.RealVectorStateSpace(dim)
    bounds = ob.RealVectorBounds(dim)
    low, high = space.state_bounds()
    for j in range(dim):
        bounds.setLow(j, float(low[j]))
        bounds.setHigh(j, float(high[j]))
    ompl_space.setBounds(bounds)
    si = ob.SpaceInformation(ompl_space)

    class ExactMotionValidator(ob.MotionValidator):
        """Checks a whole edge with the space's motion checker (one call per edge)."""

        def checkMotion(self, s1, s2):  # noqa: N802 (OMPL's name)
            return motion_free(s1, s2)

    si.setStateValidityChecker(state_free)
    si.setMotionValidator(ExactMotionValidator(si))
    si.setup()
    return si, ompl_space


def _state(ompl_space, q: np.ndarray):
    """A newly allocated OMPL state holding ``q`` (never freed; see the module docstring)."""
    s = ompl_space.allocState()
    for j in range(q.shape[0]):
        s[j] = float(q[j])
    return s


def _shortcut(si, og_path) -> None:
    """OMPL's vertex reduction and shortcutting of ``og_path`` in place; every new edge goes
    through the space information's motion validator and only shorter paths are kept."""
    import ompl.geometric as og

    simplifier = og.PathSimplifier(si)
    simplifier.reduceVertices(og_path)
    simplifier.partialShortcutPath(og_path)


def _first_valid(candidates, space: PlanningSpace, problem, res: float, start_q, goal_q):
    """The first ``(path, repaired)`` whose path, end points set exactly to ``start_q`` and
    ``goal_q``, passes the space's path check; None when none does."""
    for path, repaired in candidates:
        path[0] = start_q
        path[-1] = goal_q
        if space.path_is_valid(path, problem, res):
            return path, repaired
    return None


# --------------------------------------------------------------------------- planning


def _check_plan_args(
    planner, termination, time_limit_s, n_vertices, cost_threshold, resolution, n_checks
):
    if planner not in ALL_PLANNERS:
        raise ValueError(f"planner must be one of {ALL_PLANNERS}, got {planner!r}")
    if planner not in available_planners():
        raise ValueError(f"planner {planner!r} is not in the installed OMPL wheel")
    if termination not in ("time", "vertices", "cost", "checks"):
        raise ValueError(
            f"termination must be 'time', 'vertices', 'cost' or 'checks', got {termination!r}"
        )
    if planner == "rrtconnect" and termination not in ("time", "checks"):
        raise ValueError(
            "rrtconnect stops at its first solution: use termination='time' or 'checks'"
        )
    if termination == "checks" and planner != "rrtconnect":
        raise ValueError("termination='checks' caps RRTConnect's search: use 'rrtconnect'")
    if termination == "checks" and not n_checks >= 1:
        raise ValueError(f"n_checks must be >= 1, got {n_checks}")
    if termination == "vertices" and planner != "prmstar":
        raise ValueError("termination='vertices' grows PRM*'s roadmap: use planner='prmstar'")
    if termination in ("time", "cost") and not time_limit_s > 0:
        raise ValueError(f"time_limit_s must be positive, got {time_limit_s}")
    if termination == "vertices" and n_vertices < 3:
        raise ValueError(f"n_vertices must be >= 3, got {n_vertices}")
    if termination == "cost" and (
        cost_threshold is None or not math.isfinite(cost_threshold) or not cost_threshold > 0
    ):
        raise ValueError(
            f"termination='cost' needs a positive finite cost_threshold, got {cost_threshold}"
        )
    if not resolution > 0:
        raise ValueError(f"resolution must be positive, got {resolution}")


def plan(
    problem: Any,
    space: PlanningSpace,
    *,
    seed: int = 0,
    termination: str = "time",
    time_limit_s: float = 1.0,
    n_vertices: int = 2000,
    resolution: float = DEFAULT_RESOLUTION,
    simplify: bool = True,
    planner: str = "prmstar",
    cost_threshold: float | None = None,
    n_checks: int = 100_000,
    endpoints: tuple[np.ndarray, np.ndarray] | None = None,
    stop: Callable[[], bool] | None = None,
) -> PlanResult:
    """Plan start -> goal for ``problem`` with PRM* (or RRTConnect, BIT*, AIT*); numpy-only.

    Parameters
    ----------
    problem : object
        A problem of ``space`` (handed to its checkers and path check only).
    space : PlanningSpace
        The robot: a :class:`~primsel.motion.domain.MotionDomain` or an
        :class:`~primsel.motion.arm.Arm`.
    seed : int
        OMPL seed (``RNG.setSeed(seed % (2^31 - 1) + 1)`` before the planner exists).
    termination : {"time", "vertices", "cost", "checks"}
        ``"time"`` runs ``solve(time_limit_s)`` (the paper's 1 s cutoff; PRM* keeps
        improving until the limit). ``"vertices"`` (PRM* only) grows the roadmap to exactly
        ``n_vertices`` vertices (start and goal included): same seed, same path, on any
        machine load. ``"cost"`` (PRM*, BIT*, AIT*) sets the path-length objective's cost
        threshold to ``cost_threshold`` and runs ``solve(time_limit_s)``, which returns at
        the first solution no longer than the threshold, or at the cap with the best
        solution found (``threshold_reached`` False). ``"checks"`` (RRTConnect) runs to
        the first solution or ``n_checks`` motion checks, whichever comes first.
    time_limit_s : float
        Planning time (``"time"``; for RRTConnect a cap) or the cap of ``"cost"``.
    n_vertices : int
        Roadmap size for ``"vertices"`` (>= 3).
    resolution : float
        Resolution e handed to the space's motion checker and path verification (the arm's
        are certified and ignore it).
    simplify : bool
        Apply OMPL's vertex reduction and shortcutting (all new edges go through the same
        motion validator), then verify.
    planner : {"prmstar", "rrtconnect", "bitstar", "aitstar"}
        ``"rrtconnect"`` runs OMPL's RRTConnect to its first solution (capped by
        ``time_limit_s``) with the same checking, simplification and verification; its
        ``vertices`` is the number of states on the unsimplified path, as for BIT* and
        AIT* (only those of :func:`available_planners`).
    n_checks : int
        The cap of ``"checks"``: motion checks RRTConnect may make (>= 1).
    cost_threshold : float, optional
        The path length c of ``"cost"``: the planner's *unsimplified* solution is compared
        with it (the only cost OMPL's termination sees), as a path no longer than c
        (OMPL's test is strict, so the objective gets ``c (1 + COST_RTOL)``). Unused
        otherwise.
    endpoints : (q_from, q_to), optional
        Plan between these two states of ``problem`` instead of its own start and goal
        (a repair replans one stretch of a stored path this way).
    stop : callable, optional
        ``stop() -> bool``, polled by RRTConnect between its iterations (with ``"time"`` or
        ``"checks"``): True ends the search unsolved (status ``"stopped"``), e.g. when the
        other side of a race has answered. RRTConnect only: a Python termination condition
        deadlocks PRM*'s solution-checking thread (module docstring).

    Returns
    -------
    PlanResult
        The verified path (end points set exactly to the start and goal planned) or None;
        ``seconds`` is the time in ``solve``: under ``"cost"`` the time to the first
        solution within the threshold when ``threshold_reached``.

    Raises
    ------
    ValueError
        For an unknown ``planner``, one not in the installed wheel, an unknown
        ``termination`` or one the planner does not support (RRTConnect: ``"time"`` or
        ``"checks"``; ``"vertices"``: PRM* only; ``"checks"``: RRTConnect only),
        ``n_checks < 1`` (``"checks"``), a non-positive ``time_limit_s`` (``"time"``,
        ``"cost"``), ``n_vertices < 3`` (``"vertices"``), a missing, non-finite or
        non-positive ``cost_threshold`` (``"cost"``), a non-positive ``resolution`` or a
        ``stop`` with a planner other than RRTConnect.
    """
    import ompl.base as ob
    import ompl.geometric as og

    _check_plan_args(
        planner, termination, time_limit_s, n_vertices, cost_threshold, resolution, n_checks
    )
    if stop is not None and planner != "rrtconnect":
        raise ValueError(f"stop is polled by RRTConnect only, not {planner!r}")
    dim = int(space.state_dim)
    res = float(resolution)
    state_free, motion_free = space.checkers(problem, res)
    made = [0]  # motion checks, the cap of termination="checks"
    if termination == "checks":
        checked = motion_free

        def motion_free(s1, s2):
            made[0] += 1
            return checked(s1, s2)

    ends = space.endpoints(problem) if endpoints is None else endpoints
    start_q, goal_q = (np.array(q, dtype=np.float64) for q in ends)
    if start_q.shape != (dim,) or goal_q.shape != (dim,):
        raise ValueError(f"the end points must be ({dim},) states")
    if not state_free(start_q) or not state_free(goal_q):
        return PlanResult(None, math.nan, 0, 0.0, False, False, False, "invalid start or goal")

    si, ompl_space = _space_information(space, state_free, motion_free, seed)
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(_state(ompl_space, start_q), _state(ompl_space, goal_q))
    is_prm = planner == "prmstar"
    objective = None
    if planner != "rrtconnect":  # RRTConnect has no objective: it returns when trees connect
        objective = ob.PathLengthOptimizationObjective(si)
        if termination == "cost":
            objective.setCostThreshold(ob.Cost(float(cost_threshold) * (1.0 + COST_RTOL)))
        pdef.setOptimizationObjective(objective)
    ompl_planner = getattr(og, _OMPL_CLASSES[planner])(si)
    ompl_planner.setProblemDefinition(pdef)
    ompl_planner.setup()

    t0 = time.perf_counter()
    if termination == "vertices":
        ompl_planner.solve(ob.plannerAlwaysTerminatingCondition())  # adds start and goal
        target = int(n_vertices)
        ompl_planner.growRoadmapPtc(
            ob.PlannerTerminationCondition(lambda: ompl_planner.milestoneCount() >= target)
        )
        ompl_planner.solve(ob.plannerAlwaysTerminatingCondition())  # extracts the best path
        solved = bool(pdef.hasSolution()) and pdef.getSolutionDifference() == 0.0
    elif termination == "checks":
        cap = int(n_checks)
        if stop is None:
            ompl_planner.solve(ob.PlannerTerminationCondition(lambda: made[0] >= cap))
        else:
            ompl_planner.solve(ob.PlannerTerminationCondition(lambda: made[0] >= cap or stop()))
        solved = bool(pdef.hasExactSolution())
    elif stop is not None:  # RRTConnect under a time cap, stoppable
        deadline = t0 + float(time_limit_s)
        ompl_planner.solve(
            ob.PlannerTerminationCondition(lambda: stop() or time.perf_counter() >= deadline)
        )
        solved = bool(pdef.hasExactSolution())
    else:
        ompl_planner.solve(float(time_limit_s))
        solved = bool(pdef.hasExactSolution())
    seconds = time.perf_counter() - t0
    vertices = int(ompl_planner.milestoneCount()) if is_prm else 0

    if not solved:
        status = "stopped" if stop is not None and stop() else "unsolved"
        return PlanResult(None, math.nan, vertices, seconds, False, False, False, status)

    og_path = pdef.getSolutionPath()
    raw = _path_array(og_path, dim)
    raw_cost = path_length(raw)
    reached = termination == "cost" and bool(objective.isSatisfied(og_path.cost(objective)))
    if not is_prm:
        vertices = raw.shape[0]
    candidates = []
    if simplify:
        _shortcut(si, og_path)
        candidates.append((_path_array(og_path, dim), False))
    candidates.append((raw, simplify))
    found = _first_valid(candidates, space, problem, res, start_q, goal_q)
    if found is None:
        fail = (None, math.nan, vertices, seconds, False, False, False, "failed verification")
        return PlanResult(*fail, raw_cost, reached)
    path, repaired = found
    ok = (path, path_length(path), vertices, seconds, True, True, repaired, "solved")
    return PlanResult(*ok, raw_cost, reached)


def simplify_path(
    path: np.ndarray,
    problem: Any,
    space: PlanningSpace,
    *,
    seed: int = 0,
    resolution: float = DEFAULT_RESOLUTION,
) -> tuple[np.ndarray, float]:
    """Shortcut any waypoint path (e.g. an adapted primitive) as :func:`plan` shortcuts its own.

    The same OMPL set-up as :func:`plan` (state space, validity checker, the space's motion
    checker as the motion validator) and the same simplifier calls (``reduceVertices`` then
    ``partialShortcutPath``), then the space's path check.

    Parameters
    ----------
    path : (m, state_dim) array
        Waypoints, m >= 2; its end points are kept exactly.
    problem : object
        A problem of ``space``.
    space : PlanningSpace
        The robot.
    seed : int
        OMPL seed (the shortcuts are random), as in :func:`plan`.
    resolution : float
        Resolution e handed to the space's checkers.

    Returns
    -------
    path : (m', state_dim) ndarray
        The shortcut path when it passes ``space.path_is_valid`` and is no longer than the
        input, otherwise a copy of the input (which then passed the check).
    length : float
        Its :func:`path_length`, never above the input's.

    Raises
    ------
    ValueError
        If ``path`` is not (m >= 2, state_dim), ``resolution`` is not positive, or neither
        the shortcut path nor the input passes the path check.
    """
    import ompl.geometric as og

    path = np.array(path, dtype=np.float64)
    dim = int(space.state_dim)
    if path.ndim != 2 or path.shape[0] < 2 or path.shape[1] != dim:
        raise ValueError(f"path must be (m >= 2, {dim}), got shape {path.shape}")
    if not resolution > 0:
        raise ValueError(f"resolution must be positive, got {resolution}")
    res = float(resolution)
    length = path_length(path)
    state_free, motion_free = space.checkers(problem, res)
    si, ompl_space = _space_information(space, state_free, motion_free, seed)
    og_path = og.PathGeometric(si)
    state = ompl_space.allocState()
    for q in path:
        for j in range(dim):
            state[j] = float(q[j])
        og_path.append(state)  # appends a copy
    _shortcut(si, og_path)
    short = _path_array(og_path, dim)
    candidates = [(path.copy(), True)]
    if path_length(short) <= length:
        candidates.insert(0, (short, False))
    found = _first_valid(candidates, space, problem, res, path[0], path[-1])
    if found is None:
        raise ValueError("the path and its shortcut both fail the space's path check")
    return found[0], path_length(found[0])


__all__ = [
    "ALL_PLANNERS",
    "COST_PLANNERS",
    "COST_RTOL",
    "DEFAULT_RESOLUTION",
    "PLANNERS",
    "PlanResult",
    "PlanningSpace",
    "available_planners",
    "path_length",
    "plan",
    "simplify_path",
]
