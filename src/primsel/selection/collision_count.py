"""Retrieval by collision counting, as in OMPL's Lightning.

:class:`LightningSelector` (``lightning``) and :class:`FullScanSelector` (``fullscan``) need
the motion geometry (stored paths, obstacles), not problem features, so they are not
:class:`~primsel.selection.base.PrimitiveSelector` objects: they answer
:meth:`CollisionCountSelector.select_problems` with the library's paths and the new
problems (:mod:`primsel.selection.registry` lists them with ``inputs="geometry"``, and
with ``in_paper=False``: results built from them are marked as not from the paper).
Selection may import the motion package for this; the motion package never imports
selection.

They count collisions of the compiled arm, of any number of links (the paper's 4 links with
the scalar 4-link check, n links with its n-link form, the same arithmetic), given an
:class:`~primsel.motion.arm.Arm` or the planar-arm domain; another domain counts with its
own ``invalid_state_counter(paths, resolution)`` (the Panda's retargets each candidate to
the query's start and goal first), and a domain without one is refused
(:func:`primsel.motion.planar_arm.arm_of`).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence

import numba
import numpy as np

from primsel.motion.arm import Arm
from primsel.motion.collision import (
    check_path_array,
    config_collides,
    config_collides_q,
    densify,
    obstacle_tables,
)
from primsel.motion.geometry import N_LINKS
from primsel.motion.planar_arm import PlanarArmDomain, arm_of
from primsel.motion.problem_files import unpack_paths, unpack_problems
from primsel.motion.problems import Problem
from primsel.seeding import rng
from primsel.selection.base import check_positive_int

log = logging.getLogger(__name__)


@numba.njit(cache=True)
def count_invalid_states(Q, offsets, candidates, lengths, cx, cy, r2, link_obs, link_cnt, out):
    """out[c] = number of colliding configurations of densified path candidates[c] (4 links).

    Compiled with numba; writes ``out`` in place. The paper's 4-link arm;
    :func:`count_invalid_states_q` is the n-link form (the same counts at n = 4).

    Parameters
    ----------
    Q : (N, 4) float64 ndarray
        The densified configurations (rad) of all library paths, concatenated.
    offsets : (m + 1,) int64 ndarray
        Path j is ``Q[offsets[j]:offsets[j + 1]]``.
    candidates : (c,) int64 ndarray
        Library indices to count.
    lengths : (4,) float64 ndarray
        Link lengths of the arm.
    cx, cy, r2, link_obs, link_cnt : ndarray
        Obstacle tables of the problem, from :func:`primsel.motion.collision.obstacle_tables`.
    out : (c,) int ndarray
        Receives the counts.
    """
    for c in range(candidates.shape[0]):
        j = candidates[c]
        n = 0
        for i in range(offsets[j], offsets[j + 1]):
            if config_collides(
                Q[i, 0], Q[i, 1], Q[i, 2], Q[i, 3], lengths, cx, cy, r2, link_obs, link_cnt
            ):
                n += 1
        out[c] = n


@numba.njit(cache=True)
def count_invalid_states_q(Q, offsets, candidates, lengths, cx, cy, r2, link_obs, link_cnt, out):
    """out[c] = number of colliding configurations of densified path candidates[c] (n links).

    The n-link form of :func:`count_invalid_states`, with
    :func:`primsel.motion.collision.config_collides_q`; writes ``out`` in place.

    Parameters
    ----------
    Q : (N, n) float64 ndarray
        The densified configurations (rad) of all library paths, concatenated.
    offsets : (m + 1,) int64 ndarray
        Path j is ``Q[offsets[j]:offsets[j + 1]]``.
    candidates : (c,) int64 ndarray
        Library indices to count.
    lengths : (n,) float64 ndarray
        Link lengths of the arm.
    cx, cy, r2, link_obs, link_cnt : ndarray
        Obstacle tables of the problem, from :func:`primsel.motion.collision.obstacle_tables`.
    out : (c,) int ndarray
        Receives the counts.
    """
    for c in range(candidates.shape[0]):
        j = candidates[c]
        n = 0
        for i in range(offsets[j], offsets[j + 1]):
            if config_collides_q(Q[i], lengths, cx, cy, r2, link_obs, link_cnt):
                n += 1
        out[c] = n


def _best(cand: np.ndarray, counts: np.ndarray, ranked: bool) -> tuple:
    """The candidate with the fewest invalid states (the first minimum: candidates are
    increasing) and its count; with ``ranked`` every candidate by increasing count."""
    if ranked:
        order = np.argsort(counts, kind="stable")
        return cand[order], np.asarray(counts)[order]
    best = int(np.argmin(counts))
    return int(cand[best]), int(counts[best])


class CollisionCountSelector:
    """Retrieve the stored path with the fewest invalid states in the new problem.

    OMPL's Lightning (experience-based planning) takes the ``n_candidates`` stored paths
    whose start and goal are nearest to the query's, collision-checks each in the new
    problem and repairs the one with the fewest invalid states.  Here every path is
    densified at the study's joint resolution ``resolution`` (e, the discretisation of
    :func:`primsel.motion.collision.densify`, the same states the adaptation checks) and its
    invalid states are the colliding configurations of that discretisation.

    Reading for this study: start and goal are the same for every problem, so the start/goal
    distance of every stored path to every query is zero and Lightning's nearest-neighbour
    step ties everywhere.  The ``n_candidates`` candidates are therefore a random draw
    without replacement from the library, seeded by ``(random_state, query id)`` through
    :func:`primsel.seeding.rng`, so a query gets the same candidates whatever batch it is in.
    ``n_candidates=None`` (or >= the library size) checks every path: the full scan that
    Lightning becomes at its limit.  Ties in the count go to the lowest library index, so
    Lightning with ``n_candidates`` = library size is exactly the full scan.

    Cost model: one collision count per candidate path per query (the price of using the
    geometry instead of a learned metric).  ``select_problems`` reports the wall time of
    each query: obstacle tables, counting and the argmin.  Not charged to the queries:
    densifying the library (done once per call; a library stores its paths that way) and
    the seeded candidate draw (it stands in for Lightning's start/goal nearest-neighbour
    lookup, which ties here; building a keyed generator per query costs ~50 us, an
    artefact of this reading, more than the lookup over a small library would).
    """

    name = "collision_count"

    def __init__(
        self, n_candidates: int | None = None, random_state: int = 0, resolution: float = 0.05
    ):
        self.n_candidates = check_positive_int(n_candidates, "n_candidates", allow_none=True)
        if isinstance(random_state, bool) or not isinstance(random_state, (int, np.integer)):
            raise ValueError(f"random_state must be a non-negative integer, got {random_state!r}")
        if random_state < 0:
            raise ValueError(f"random_state must be a non-negative integer, got {random_state!r}")
        self.random_state = int(random_state)
        if not (isinstance(resolution, (int, float)) and math.isfinite(resolution)):
            raise ValueError(f"resolution must be a positive number, got {resolution!r}")
        if not resolution > 0:
            raise ValueError(f"resolution must be positive, got {resolution!r}")
        self.resolution = float(resolution)

    def get_params(self) -> dict:
        """The constructor parameters and their values."""
        return {
            "n_candidates": self.n_candidates,
            "random_state": self.random_state,
            "resolution": self.resolution,
        }

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({args})"

    # ---- candidates
    def candidates(self, n_paths: int, query_id: int) -> np.ndarray:
        """Library indices (increasing) checked for query ``query_id`` in a library of n_paths.

        Parameters
        ----------
        n_paths : int
            Library size, >= 1.
        query_id : int
            Stable id of the query, >= 0 (keys the seeded draw).

        Returns
        -------
        (min(n_candidates, n_paths),) int64 ndarray
            Distinct sorted library indices; all of ``0 .. n_paths - 1`` when
            ``n_candidates`` is None or at least ``n_paths``.

        Raises
        ------
        ValueError
            If ``n_paths`` is not a positive integer or ``query_id`` not a non-negative one.
        """
        n_paths = check_positive_int(n_paths, "n_paths")
        if isinstance(query_id, bool) or not isinstance(query_id, (int, np.integer)):
            raise ValueError(f"query ids must be non-negative integers, got {query_id!r}")
        if query_id < 0:
            raise ValueError(f"query ids must be non-negative integers, got {query_id!r}")
        if self.n_candidates is None or self.n_candidates >= n_paths:
            return np.arange(n_paths, dtype=np.int64)
        g = rng(self.random_state, "lightning-candidates", int(query_id))
        return np.sort(g.choice(n_paths, size=self.n_candidates, replace=False)).astype(np.int64)

    # ---- selection
    @staticmethod
    def _pack(paths: Sequence[np.ndarray], resolution: float, n_links: int):
        if isinstance(paths, np.ndarray) or len(paths) == 0:
            raise ValueError(
                f"paths must be a non-empty sequence of (m, {n_links}) waypoint arrays"
            )
        dense = []
        for j, p in enumerate(paths):
            if p is None:
                raise ValueError(f"path {j} is None (an unsolved library problem): drop it first")
            dense.append(densify(check_path_array(p, f"path {j}", n_links), resolution))
        offsets = np.zeros(len(dense) + 1, dtype=np.int64)
        offsets[1:] = np.cumsum([q.shape[0] for q in dense])
        return np.ascontiguousarray(np.concatenate(dense)), offsets

    def prepare(
        self,
        paths: Sequence[np.ndarray],
        problems: Sequence[Problem],
        arm: Arm | PlanarArmDomain,
        query_ids: Sequence[int] | None = None,
        ranked: bool = False,
    ) -> Callable[[int], tuple]:
        """Do the untimed set-up of a selection and return its per-query step.

        Densifies the library, draws every query's candidates and loads the compiled
        counting kernel, none of which :meth:`select_problems` charges to a query.

        Parameters
        ----------
        paths : sequence of (m_j, n) arrays
            The library's waypoint paths (index = library index), n the arm's links.
        problems : sequence of Problem
            The new problems.
        arm : Arm or PlanarArmDomain
            The arm of n >= 2 links (link lengths; start and goal are those of the paths),
            or the planar-arm domain of it; another motion domain raises ``ValueError``.
        query_ids : sequence of int, optional
            Stable ids keying Lightning's candidate draw, one per problem (default 0..n-1).
        ranked : bool
            Return every candidate in order instead of the best one (a race's top k).

        Returns
        -------
        query : callable
            ``query(i) -> (index, invalid_count)`` for problem ``i``: its obstacle tables,
            the invalid-state counts of its candidates and the argmin (the timed part of
            :meth:`select_problems`); with ``ranked``, ``query(i) -> (indices, counts)``,
            the candidates by increasing count (ties: lower index first).
        """
        problems = list(problems)
        n = len(problems)
        if not isinstance(arm, Arm | PlanarArmDomain) and hasattr(arm, "invalid_state_counter"):
            return self._prepare_domain(paths, problems, arm, query_ids, ranked)
        arm = arm_of(arm, f"selector {self.name}")
        for i, p in enumerate(problems):
            if not isinstance(p, Problem):
                raise TypeError(f"problem {i} is a {type(p).__name__}, not a Problem")
        if query_ids is None:
            ids = list(range(n))
        else:
            ids = list(query_ids)
            if len(ids) != n:
                raise ValueError(f"{len(ids)} query ids for {n} problems")
        Q, offsets = self._pack(paths, self.resolution, arm.n_links)
        m = offsets.shape[0] - 1
        lengths = np.ascontiguousarray(arm.lengths, dtype=np.float64)
        count = count_invalid_states if arm.n_links == N_LINKS else count_invalid_states_q
        # The draw stands in for Lightning's start/goal nearest-neighbour lookup, which ties
        # here; its seeding (~50 us a query) is an artefact of this reading: not timed.
        cand_lists = [self.candidates(m, q) for q in ids]

        # warm the compiled kernel (load from numba's cache) so no query pays for it
        warm = obstacle_tables(lengths, np.zeros((0, 2)), np.zeros(0))
        count(Q, offsets, np.zeros(1, dtype=np.int64), lengths, *warm, np.zeros(1, int))

        def query(i: int) -> tuple[int, int]:
            problem = problems[i]
            tables = obstacle_tables(lengths, problem.centres, problem.radii)
            cand = cand_lists[i]
            counts = np.empty(cand.shape[0], dtype=np.int64)
            count(Q, offsets, cand, lengths, *tables, counts)
            return _best(cand, counts, ranked)

        return query

    def _prepare_domain(self, paths, problems, domain, query_ids, ranked=False):
        """:meth:`prepare` for a domain that counts with its ``invalid_state_counter``."""
        if isinstance(paths, np.ndarray) or len(paths) == 0 or any(p is None for p in paths):
            raise ValueError("paths must be a non-empty sequence of waypoint arrays, none None")
        ids = list(range(len(problems))) if query_ids is None else list(query_ids)
        if len(ids) != len(problems):
            raise ValueError(f"{len(ids)} query ids for {len(problems)} problems")
        count = domain.invalid_state_counter(paths, self.resolution)
        cand_lists = [self.candidates(len(paths), q) for q in ids]
        if problems:  # load the compiled checks, untimed
            count(problems[0], cand_lists[0][:1])

        def query(i: int) -> tuple[int, int]:
            cand = cand_lists[i]
            return _best(cand, count(problems[i], cand), ranked)

        return query

    def select_problems(
        self,
        paths: Sequence[np.ndarray],
        problems: Sequence[Problem],
        arm: Arm | PlanarArmDomain,
        query_ids: Sequence[int] | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Select a library path for each problem.

        Parameters
        ----------
        paths : sequence of (m_j, n) arrays
            The library's waypoint paths (rad; index = library index; none may be None),
            n the arm's links.
        problems : sequence of Problem
            The new problems.
        arm : Arm or PlanarArmDomain
            The arm (link lengths; start and goal are those of the paths), or the
            planar-arm domain of it.
        query_ids : sequence of int, optional
            Stable ids keying Lightning's candidate draw, one per problem (default 0..n-1).

        Returns
        -------
        indices : (n,) int64 ndarray
            The selected library index per problem.
        invalid_counts : (n,) int64 ndarray
            The number of invalid states of that path in the problem.
        seconds_per_query : (n,) float ndarray
            Wall time of each query (the step :meth:`prepare` returns; a measurement).

        Raises
        ------
        TypeError
            If ``arm`` is neither an Arm nor a domain, or a problem is not a Problem.
        ValueError
            On an empty or invalid path, a wrong number of ``query_ids``, or a motion
            domain other than the planar arm.
        """
        problems = list(problems)
        query = self.prepare(paths, problems, arm, query_ids)
        n = len(problems)
        indices = np.zeros(n, dtype=np.int64)
        invalid = np.zeros(n, dtype=np.int64)
        seconds = np.zeros(n)
        for i in range(n):
            t0 = time.perf_counter()
            indices[i], invalid[i] = query(i)
            seconds[i] = time.perf_counter() - t0
        return indices, invalid, seconds


class LightningSelector(CollisionCountSelector):
    """Lightning-style retrieval: the best of ``n_candidates`` (default 10) random stored paths.

    See :class:`CollisionCountSelector` for why the candidates are a seeded random draw here.
    """

    name = "lightning"

    def __init__(self, n_candidates: int = 10, random_state: int = 0, resolution: float = 0.05):
        if n_candidates is None:
            raise ValueError(
                "LightningSelector needs an integer n_candidates; use FullScanSelector"
            )
        super().__init__(n_candidates, random_state, resolution)


class FullScanSelector(CollisionCountSelector):
    """Collision-check every stored path in the new problem; take the one with fewest invalid
    states (ties: lowest library index).  No randomness."""

    name = "fullscan"

    def __init__(self, resolution: float = 0.05):
        super().__init__(None, 0, resolution)

    def get_params(self) -> dict:
        """The constructor parameters and their values."""
        return {"resolution": self.resolution}


# --------------------------------------------------------------------------- study data


def select_for_test_problems(
    selector: CollisionCountSelector, data: dict, arm: Arm | PlanarArmDomain
):
    """Run a collision-count selector on every test problem of a motion ``data.npz``.

    Parameters
    ----------
    selector : CollisionCountSelector
        Lightning-style or the full scan.
    data : dict of arrays
        A motion ``data.npz``: the library's packed paths (``primitive_path_points``,
        ``primitive_path_offsets``) and the test problems (``test_centres``, ``test_radii``,
        ``test_counts``).
    arm : Arm or PlanarArmDomain
        The robot the paths are checked for.

    Returns
    -------
    selected : (n,) int array
        The chosen primitive of every test problem.
    invalid : (n,) int array
        Invalid states of the chosen path.
    seconds : (n,) float array
        Wall time of every query (a measurement).
    """
    paths = unpack_paths(data["primitive_path_points"], data["primitive_path_offsets"])
    if isinstance(arm, Arm | PlanarArmDomain):
        problems = unpack_problems(data["test_centres"], data["test_radii"], data["test_counts"])
    else:  # the domain's own packing of the test problems
        packed = {k.removeprefix("test_"): v for k, v in data.items() if k.startswith("test_")}
        problems = arm.unpack_problems(packed)
    idx, invalid, secs = selector.select_problems(
        paths, problems, arm, query_ids=np.arange(len(problems))
    )
    return np.asarray(idx), np.asarray(invalid), np.asarray(secs)


__all__ = [
    "CollisionCountSelector",
    "FullScanSelector",
    "LightningSelector",
    "count_invalid_states",
    "count_invalid_states_q",
    "select_for_test_problems",
]
