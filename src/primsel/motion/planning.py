"""Planning the primitive library with OMPL's PRM* (paper V.B: 1 s cutoff, path length).

Facts about the ``ompl`` 2.0.1 wheel (nanobind bindings) that shape this module:

* A Python ``ob.MotionValidator`` subclass whose ``checkMotion(s1, s2)`` checks the whole edge
  in one compiled call gives far more roadmap vertices per second than a validity callback
  with OMPL's own discrete motion checking, so edges are checked by the planning space's
  motion checker (for the arm, :func:`primsel.motion.certify.motion_certified`: the whole
  straight motion proven free, not samples at a resolution; ``docs/certification.md``).
* Every OMPL object is created inside :func:`plan` and only numpy arrays leave it
  (nanobind prints "leaked ..." at exit otherwise); states allocated from Python are never
  freed; states are read as ``s[0] .. s[dim - 1]``.
* ``ompl.util.RNG.setSeed`` is called before any planner object exists, once per problem.
* A Python ``PlannerTerminationCondition`` passed to ``solve`` deadlocks PRM* (``solve``
  runs a second thread), so ``termination='vertices'`` grows the roadmap in the calling thread
  with ``growRoadmapPtc`` between two ``solve(plannerAlwaysTerminatingCondition())`` calls:
  the first adds start and goal, the second extracts the roadmap's shortest path (OMPL reports
  it as "approximate" with goal difference 0 because its solution-checking thread never runs
  under an always-terminating condition; we accept it only when it reaches the goal exactly).
  That mode is exactly repeatable; ``termination='time'`` (the paper's) is not.

Every returned path is verified with the planning space's own path check
(``path_is_valid``: every segment passes the test its motion checker applies; for the arm,
certified); a path that fails (possible only after simplification) falls back to the
unsimplified roadmap path, and if that fails too the problem counts as unsolved.

The robot enters only through a :class:`PlanningSpace` (state dimension and bounds, start
and goal, checkers, path verification): the :class:`~primsel.motion.arm.Arm` is one, and
every :class:`~primsel.motion.domain.MotionDomain` is one.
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

#: planners :func:`plan` can run
PLANNERS = ("prmstar", "rrtconnect")


@runtime_checkable
class PlanningSpace(Protocol):
    """What :func:`plan` needs of a robot: a box-bounded real vector space and its checkers.

    Implemented by :class:`primsel.motion.arm.Arm` and by every motion domain
    (:class:`primsel.motion.domain.MotionDomain`).
    """

    @property
    def state_dim(self) -> int:
        """Dimension of a state (the OMPL ``RealVectorStateSpace`` dimension)."""

    @property
    def start_q(self) -> np.ndarray:
        """The fixed start state (state_dim,)."""

    @property
    def goal_q(self) -> np.ndarray:
        """The fixed goal state (state_dim,)."""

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
    simplification had to be dropped.
    """

    path: np.ndarray | None
    cost: float
    vertices: int
    seconds: float
    solved: bool
    verified: bool
    repaired: bool
    status: str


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


def _path_array(path, dim: int) -> np.ndarray:
    n = path.getStateCount()
    out = np.empty((n, dim))
    for i in range(n):
        s = path.getState(i)
        out[i] = [s[j] for j in range(dim)]
    return out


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
) -> PlanResult:
    """Plan start -> goal for ``problem`` with PRM* (or RRTConnect); numpy-only results.

    Parameters
    ----------
    problem : object
        A problem of ``space`` (handed to its checkers and path check only).
    space : PlanningSpace
        The robot: a :class:`~primsel.motion.domain.MotionDomain` or an
        :class:`~primsel.motion.arm.Arm`.
    seed : int
        OMPL seed (``RNG.setSeed(seed % (2^31 - 1) + 1)`` before the planner exists).
    termination : {"time", "vertices"}
        ``"time"`` runs ``solve(time_limit_s)`` (the paper's 1 s cutoff; PRM* keeps
        improving until the limit). ``"vertices"`` grows the roadmap to exactly
        ``n_vertices`` vertices (start and goal included): same seed, same path, on any
        machine load.
    time_limit_s : float
        Planning time (``"time"``; for RRTConnect a cap).
    n_vertices : int
        Roadmap size for ``"vertices"`` (>= 3).
    resolution : float
        Resolution e handed to the space's motion checker and path verification (the arm's
        are certified and ignore it).
    simplify : bool
        Apply OMPL's vertex reduction and shortcutting (all new edges go through the same
        motion validator), then verify.
    planner : {"prmstar", "rrtconnect"}
        ``"rrtconnect"`` runs OMPL's RRTConnect to its first solution (capped by
        ``time_limit_s``) with the same checking, simplification and verification; its
        ``vertices`` is the number of states on the unsimplified path.

    Returns
    -------
    PlanResult
        The verified path (end points set exactly to the space's start and goal) or None.

    Raises
    ------
    ValueError
        For an unknown ``planner`` or ``termination``, RRTConnect without ``"time"``, a
        non-positive ``time_limit_s`` (``"time"``), ``n_vertices < 3`` (``"vertices"``) or
        a non-positive ``resolution``.
    """
    import ompl.base as ob
    import ompl.geometric as og
    import ompl.util as ou

    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    if planner == "rrtconnect" and termination != "time":
        raise ValueError("rrtconnect stops at its first solution: use termination='time'")
    if termination not in ("time", "vertices"):
        raise ValueError(f"termination must be 'time' or 'vertices', got {termination!r}")
    if termination == "time" and not time_limit_s > 0:
        raise ValueError(f"time_limit_s must be positive, got {time_limit_s}")
    if termination == "vertices" and n_vertices < 3:
        raise ValueError(f"n_vertices must be >= 3, got {n_vertices}")
    if not resolution > 0:
        raise ValueError(f"resolution must be positive, got {resolution}")

    dim = int(space.state_dim)
    res = float(resolution)
    state_free, motion_free = space.checkers(problem, res)
    start_q = np.asarray(space.start_q, dtype=np.float64)
    goal_q = np.asarray(space.goal_q, dtype=np.float64)
    if not state_free(start_q) or not state_free(goal_q):
        return PlanResult(None, math.nan, 0, 0.0, False, False, False, "invalid start or goal")

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # OMPL seeds must be positive 32-bit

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
    validator = ExactMotionValidator(si)
    si.setMotionValidator(validator)
    si.setup()

    start = ompl_space.allocState()
    goal = ompl_space.allocState()
    for j in range(dim):
        start[j] = float(start_q[j])
        goal[j] = float(goal_q[j])
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    is_prm = planner == "prmstar"
    if is_prm:
        pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
        planner = og.PRMstar(si)
    else:  # RRTConnect returns as soon as its two trees connect
        planner = og.RRTConnect(si)
    planner.setProblemDefinition(pdef)
    planner.setup()

    t0 = time.perf_counter()
    if termination == "time":
        planner.solve(float(time_limit_s))
        solved = bool(pdef.hasExactSolution())
    else:
        planner.solve(ob.plannerAlwaysTerminatingCondition())  # adds start and goal
        target = int(n_vertices)
        planner.growRoadmapPtc(
            ob.PlannerTerminationCondition(lambda: planner.milestoneCount() >= target)
        )
        planner.solve(ob.plannerAlwaysTerminatingCondition())  # extracts the best path
        solved = bool(pdef.hasSolution()) and pdef.getSolutionDifference() == 0.0
    seconds = time.perf_counter() - t0
    vertices = int(planner.milestoneCount()) if is_prm else 0

    if not solved:
        return PlanResult(None, math.nan, vertices, seconds, False, False, False, "unsolved")

    og_path = pdef.getSolutionPath()
    raw = _path_array(og_path, dim)
    if not is_prm:
        vertices = raw.shape[0]
    candidates = []
    if simplify:
        simplifier = og.PathSimplifier(si)
        simplifier.reduceVertices(og_path)
        simplifier.partialShortcutPath(og_path)
        candidates.append((_path_array(og_path, dim), False))
    candidates.append((raw, simplify))
    for path, repaired in candidates:
        # the end points must be the exact fixed start and goal for every stored path
        path[0] = start_q
        path[-1] = goal_q
        if space.path_is_valid(path, problem, res):
            return PlanResult(
                path, path_length(path), vertices, seconds, True, True, repaired, "solved"
            )
    return PlanResult(None, math.nan, vertices, seconds, False, False, False, "failed verification")
