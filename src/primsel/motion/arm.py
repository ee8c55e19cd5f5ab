"""The 4-link planar arm of the motion study (paper V.B): :class:`Arm`, its planning space.

An :class:`Arm` holds the link lengths, start and goal; its kinematics are
:mod:`primsel.motion.geometry`'s, its configuration check the exact compiled one of
:mod:`primsel.motion.collision` and its motion and path checks the certified ones of
:mod:`primsel.motion.certify` (a whole straight motion proven free, not samples at a
resolution: ``docs/certification.md``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from primsel.motion.certify import motion_certified, path_is_certified
from primsel.motion.collision import config_collides, obstacle_tables
from primsel.motion.geometry import (
    DEFAULT_GOAL,
    DEFAULT_START,
    JOINT_LIMIT,
    N_LINKS,
    joint_positions,
)


@dataclass(frozen=True)
class Arm:
    """A planar serial arm with revolute joints, base at the origin.

    ``link_lengths`` defaults to 4 x 0.25 (reach 1.0); ``start`` and ``goal`` are the fixed
    start and goal configurations of every problem (see
    :data:`~primsel.motion.geometry.DEFAULT_START`).
    """

    link_lengths: tuple[float, ...] = (0.25, 0.25, 0.25, 0.25)
    start: tuple[float, ...] = DEFAULT_START
    goal: tuple[float, ...] = DEFAULT_GOAL
    joint_limit: float = JOINT_LIMIT
    _lengths: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        lengths = np.asarray(self.link_lengths, dtype=np.float64)
        if lengths.shape != (N_LINKS,):
            raise ValueError(
                f"the arm has {N_LINKS} links, got link_lengths of shape {lengths.shape}"
            )
        if not np.all(lengths > 0):
            raise ValueError(f"link lengths must be positive, got {self.link_lengths}")
        for name in ("start", "goal"):
            q = np.asarray(getattr(self, name), dtype=np.float64)
            if q.shape != (N_LINKS,):
                raise ValueError(f"{name} must have {N_LINKS} joint angles, got shape {q.shape}")
            if np.any(np.abs(q) > self.joint_limit):
                raise ValueError(
                    f"{name} {tuple(q)} violates the joint limits +-{self.joint_limit}"
                )
        lengths.setflags(write=False)
        object.__setattr__(self, "_lengths", lengths)

    @property
    def lengths(self) -> np.ndarray:
        """Link lengths as a read-only float64 array (4,)."""
        return self._lengths

    @property
    def start_q(self) -> np.ndarray:
        """The start configuration as a float64 array (4,)."""
        return np.asarray(self.start, dtype=np.float64)

    @property
    def goal_q(self) -> np.ndarray:
        """The goal configuration as a float64 array (4,)."""
        return np.asarray(self.goal, dtype=np.float64)

    def joint_positions(self, q: np.ndarray) -> np.ndarray:
        """Forward kinematics, see :func:`~primsel.motion.geometry.joint_positions`.

        Parameters
        ----------
        q : array_like
            Joint angles (rad), (n, 4) or (4,).

        Returns
        -------
        numpy.ndarray
            Base, joint and tip positions (n, 5, 2) or (5, 2), in the units of the lengths.
        """
        return joint_positions(q, self._lengths)

    # The planning space (primsel.motion.planning.PlanningSpace): what OMPL needs.

    @property
    def state_dim(self) -> int:
        """Dimension of the configuration space (the number of joints)."""
        return N_LINKS

    def state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint limits, arrays (4,) each.

        Returns
        -------
        tuple of numpy.ndarray
            ``(-joint_limit, ...)`` and ``(joint_limit, ...)``.
        """
        return np.full(N_LINKS, -self.joint_limit), np.full(N_LINKS, self.joint_limit)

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
            ``s[3]``, e.g. an OMPL state) collides with no obstacle (exact).
        motion_free : callable
            ``motion_free(s1, s2) -> bool``: True when the whole straight joint-space motion
            is certified free (:func:`~primsel.motion.certify.motion_certified`: at least
            ``MIN_CLEARANCE / 2`` from every obstacle).
        """
        tables = (self._lengths, *obstacle_tables(self._lengths, problem.centres, problem.radii))

        def state_free(s) -> bool:
            return not config_collides(s[0], s[1], s[2], s[3], *tables)

        def motion_free(s1, s2) -> bool:
            # fresh arrays per call: OMPL may call from more than one thread
            a = np.array((s1[0], s1[1], s1[2], s1[3]))
            b = np.array((s2[0], s2[1], s2[2], s2[3]))
            return motion_certified(a, b, *tables)

        return state_free, motion_free

    def path_is_valid(self, path: np.ndarray, problem, resolution: float) -> bool:
        """True when every straight segment of ``path`` is certified free in ``problem``.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoint path (m, 4).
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
