"""Disc problems: circular obstacles in the plane, their sampler, features and storage.

A problem is its obstacle set (the start and goal are fixed by the robot: the
:class:`~primsel.motion.arm.Arm`, or the point of :mod:`primsel.motion.point_robot`).
Problems are drawn from ``primsel.seeding.rng(seed, pool, problem_id)``
(:func:`draw_discs`), so a problem depends only on (seed, pool name, id) and never on which
job draws it or in what order. Both motion domains share these problems, their grid
features and their ``.npz`` packing.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from primsel.motion.arm import Arm
from primsel.motion.geometry import link_collisions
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


@dataclass(frozen=True)
class ProblemSampler:
    """Random problems of the motion study.

    Defaults (documented choices, the paper gives none):

    * obstacle count uniform in ``{min_obstacles, ..., max_obstacles}`` = 1..8;
    * centres uniform in the task-space box ``[-box, box]^2`` with ``box = 1.2`` (20 % beyond
      the arm's reach of 1.0, so obstacles can also sit just outside the reach);
    * radii uniform in ``[0.05, 0.25]`` (from a fifth of a link to a whole link length);
    * an obstacle touching the arm at the start or goal configuration is redrawn
      (centre and radius both), at most ``max_redraws`` times per obstacle;
    * ``clutter`` (default 0, not from the paper): the probability that an obstacle is placed
      near the straight start-goal sweep instead (centre :meth:`Arm.sweep_point` at uniform
      s, u plus an offset uniform in ``[-r, r]^2``, clipped to the box), so the straight
      path is rarely free; at 0 nothing extra is drawn (the problems without the option).
    """

    arm: Arm = Arm()
    min_obstacles: int = 1
    max_obstacles: int = 8
    box: float = 1.2
    min_radius: float = 0.05
    max_radius: float = 0.25
    max_redraws: int = 10_000
    clutter: float = 0.0

    def __post_init__(self):
        if not 0 <= self.min_obstacles <= self.max_obstacles:
            raise ValueError(
                f"need 0 <= min_obstacles <= max_obstacles, got {self.min_obstacles}, "
                f"{self.max_obstacles}"
            )
        if not 0 < self.min_radius <= self.max_radius:
            raise ValueError(
                f"need 0 < min_radius <= max_radius, got {self.min_radius}, {self.max_radius}"
            )
        if not self.box > 0:
            raise ValueError(f"box must be positive, got {self.box}")
        if not 0.0 <= self.clutter <= 1.0:
            raise ValueError(f"clutter must be in [0, 1], got {self.clutter}")

    def _near_sweep(self, g: np.random.Generator, radius: float) -> np.ndarray:
        c = self.arm.sweep_point(g.uniform(), g.uniform()) + g.uniform(-radius, radius, size=2)
        return np.clip(c, -self.box, self.box)

    def _touches_start_or_goal(self, centre: np.ndarray, radius: float) -> bool:
        q = np.stack([self.arm.start_q, self.arm.goal_q])
        hits = link_collisions(q, self.arm.lengths, centre[None, :], np.array([radius]))
        return bool(np.any(hits))

    def sample(self, seed: int, pool: str, problem_id: int) -> Problem:
        """The problem ``problem_id`` of pool ``pool`` under ``seed`` (deterministic).

        Parameters
        ----------
        seed, pool, problem_id : int, str, int
            The study's seed, the pool's stream name ("library", "train", "test") and the
            problem's index in its pool (>= 0).

        Returns
        -------
        Problem
            See :func:`draw_discs`; obstacles touching the arm at start or goal are redrawn.
        """
        return draw_discs(
            seed,
            pool,
            problem_id,
            blocked=self._touches_start_or_goal,
            min_obstacles=self.min_obstacles,
            max_obstacles=self.max_obstacles,
            box=self.box,
            min_radius=self.min_radius,
            max_radius=self.max_radius,
            max_redraws=self.max_redraws,
            near=self._near_sweep if self.clutter > 0 else None,
            near_fraction=self.clutter,
        )

    def sample_many(self, seed: int, pool: str, problem_ids: Sequence[int]) -> list[Problem]:
        """The problems ``problem_ids`` of pool ``pool``: :meth:`sample` of each, in order.

        Parameters
        ----------
        seed, pool : int, str
            The study's seed and the pool's stream name.
        problem_ids : sequence of int
            Indices in the pool (>= 0), e.g. ``range(n)``; each problem depends only on its id.

        Returns
        -------
        list of Problem
            One problem per id.
        """
        return [self.sample(seed, pool, int(i)) for i in problem_ids]

    def grid(self, n: int = 10) -> np.ndarray:
        """The feature grid vertices (n*n, 2) over the task-space box, row-major in y then x.

        Parameters
        ----------
        n : int
            Vertices per side (>= 2).

        Returns
        -------
        numpy.ndarray
            :func:`feature_grid` of ``box`` and ``n``.
        """
        return feature_grid(self.box, n)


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


def feature_grid(box: float = 1.2, n: int = 10) -> np.ndarray:
    """n x n grid vertices spanning [-box, box]^2 (corners included), shape (n*n, 2).

    Vertex ``i * n + j`` is at ``(x_j, y_i)``, so ``features.reshape(n, n)`` is an image with
    rows along y (for a heat map use ``origin='lower'``).

    Parameters
    ----------
    box : float
        Half-width of the square (task-space units, m for the arm).
    n : int
        Vertices per side, with the ticks ``numpy.linspace(-box, box, n)``.

    Returns
    -------
    numpy.ndarray
        The vertices, float64 (n*n, 2).

    Raises
    ------
    ValueError
        If ``n < 2``.
    """
    if n < 2:
        raise ValueError(f"the grid needs n >= 2 vertices per side, got {n}")
    ticks = np.linspace(-box, box, n)
    gx, gy = np.meshgrid(ticks, ticks)
    return np.column_stack([gx.ravel(), gy.ravel()])


def features(problems: Problem | Sequence[Problem], grid: np.ndarray | None = None) -> np.ndarray:
    """Distance from each grid vertex to the nearest obstacle boundary, 0 inside an obstacle.

    A problem without obstacles has no nearest boundary: its features are +inf (the
    default sampler draws >= 1 obstacle).

    Parameters
    ----------
    problems : Problem or sequence of Problem
        One problem or several.
    grid : numpy.ndarray, optional
        Grid vertices (d, 2); None means :func:`feature_grid` with its defaults (box 1.2,
        10 x 10, d = 100).

    Returns
    -------
    numpy.ndarray
        float64 (d,) for one problem or (n_problems, d) for a sequence: the distance
        ``|vertex - centre| - radius`` to the nearest obstacle, clipped at 0.

    Raises
    ------
    ValueError
        If ``grid`` is not of shape (d, 2).
    """
    if grid is None:
        grid = feature_grid()
    grid = np.asarray(grid, dtype=np.float64)
    if grid.ndim != 2 or grid.shape[1] != 2:
        raise ValueError(f"grid must have shape (d, 2), got {grid.shape}")
    single = isinstance(problems, Problem)
    probs = [problems] if single else list(problems)
    out = np.full((len(probs), grid.shape[0]), np.inf)
    for i, p in enumerate(probs):
        if p.n_obstacles:
            diff = grid[:, None, :] - p.centres[None, :, :]
            dist = np.sqrt(np.sum(diff * diff, axis=2)) - p.radii[None, :]
            out[i] = np.maximum(dist.min(axis=1), 0.0)
    return out[0] if single else out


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


def pack_problems(problems: Sequence[Problem]) -> dict[str, np.ndarray]:
    """Problems as padded arrays for .npz storage: centres (n, M, 2), radii (n, M), counts (n,).

    Parameters
    ----------
    problems : sequence of Problem
        The problems, in order.

    Returns
    -------
    dict
        ``centres`` float64 (n, M, 2) and ``radii`` float64 (n, M), M the largest obstacle
        count, padded with NaN; ``counts`` int64 (n,) obstacles per problem; ``n_rejected``
        int64 (n,) the sampler's rejection counts.
    """
    n = len(problems)
    m = max((p.n_obstacles for p in problems), default=0)
    centres = np.full((n, m, 2), np.nan)
    radii = np.full((n, m), np.nan)
    counts = np.zeros(n, dtype=np.int64)
    rejected = np.zeros(n, dtype=np.int64)
    for i, p in enumerate(problems):
        k = p.n_obstacles
        centres[i, :k] = p.centres
        radii[i, :k] = p.radii
        counts[i] = k
        rejected[i] = p.n_rejected
    return {"centres": centres, "radii": radii, "counts": counts, "n_rejected": rejected}


def unpack_problems(
    centres: np.ndarray, radii: np.ndarray, counts: np.ndarray, n_rejected: np.ndarray | None = None
) -> list[Problem]:
    """Inverse of :func:`pack_problems`.

    Parameters
    ----------
    centres : numpy.ndarray
        Padded centres (n, M, 2).
    radii : numpy.ndarray
        Padded radii (n, M).
    counts : numpy.ndarray
        Obstacles per problem (n,), ``0 <= counts[i] <= M``; padding beyond them is ignored.
    n_rejected : numpy.ndarray, optional
        Rejection counts (n,); None means 0 for every problem.

    Returns
    -------
    list of Problem
        Problem i has the first ``counts[i]`` obstacles of row i (copies).

    Raises
    ------
    ValueError
        If the shapes do not match or a count is out of range; ``Problem`` raises it too for
        non-finite or non-positive obstacle values.
    """
    centres = np.asarray(centres, dtype=np.float64)
    radii = np.asarray(radii, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.int64)
    n = counts.shape[0]
    if centres.ndim != 3 or centres.shape[0] != n or centres.shape[2] != 2:
        raise ValueError(f"centres must have shape ({n}, M, 2), got {centres.shape}")
    if radii.shape != centres.shape[:2]:
        raise ValueError(f"radii must have shape {centres.shape[:2]}, got {radii.shape}")
    if np.any(counts < 0) or np.any(counts > centres.shape[1]):
        raise ValueError("obstacle counts out of range of the padded arrays")
    rej = np.zeros(n, dtype=np.int64) if n_rejected is None else np.asarray(n_rejected)
    return [
        Problem(
            centres[i, : counts[i]].copy(), radii[i, : counts[i]].copy(), n_rejected=int(rej[i])
        )
        for i in range(n)
    ]


def pack_paths(paths: Sequence[np.ndarray | None], dim: int = 4) -> dict[str, np.ndarray]:
    """Ragged (m_i, dim) paths as ``path_points`` (sum m_i, dim) + ``path_offsets`` (n+1,).

    Parameters
    ----------
    paths : sequence of numpy.ndarray or None
        Waypoint paths of ``dim``-dimensional states; ``None`` (an unsolved problem) is
        stored as an empty path.
    dim : int
        State dimension (the number of links for the planar arm; 4 by default).

    Returns
    -------
    dict
        ``path_points`` (float64) and ``path_offsets`` (int64): path i is
        ``path_points[path_offsets[i]:path_offsets[i + 1]]``.

    Raises
    ------
    ValueError
        If a path is not of shape (m, dim).
    """
    arrays = [np.zeros((0, dim)) if p is None else np.asarray(p, dtype=np.float64) for p in paths]
    for i, a in enumerate(arrays):
        if a.ndim != 2 or a.shape[1] != dim:
            raise ValueError(f"path {i} must have shape (m, {dim}), got {a.shape}")
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    offsets[1:] = np.cumsum([a.shape[0] for a in arrays])
    points = np.concatenate(arrays) if arrays else np.zeros((0, dim))
    return {"path_points": points, "path_offsets": offsets}


def unpack_paths(path_points: np.ndarray, path_offsets: np.ndarray) -> list[np.ndarray | None]:
    """Inverse of :func:`pack_paths` (empty paths come back as ``None``).

    Parameters
    ----------
    path_points : numpy.ndarray
        All waypoints, concatenated (sum m_i, dim).
    path_offsets : numpy.ndarray
        Start of every path in ``path_points`` and the total, int (n+1,).

    Returns
    -------
    list of numpy.ndarray or None
        Path i as a float64 copy (m_i, dim), or None where ``m_i == 0`` (an unsolved problem).
    """
    offsets = np.asarray(path_offsets, dtype=np.int64)
    out: list[np.ndarray | None] = []
    for a, b in zip(offsets[:-1], offsets[1:], strict=True):
        out.append(np.array(path_points[a:b], dtype=np.float64) if b > a else None)
    return out


class DiscProblemDomain:
    """What every domain of disc problems shares: features, packing, summaries.

    A domain whose problems are :class:`Problem` (discs in the plane) inherits these
    methods of the :class:`~primsel.motion.domain.MotionDomain` protocol; it provides
    ``feature_grid()`` and ``state_dim``.
    """

    def features(self, problems: Sequence[Problem]) -> np.ndarray:
        """Distances from the grid vertices to the nearest obstacle (0 inside).

        Parameters
        ----------
        problems : sequence of Problem
            The problems.

        Returns
        -------
        numpy.ndarray
            (n_problems, n_grid_vertices).
        """
        return features(list(problems), self.feature_grid())

    def empty_problem(self) -> Problem:
        """A problem without discs."""
        return Problem(np.zeros((0, 2)), np.zeros(0))

    def pack_problems(self, problems: Sequence[Problem]) -> dict[str, np.ndarray]:
        """See :func:`pack_problems`.

        Parameters
        ----------
        problems : sequence of Problem
            The problems.

        Returns
        -------
        dict of numpy.ndarray
            ``centres``, ``radii``, ``counts``, ``n_rejected``.
        """
        return pack_problems(problems)

    def unpack_problems(self, packed: Mapping[str, np.ndarray]) -> list[Problem]:
        """Inverse of :meth:`pack_problems`.

        Parameters
        ----------
        packed : mapping
            ``centres``, ``radii``, ``counts`` and optionally ``n_rejected`` (other keys
            are ignored).

        Returns
        -------
        list of Problem
            The problems.
        """
        return unpack_problems(
            packed["centres"], packed["radii"], packed["counts"], packed.get("n_rejected")
        )

    def problem_summary(self, problems: Sequence[Problem]) -> dict:
        """Obstacle and rejected-draw counts of a pool.

        Parameters
        ----------
        problems : sequence of Problem
            The pool.

        Returns
        -------
        dict
            ``n_obstacles``, ``n_rejected_draws``.
        """
        return {
            "n_obstacles": int(sum(p.n_obstacles for p in problems)),
            "n_rejected_draws": int(sum(p.n_rejected for p in problems)),
        }

    def pack_paths(self, paths: Sequence[np.ndarray | None]) -> dict[str, np.ndarray]:
        """(m, state_dim) paths, see :func:`pack_paths`.

        Parameters
        ----------
        paths : sequence of numpy.ndarray or None
            The paths (None: unsolved).

        Returns
        -------
        dict of numpy.ndarray
            ``path_points``, ``path_offsets``.
        """
        return pack_paths(paths, dim=self.state_dim)

    def unpack_paths(self, path_points: np.ndarray, path_offsets: np.ndarray) -> list:
        """See :func:`unpack_paths`.

        Parameters
        ----------
        path_points, path_offsets : numpy.ndarray
            The packed paths.

        Returns
        -------
        list of numpy.ndarray or None
            The paths (None for an empty one).
        """
        return unpack_paths(path_points, path_offsets)
