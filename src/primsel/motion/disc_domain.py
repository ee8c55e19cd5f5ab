"""What every motion domain of disc problems shares, as a mixin of domain methods.

:class:`DiscProblemDomain` gives a domain whose problems are
:class:`~primsel.motion.problems.Problem` (discs in the plane) the features, packing and
summary members of the :class:`~primsel.motion.domain.MotionDomain` protocol, from
:mod:`primsel.motion.features` and :mod:`primsel.motion.problem_files`. Both domains,
:mod:`primsel.motion.planar_arm` and :mod:`primsel.motion.point_robot`, inherit it; like
them, it does not import :mod:`primsel.motion.domain` (the registry imports the domains).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from primsel.motion.features import features
from primsel.motion.problem_files import pack_paths, pack_problems, unpack_paths, unpack_problems
from primsel.motion.problems import Problem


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
