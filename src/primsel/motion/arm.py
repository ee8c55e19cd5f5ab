"""The planar arm of the motion study (paper V.B): :class:`Arm`, its planning space.

The paper's arm has 4 links (the default); an :class:`Arm` may have any number n >= 2, and
:meth:`Arm.with_links` builds the n-link arm of the study's difficulty levels (the rule:
``docs/motion.md``, "The n-link arm and clutter"). An :class:`Arm` holds the link lengths,
start and goal; its kinematics are
:mod:`primsel.motion.geometry`'s, its configuration check the exact compiled one of
:mod:`primsel.motion.collision` and its motion and path checks the certified ones of
:mod:`primsel.motion.certify` (a whole straight motion proven free, not samples at a
resolution: ``docs/certification.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from primsel.motion.certify import motion_certified, path_is_certified
from primsel.motion.collision import config_collides, config_collides_q, obstacle_tables
from primsel.motion.geometry import (
    DEFAULT_GOAL,
    DEFAULT_START,
    JOINT_LIMIT,
    N_LINKS,
    joint_positions,
)


@dataclass(frozen=True)
class Arm:
    """A planar serial arm of n >= 2 links with revolute joints, base at the origin.

    ``link_lengths`` (n positive lengths) defaults to the paper's 4 x 0.25 (reach 1.0);
    ``start`` and ``goal`` (n joint angles each, within ``+-joint_limit``) are the fixed
    start and goal configurations of every problem (see
    :data:`~primsel.motion.geometry.DEFAULT_START`). :meth:`with_links` builds the n-link
    arm of the study's rule.
    """

    link_lengths: tuple[float, ...] = (0.25, 0.25, 0.25, 0.25)
    start: tuple[float, ...] = DEFAULT_START
    goal: tuple[float, ...] = DEFAULT_GOAL
    joint_limit: float = JOINT_LIMIT
    _lengths: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        lengths = np.asarray(self.link_lengths, dtype=np.float64)
        if lengths.ndim != 1 or lengths.shape[0] < 2:
            raise ValueError(
                f"the arm needs 2 or more links, got link_lengths of shape {lengths.shape}"
            )
        n = lengths.shape[0]
        if not np.all(np.isfinite(lengths) & (lengths > 0)):
            raise ValueError(f"link lengths must be positive, got {self.link_lengths}")
        for name in ("start", "goal"):
            q = np.asarray(getattr(self, name), dtype=np.float64)
            if q.shape != (n,):
                raise ValueError(
                    f"{name} must have {n} joint angles (one per link), got shape {q.shape}"
                )
            if not np.all(np.isfinite(q)):
                raise ValueError(f"{name} {tuple(q)} has non-finite joint angles")
            if np.any(np.abs(q) > self.joint_limit):
                raise ValueError(
                    f"{name} {tuple(q)} violates the joint limits +-{self.joint_limit}"
                )
        lengths.setflags(write=False)
        object.__setattr__(self, "_lengths", lengths)

    @classmethod
    def with_links(cls, n_links: int) -> Arm:
        """The n-link arm of the study's difficulty levels (at n = 4, the paper's arm).

        The rule: total reach 1, every link ``1 / n`` long; start
        ``(pi/4, -pi/4, 0, ..., 0)`` (the first link at +45 degrees, the others horizontal,
        reaching right) and goal ``(3pi/4, pi/4, 0, ..., 0)`` (its mirror image in the y
        axis, reaching left); joint limits ``+-pi``. At n = 4 these are the default
        arm's lengths, start and goal exactly.

        Parameters
        ----------
        n_links : int
            The number of links, >= 2.

        Returns
        -------
        Arm
            The arm.

        Raises
        ------
        ValueError
            If ``n_links`` is not an integer >= 2.
        """
        if isinstance(n_links, bool) or not isinstance(n_links, int | np.integer):
            raise ValueError(f"n_links must be an integer >= 2, got {n_links!r}")
        n = int(n_links)
        if n < 2:
            raise ValueError(f"n_links must be an integer >= 2, got {n}")
        rest = (0.0,) * (n - 2)
        return cls(
            link_lengths=(1.0 / n,) * n,
            start=(math.pi / 4, -math.pi / 4, *rest),
            goal=(3 * math.pi / 4, math.pi / 4, *rest),
        )

    @property
    def n_links(self) -> int:
        """The number of links n."""
        return int(self._lengths.shape[0])

    @property
    def lengths(self) -> np.ndarray:
        """Link lengths as a read-only float64 array (n,)."""
        return self._lengths

    @property
    def start_q(self) -> np.ndarray:
        """The start configuration as a float64 array (n,)."""
        return np.asarray(self.start, dtype=np.float64)

    @property
    def goal_q(self) -> np.ndarray:
        """The goal configuration as a float64 array (n,)."""
        return np.asarray(self.goal, dtype=np.float64)

    def endpoints(self, problem) -> tuple[np.ndarray, np.ndarray]:
        """The start and goal of ``problem``: the arm's fixed ones, for every problem.

        Parameters
        ----------
        problem : object
            A problem of this space.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            float64 ``(state_dim,)`` start and goal.
        """
        return self.start_q, self.goal_q

    def sweep_point(self, s: float, u: float) -> np.ndarray:
        """A point of the arm on the straight start-goal motion.

        The arm at ``q(s) = start + s (goal - start)``, and on it the point at arc length
        ``u`` times the reach from the base (the clutter generator of
        :class:`~primsel.motion.planar_arm.ProblemSampler` places obstacles near these).

        Parameters
        ----------
        s : float
            Where on the joint-space line, in [0, 1] (0: start, 1: goal).
        u : float
            Where on the arm, in [0, 1] (0: the base, 1: the tip).

        Returns
        -------
        numpy.ndarray
            float64 (2,), the point.
        """
        q = self.start_q + float(s) * (self.goal_q - self.start_q)
        pts = joint_positions(q, self._lengths)
        ends = np.cumsum(self._lengths)
        t = min(max(float(u), 0.0), 1.0) * ends[-1]
        k = min(int(np.searchsorted(ends, t)), self.n_links - 1)
        f = (t - (ends[k] - self._lengths[k])) / self._lengths[k]
        f = min(max(f, 0.0), 1.0)
        return pts[k] + f * (pts[k + 1] - pts[k])

    def joint_positions(self, q: np.ndarray) -> np.ndarray:
        """Forward kinematics, see :func:`~primsel.motion.geometry.joint_positions`.

        Parameters
        ----------
        q : array_like
            Joint angles (rad), (m, n) or (n,), n the number of links.

        Returns
        -------
        numpy.ndarray
            Base, joint and tip positions (m, n + 1, 2) or (n + 1, 2), in the units of the
            lengths.
        """
        return joint_positions(q, self._lengths)

    # The planning space (primsel.motion.planning.PlanningSpace): what OMPL needs.

    @property
    def state_dim(self) -> int:
        """Dimension of the configuration space (the number of joints n)."""
        return self.n_links

    def state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint limits, arrays (n,) each.

        Returns
        -------
        tuple of numpy.ndarray
            ``(-joint_limit, ...)`` and ``(joint_limit, ...)``.
        """
        n = self.n_links
        return np.full(n, -self.joint_limit), np.full(n, self.joint_limit)

    def checkers(self, problem, resolution: float):
        """Validity and motion checkers of ``problem`` for a planner.

        Parameters
        ----------
        problem : Problem
            Anything with ``centres`` (m, 2) and ``radii`` (m,) of circular obstacles.
        resolution : float
            Joint-space resolution e of the planning-space interface; not used: the motion
            check is certified, not sampled.

        Returns
        -------
        state_free : callable
            ``state_free(s) -> bool``: True when configuration ``s`` (indexable ``s[0]`` ..
            ``s[n - 1]``, e.g. an OMPL state) collides with no obstacle (exact,
            :func:`~primsel.motion.collision.config_collides_q`).
        motion_free : callable
            ``motion_free(s1, s2) -> bool``: True when the whole straight joint-space motion
            is certified free (:func:`~primsel.motion.certify.motion_certified`: at least
            ``MIN_CLEARANCE / 2`` from every obstacle).
        """
        tables = (self._lengths, *obstacle_tables(self._lengths, problem.centres, problem.radii))
        n = self.n_links
        if n == N_LINKS:  # the paper's arm: the scalar 4-link check (the same arithmetic)

            def state_free(s) -> bool:
                return not config_collides(s[0], s[1], s[2], s[3], *tables)

            def motion_free(s1, s2) -> bool:
                # fresh arrays per call: OMPL may call from more than one thread
                a = np.array((s1[0], s1[1], s1[2], s1[3]))
                b = np.array((s2[0], s2[1], s2[2], s2[3]))
                return motion_certified(a, b, *tables)

            return state_free, motion_free

        def state_free_n(s) -> bool:
            return not config_collides_q(np.array([s[i] for i in range(n)]), *tables)

        def motion_free_n(s1, s2) -> bool:
            a = np.array([s1[i] for i in range(n)])
            b = np.array([s2[i] for i in range(n)])
            return motion_certified(a, b, *tables)

        return state_free_n, motion_free_n

    def path_is_valid(self, path: np.ndarray, problem, resolution: float) -> bool:
        """True when every straight segment of ``path`` is certified free in ``problem``.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoint path (m, n).
        problem : Problem
            Anything with ``centres`` and ``radii`` of circular obstacles.
        resolution : float
            Joint-space resolution e of the planning-space interface; not used (the check
            is certified, not sampled).

        Returns
        -------
        bool
            :func:`~primsel.motion.certify.path_is_certified` of the path in the problem:
            the test ``motion_free`` of :meth:`checkers` applies, on every segment.
        """
        return path_is_certified(path, self._lengths, problem.centres, problem.radii)


#: The study's arm (default link lengths, start and goal).
DEFAULT_ARM = Arm()
