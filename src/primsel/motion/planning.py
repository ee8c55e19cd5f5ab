"""Planning the primitive library with OMPL's PRM* (paper V.B: 1 s cutoff, path length).

Facts about the ``ompl`` 2.0.1 wheel (nanobind bindings) that shape this module:

* A Python ``ob.MotionValidator`` subclass whose ``checkMotion(s1, s2)`` checks the whole edge
  in one compiled call gives far more roadmap vertices per second than a validity callback
  with OMPL's own discrete motion checking, so edges are checked by
  :func:`primsel.motion.arm.motion_collides` at the adaptation resolution ``e``.
* Every OMPL object is created inside :func:`plan` and only numpy arrays leave it
  (nanobind prints "leaked ..." at exit otherwise); states allocated from Python are never
  freed; states are read as ``s[0] .. s[3]``.
* ``ompl.util.RNG.setSeed`` is called before any planner object exists, once per problem.
* A Python ``PlannerTerminationCondition`` passed to ``solve`` deadlocks PRM* (``solve``
  runs a second thread), so ``termination='vertices'`` grows the roadmap in the calling thread
  with ``growRoadmapPtc`` between two ``solve(plannerAlwaysTerminatingCondition())`` calls:
  the first adds start and goal, the second extracts the roadmap's shortest path (OMPL reports
  it as "approximate" with goal difference 0 because its solution-checking thread never runs
  under an always-terminating condition; we accept it only when it reaches the goal exactly).
  That mode is exactly repeatable; ``termination='time'`` (the paper's) is not.

Every returned path is densified at ``e`` and verified with the project's exact checker; a
path that fails (possible only after simplification) falls back to the unsimplified roadmap
path, and if that fails too the problem counts as unsolved.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from primsel.motion.arm import (
    DEFAULT_ARM,
    Arm,
    config_collides,
    motion_collides,
    obstacle_tables,
    path_is_free,
)
from primsel.motion.problems import Problem

#: Default joint-space resolution e: 0.05 rad = 2.9 degrees, below the 5 degree perturbation
#: std so a perturbed configuration is always re-densified, and a tip displacement of at most
#: 0.05 rad x 1.0 m reach = 5 cm per step, a fifth of the smallest obstacle diameter.
DEFAULT_RESOLUTION = 0.05

#: planners :func:`plan` can run
PLANNERS = ("prmstar", "rrtconnect")


@dataclass(frozen=True)
class PlanResult:
    """Outcome of planning one problem.

    ``path`` is the (m, 4) waypoint path (None when unsolved); ``cost`` its joint-space length;
    ``vertices`` the roadmap size; ``seconds`` the wall time in OMPL; ``verified`` whether the
    path passed the exact check at ``e``; ``repaired`` whether simplification had to be dropped.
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
    """Euclidean joint-space length of a waypoint path (OMPL's path-length objective)."""
    path = np.asarray(path, dtype=np.float64)
    return float(np.sum(np.sqrt(np.sum(np.diff(path, axis=0) ** 2, axis=1))))


def _path_array(path) -> np.ndarray:
    n = path.getStateCount()
    out = np.empty((n, 4))
    for i in range(n):
        s = path.getState(i)
        out[i] = (s[0], s[1], s[2], s[3])
    return out


def plan(
    problem: Problem,
    arm: Arm = DEFAULT_ARM,
    *,
    seed: int = 0,
    termination: str = "time",
    time_limit_s: float = 1.0,
    n_vertices: int = 2000,
    resolution: float = DEFAULT_RESOLUTION,
    simplify: bool = True,
    planner: str = "prmstar",
) -> PlanResult:
    """Plan start -> goal for ``problem`` with PRM* (or RRTConnect) and return numpy-only results.

    ``planner="rrtconnect"`` runs OMPL's RRTConnect to its first solution (capped by
    ``time_limit_s``) with the same validity and motion checking, simplification and
    verification; its ``vertices`` is the number of states on the unsimplified path.

    termination='time' runs ``solve(time_limit_s)`` (the paper's 1 s cutoff; PRM* keeps
    improving until the limit). termination='vertices' grows the roadmap to exactly
    ``n_vertices`` vertices (start and goal included): same seed, same path, on any machine
    load. ``simplify`` applies OMPL's vertex reduction and shortcutting (all new edges go
    through the same motion validator), then the result is verified.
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

    lengths = arm.lengths
    cx, cy, r2, link_obs, link_cnt = obstacle_tables(lengths, problem.centres, problem.radii)
    res = float(resolution)
    start_q, goal_q = arm.start_q, arm.goal_q
    if config_collides(*start_q, lengths, cx, cy, r2, link_obs, link_cnt) or config_collides(
        *goal_q, lengths, cx, cy, r2, link_obs, link_cnt
    ):
        return PlanResult(None, math.nan, 0, 0.0, False, False, False, "invalid start or goal")

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # OMPL seeds must be positive 32-bit

    space = ob.RealVectorStateSpace(4)
    bounds = ob.RealVectorBounds(4)
    bounds.setLow(-arm.joint_limit)
    bounds.setHigh(arm.joint_limit)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)

    def state_valid(s) -> bool:
        return not config_collides(s[0], s[1], s[2], s[3], lengths, cx, cy, r2, link_obs, link_cnt)

    class ExactMotionValidator(ob.MotionValidator):
        """Checks a whole edge at resolution e in one compiled call."""

        def checkMotion(self, s1, s2):  # noqa: N802 (OMPL's name)
            return not motion_collides(
                s1[0],
                s1[1],
                s1[2],
                s1[3],
                s2[0],
                s2[1],
                s2[2],
                s2[3],
                res,
                lengths,
                cx,
                cy,
                r2,
                link_obs,
                link_cnt,
            )

    si.setStateValidityChecker(state_valid)
    validator = ExactMotionValidator(si)
    si.setMotionValidator(validator)
    si.setup()

    start = space.allocState()
    goal = space.allocState()
    for j in range(4):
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
    raw = _path_array(og_path)
    if not is_prm:
        vertices = raw.shape[0]
    candidates = []
    if simplify:
        simplifier = og.PathSimplifier(si)
        simplifier.reduceVertices(og_path)
        simplifier.partialShortcutPath(og_path)
        candidates.append((_path_array(og_path), False))
    candidates.append((raw, simplify))
    for path, repaired in candidates:
        # the end points must be the exact fixed start and goal for every stored path
        path[0] = start_q
        path[-1] = goal_q
        if path_is_free(path, res, lengths, problem.centres, problem.radii):
            return PlanResult(
                path, path_length(path), vertices, seconds, True, True, repaired, "solved"
            )
    return PlanResult(None, math.nan, vertices, seconds, False, False, False, "failed verification")


def roadmap_growth(
    problem: Problem,
    arm: Arm = DEFAULT_ARM,
    *,
    seed: int = 0,
    time_limit_s: float = 1.0,
    resolution: float = DEFAULT_RESOLUTION,
) -> dict:
    """Vertices and path cost after ``time_limit_s`` of PRM* (for benchmarks)."""
    r = plan(
        problem,
        arm,
        seed=seed,
        termination="time",
        time_limit_s=time_limit_s,
        resolution=resolution,
        simplify=False,
    )
    return {"vertices": r.vertices, "seconds": r.seconds, "cost": r.cost, "solved": r.solved}
