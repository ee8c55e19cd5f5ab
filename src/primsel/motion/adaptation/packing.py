"""Inputs and outputs of the compiled kernel, grouped into numba-friendly named tuples.

Each group is a :class:`typing.NamedTuple` of arrays and scalars; numba passes named tuples
to compiled functions as typed structs, so the kernel reads ``tables.cx`` or
``settings.max_rounds`` instead of taking every array as its own positional argument.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from primsel.motion.adaptation.params import AdaptParams
from primsel.motion.collision import check_path_array, densify
from primsel.motion.geometry import N_LINKS
from primsel.motion.problems import Problem, require_problems


class ObstacleTables(NamedTuple):
    """Padded obstacle tables for the compiled checker (see ``arm.obstacle_tables``).

    For one problem of an n-link arm the shapes are ``cx``, ``cy``, ``r2`` (M,), ``link_obs``
    (n, M) int64 and ``link_cnt`` (n,) int64; :meth:`stack` builds them stacked over P
    problems, with a leading axis P. ``link_obs[..., k, :link_cnt[..., k]]`` lists the
    obstacles link k can reach.
    """

    cx: np.ndarray
    cy: np.ndarray
    r2: np.ndarray
    link_obs: np.ndarray
    link_cnt: np.ndarray

    @classmethod
    def stack(cls, problems: Sequence[Problem], lengths: np.ndarray) -> ObstacleTables:
        """Tables of ``problems``, padded to the largest obstacle count and stacked.

        Parameters
        ----------
        problems : sequence of Problem
            The problems (none gives empty tables, for an empty set of pairs).
        lengths : numpy.ndarray
            Link lengths (n,), one per link, which decide the obstacles each link can reach.

        Returns
        -------
        ObstacleTables
            Arrays with a leading axis of ``len(problems)``.

        Raises
        ------
        TypeError
            If an element is not a :class:`~primsel.motion.problems.Problem`.
        """
        require_problems(problems)
        m = max(1, max((p.n_obstacles for p in problems), default=0))
        n = len(problems)
        reach = np.cumsum(np.asarray(lengths, dtype=np.float64).reshape(-1))
        n_links = reach.shape[0]
        cx = np.zeros((n, m))
        cy = np.zeros((n, m))
        r2 = np.zeros((n, m))
        link_obs = np.zeros((n, n_links, m), dtype=np.int64)
        link_cnt = np.zeros((n, n_links), dtype=np.int64)
        for i, p in enumerate(problems):
            k = p.n_obstacles
            cx[i, :k] = p.centres[:, 0]
            cy[i, :k] = p.centres[:, 1]
            r2[i, :k] = p.radii * p.radii
            gap = np.hypot(p.centres[:, 0], p.centres[:, 1]) - p.radii
            for j in range(n_links):
                idx = np.flatnonzero(gap < reach[j])
                link_obs[i, j, : idx.size] = idx
                link_cnt[i, j] = idx.size
        return cls(cx, cy, r2, link_obs, link_cnt)

    def of(self, i: int) -> ObstacleTables:
        """The tables of problem ``i`` of stacked tables.

        Parameters
        ----------
        i : int
            Index along the leading (problem) axis.

        Returns
        -------
        ObstacleTables
            Views ``cx[i]`` .. ``link_cnt[i]``, the shapes of one problem (padded width M).
        """
        return ObstacleTables(*(a[i] for a in self))


class PackedPaths(NamedTuple):
    """Primitive paths densified at e, concatenated: ``dense`` (N, n_links), ``offsets`` (m+1,)."""

    dense: np.ndarray
    offsets: np.ndarray

    @classmethod
    def build(
        cls, paths: Sequence[np.ndarray | None], resolution: float, n_links: int = N_LINKS
    ) -> PackedPaths:
        """Densify and concatenate ``paths``; a None path is stored as an empty one.

        Parameters
        ----------
        paths : sequence of numpy.ndarray or None
            Waypoint paths (m_j, n_links).
        resolution : float
            Discretisation resolution e.
        n_links : int
            The arm's number of links (the columns of every path): 4, the paper's arm, by
            default.

        Returns
        -------
        PackedPaths
            Path j is ``dense[offsets[j]:offsets[j + 1]]``.

        Raises
        ------
        ValueError
            If a path is not a valid (m_j, n_links) path
            (:func:`primsel.motion.collision.check_path_array`).
        """
        dens = []
        for i, p in enumerate(paths):
            if p is None:
                dens.append(np.zeros((0, n_links)))
            else:
                dens.append(densify(check_path_array(p, f"paths[{i}]", n_links), resolution))
        offsets = np.zeros(len(dens) + 1, dtype=np.int64)
        offsets[1:] = np.cumsum([d.shape[0] for d in dens])
        dense = np.ascontiguousarray(np.concatenate(dens)) if dens else np.zeros((0, n_links))
        return cls(dense, offsets)

    def path(self, i: int) -> np.ndarray:
        """Densified path ``i``.

        Parameters
        ----------
        i : int
            Path index, ``0 <= i < len(offsets) - 1``.

        Returns
        -------
        numpy.ndarray
            View ``dense[offsets[i]:offsets[i + 1]]``, (n_i, n_links); (0, n_links) for a
            None path.
        """
        return self.dense[self.offsets[i] : self.offsets[i + 1]]


class Pairs(NamedTuple):
    """(problem, primitive) pairs, int64 (n_pairs,) each.

    ``prob`` and ``prim`` index the packed :class:`ObstacleTables` and :class:`PackedPaths`;
    ``key_prob`` and ``key_prim`` are the caller's ids, which key the random numbers.
    """

    prob: np.ndarray
    prim: np.ndarray
    key_prob: np.ndarray
    key_prim: np.ndarray


class Trials(NamedTuple):
    """Work items of the trial kernel: pair index and trial index, int64 (n_items,) each."""

    pair: np.ndarray
    trial: np.ndarray


class TrialOutcomes(NamedTuple):
    """Per-trial outputs of the kernel, (n_items,) each; the kernel writes them in place."""

    success: np.ndarray
    rounds: np.ndarray
    checks: np.ndarray
    cap_hit: np.ndarray
    max_length_ratio: np.ndarray
    certified: np.ndarray

    @classmethod
    def empty(cls, n: int) -> TrialOutcomes:
        """Outcome arrays of ``n`` trials (failed, 0 rounds, 0 checks, ratio 1, uncertified).

        ``certified`` tells, for a successful trial, whether its adapted path (the straight
        segments between the final control points) is also certified collision-free over the
        whole motion (:func:`primsel.motion.certify.path_certified`); success itself is
        decided at resolution e, as in the paper.

        Parameters
        ----------
        n : int
            Number of trials (work items).

        Returns
        -------
        TrialOutcomes
            ``success``, ``cap_hit`` and ``certified`` bool, ``rounds`` and ``checks``
            int64, ``max_length_ratio`` float64, each (n,), for the kernel to fill.
        """
        return cls(
            np.zeros(n, dtype=np.bool_),
            np.zeros(n, dtype=np.int64),
            np.zeros(n, dtype=np.int64),
            np.zeros(n, dtype=np.bool_),
            np.ones(n),
            np.zeros(n, dtype=np.bool_),
        )


class TrialSettings(NamedTuple):
    """:class:`AdaptParams` and the robot's joint limits as the trial loop reads them.

    ``sigma`` is in radians, ``taper_w`` holds :meth:`AdaptParams.taper_weights`, ``lower``
    and ``upper`` (n,) are the limits a perturbed control point is clamped to, and
    ``time_limit`` <= 0 disables the wall-clock cutoff.
    """

    resolution: float
    sigma: float
    taper_w: np.ndarray
    merge_gap: int
    max_rounds: int
    length_cap: float
    lower: np.ndarray
    upper: np.ndarray
    time_limit: float

    @classmethod
    def build(cls, params: AdaptParams, lower: np.ndarray, upper: np.ndarray) -> TrialSettings:
        """Settings of ``params`` for a robot with joint limits ``[lower, upper]``.

        Parameters
        ----------
        params : AdaptParams
            The adaptation parameters.
        lower, upper : numpy.ndarray
            float64 (n,): the robot's joint limits.

        Returns
        -------
        TrialSettings
            The loop's view of the parameters.
        """
        return cls(
            params.resolution,
            params.sigma,
            params.taper_weights(),
            params.merge_gap,
            params.max_rounds,
            params.length_cap,
            np.ascontiguousarray(lower, dtype=np.float64),
            np.ascontiguousarray(upper, dtype=np.float64),
            params.time_limit_s or 0.0,
        )
