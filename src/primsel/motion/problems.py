"""Disc problems: circular obstacles in the plane, and their keyed draw.

A problem is its obstacle set (the start and goal are fixed by the robot: the
:class:`~primsel.motion.arm.Arm`, or the point of :mod:`primsel.motion.point_robot`).
Problems are drawn from ``primsel.seeding.rng(seed, pool, problem_id)``
(:func:`draw_discs`), so a problem depends only on (seed, pool name, id) and never on which
job draws it or in what order. Both motion domains share these problems and this draw; each
says which obstacles touch its robot (the arm's sampler is
:class:`primsel.motion.planar_arm.ProblemSampler`). Their grid features are in
:mod:`primsel.motion.features`, their ``.npz`` packing in :mod:`primsel.motion.problem_files`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from primsel.seeding import rng as keyed_rng


@dataclass(frozen=True)
class Problem:
    """Circular obstacles: ``centres`` (m, 2) and ``radii`` (m,), m >= 0.

    ``n_rejected`` counts obstacle draws that were rejected because they touched the arm at
    its start or goal configuration (0 for hand-made problems).
    """

    centres: np.ndarray
    radii: np.ndarray
    n_rejected: int = 0

    def __post_init__(self):
        centres = np.asarray(self.centres, dtype=np.float64).reshape(-1, 2)
        radii = np.asarray(self.radii, dtype=np.float64).reshape(-1)
        if centres.shape[0] != radii.shape[0]:
            raise ValueError(f"{centres.shape[0]} centres but {radii.shape[0]} radii")
        if not (np.all(np.isfinite(centres)) and np.all(np.isfinite(radii))):
            raise ValueError("obstacle centres and radii must be finite")
        if np.any(radii <= 0):
            raise ValueError(f"obstacle radii must be positive, got {radii}")
        centres.setflags(write=False)
        radii.setflags(write=False)
        object.__setattr__(self, "centres", centres)
        object.__setattr__(self, "radii", radii)

    @property
    def n_obstacles(self) -> int:
        return int(self.radii.shape[0])


def draw_discs(
    seed: int,
    pool: str,
    problem_id: int,
    *,
    blocked: Callable[[np.ndarray, float], bool],
    min_obstacles: int = 1,
    max_obstacles: int = 8,
    box: float = 1.2,
    min_radius: float = 0.05,
    max_radius: float = 0.25,
    max_redraws: int = 10_000,
    near: Callable[[np.random.Generator, float], np.ndarray] | None = None,
    near_fraction: float = 0.0,
) -> Problem:
    """Draw one disc problem from ``primsel.seeding.rng(seed, pool, problem_id)``.

    The obstacle count is uniform in ``{min_obstacles, ..., max_obstacles}``; each obstacle's
    centre is uniform in ``[-box, box]^2`` and its radius uniform in
    ``[min_radius, max_radius]``; an obstacle for which ``blocked(centre, radius)`` holds
    (it touches the robot at its start or goal) is redrawn, at most ``max_redraws`` times.

    Parameters
    ----------
    seed, pool, problem_id : int, str, int
        The key of the problem's generator (``problem_id >= 0``).
    blocked : callable
        ``blocked(centre (2,), radius) -> bool``: True for an obstacle that must be redrawn.
    min_obstacles, max_obstacles, box, min_radius, max_radius, max_redraws
        The distribution, see above.
    near, near_fraction : callable or None, float
        ``near(generator, radius) -> centre (2,)``: with it and ``near_fraction > 0``, one
        uniform draw per obstacle makes it, with probability ``near_fraction``, a near
        obstacle: radius drawn first, centre ``near(generator, radius)``, in every redraw.

    Returns
    -------
    Problem
        The obstacles, with ``n_rejected`` the number of redrawn obstacles.

    Raises
    ------
    ValueError
        If ``problem_id`` is negative.
    RuntimeError
        If an obstacle is still blocked after ``max_redraws`` draws.
    """
    if problem_id < 0:
        raise ValueError(f"problem_id must be non-negative, got {problem_id}")
    g = keyed_rng(int(seed), str(pool), int(problem_id))
    m = int(g.integers(min_obstacles, max_obstacles + 1))
    centres = np.zeros((m, 2))
    radii = np.zeros(m)
    rejected = 0
    for j in range(m):
        close = near is not None and near_fraction > 0 and g.uniform() < near_fraction
        for _ in range(max_redraws):
            if close:
                r = float(g.uniform(min_radius, max_radius))
                c = near(g, r)
            else:
                c = g.uniform(-box, box, size=2)
                r = float(g.uniform(min_radius, max_radius))
            if not blocked(c, r):
                break
            rejected += 1
        else:
            raise RuntimeError(
                f"could not place obstacle {j} of problem {problem_id} "
                f"clear of start and goal in {max_redraws} draws"
            )
        centres[j] = c
        radii[j] = r
    return Problem(centres, radii, n_rejected=rejected)


def require_problems(problems: Sequence) -> None:
    """Raise a TypeError naming the first element of ``problems`` that is not a Problem.

    Parameters
    ----------
    problems : sequence
        What should be problems.

    Raises
    ------
    TypeError
        If an element is not a :class:`Problem`.
    """
    for i, p in enumerate(problems):
        if not isinstance(p, Problem):
            raise TypeError(f"problems[{i}] is {type(p).__name__}, not Problem")
