"""Off-the-shelf baselines a user would pick instead of the paper's learners (issue 4, part 1).

None of these is in the paper; results built from them must be marked as such.  They live
outside :data:`primsel.learners.LEARNERS` (that registry and the config schema list the
paper's eight learners) in their own registry, :data:`BASELINES`.

* :class:`NCASelector` (``nca_global``): scikit-learn's Neighborhood Components Analysis,
  trained on (training features, optimal primitive) with each primitive as a class.  It is
  the metric learner a user gets with ``pip install scikit-learn``; the LMNN packages a user
  would reach for do not run on the current stack (see ``docs/baselines.md``).  Selection is
  the nearest primitive in the NCA space, i.e. a global metric M = A^T A, so it shares the
  k-d tree, save/load and evaluation code of every other global selector.

* :class:`LightningSelector` (``lightning``) and :class:`FullScanSelector` (``fullscan``):
  retrieval by collision counting, as in OMPL's experience-based planner Lightning.  They
  need the motion geometry (stored paths, obstacles), not problem features, so they are not
  :class:`~primsel.learners.base.PrimitiveSelector` objects: they answer
  :meth:`CollisionCountSelector.select_problems` with the library's paths and the new
  problems.
"""

from __future__ import annotations

import logging
import math
import time
import warnings
from collections.abc import Sequence

import numba
import numpy as np

from primsel.learners.base import GlobalMetricSelector, PrimitiveSelector
from primsel.motion.arm import Arm, check_path_array, config_collides, densify, obstacle_tables
from primsel.motion.problems import Problem
from primsel.seeding import rng

log = logging.getLogger(__name__)


# --------------------------------------------------------------------------- NCA


def _check_positive_int(value, name: str, allow_none: bool = False) -> int | None:
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        kind = "a positive integer or None" if allow_none else "a positive integer"
        raise ValueError(f"{name} must be {kind}, got {value!r}")
    return int(value)


class NCASelector(GlobalMetricSelector):
    """Nearest primitive under the metric of scikit-learn's NeighborhoodComponentsAnalysis.

    Training set: every training point with at least one edge, labelled with its optimal
    primitive among its edges (lowest index on ties, as
    :func:`primsel.evaluation.optimal_primitives`); each primitive is one class.  NCA learns
    a linear map A (``components_``, shape (n_components, d)) that makes the leave-one-out
    soft nearest-neighbour classifier of these labels accurate; the selector's metric is
    M = A^T A, so selection is the nearest primitive in the NCA space (a k-d tree query,
    like every global metric of the project).  The primitives themselves are not training
    samples (a user has only the training edges), and NCA sees only the label, not the
    cost: how much worse a non-optimal primitive is does not enter, unlike in the paper's
    learners.

    Degenerate cases are handled and counted in ``fit_report_`` (never an exception):

    * ``n_unlabelled_points``: points with no edge have no label and are dropped (the split
      summary's ``n_points_without_edges`` counts them too);
    * ``n_primitives_never_optimal``: primitives that are no point's optimum form no class
      (they stay in the library and can still be selected);
    * ``n_singleton_classes``: classes with one member: NCA accepts them (such a point just
      has no same-class neighbour to pull towards), they are counted because they carry
      little information;
    * ``n_identity_fallback``: fewer than 2 labelled points or fewer than 2 classes leave
      nothing to separate: the metric is the identity (the Euclidean selector).

    Hyper-parameters are those of scikit-learn's class: ``n_components`` (None = d),
    ``init`` ("auto", "pca", "lda", "identity", "random"), ``max_iter`` (L-BFGS-B
    iterations; 50 as scikit-learn), ``tol`` and ``random_state`` (used by ``init="random"``
    only; recorded for reproducibility).
    """

    name = "nca_global"

    def __init__(
        self,
        n_components: int | None = None,
        init: str = "auto",
        max_iter: int = 50,
        tol: float = 1e-5,
        random_state: int = 0,
    ):
        self.n_components = n_components
        self.init = init
        self.max_iter = max_iter
        self.tol = tol
        self.random_state = random_state

    def _check_params(self, d: int) -> None:
        n_components = _check_positive_int(self.n_components, "n_components", allow_none=True)
        if n_components is not None and n_components > d:
            raise ValueError(f"n_components = {n_components} exceeds the feature dimension {d}")
        _check_positive_int(self.max_iter, "max_iter")
        if not (isinstance(self.tol, (int, float)) and math.isfinite(self.tol) and self.tol >= 0):
            raise ValueError(f"tol must be a non-negative number, got {self.tol!r}")
        allowed = ("auto", "pca", "lda", "identity", "random")
        if self.init not in allowed:
            raise ValueError(f"init must be one of {allowed}, got {self.init!r}")
        if isinstance(self.random_state, bool) or not isinstance(
            self.random_state, (int, np.integer)
        ):
            raise ValueError(f"random_state must be an integer, got {self.random_state!r}")

    def _fit(self, P, X, cost, split) -> None:
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.neighbors import NeighborhoodComponentsAnalysis

        k, d = P.shape
        self._check_params(d)
        has_edge = ~np.all(np.isnan(cost), axis=1)
        self._warn(
            "n_unlabelled_points",
            int((~has_edge).sum()),
            f"{int((~has_edge).sum())} training points have no edge: dropped (no label)",
        )
        Xl = X[has_edge]
        y = np.argmin(np.where(np.isnan(cost[has_edge]), np.inf, cost[has_edge]), axis=1)
        counts = np.bincount(y, minlength=k)
        n_never = int((counts == 0).sum())
        n_single = int((counts == 1).sum())
        n_classes = int((counts > 0).sum())
        self._warn(
            "n_primitives_never_optimal",
            n_never,
            f"{n_never} of {k} primitives are no training point's optimum: no class for them",
        )
        self._warn(
            "n_singleton_classes",
            n_single,
            f"{n_single} classes have a single member",
        )
        self.fit_report_.update(
            {"n_classes": n_classes, "n_labelled_points": int(Xl.shape[0]), "n_iter": 0}
        )
        if Xl.shape[0] < 2 or n_classes < 2:
            self._warn(
                "n_identity_fallback",
                1,
                f"{Xl.shape[0]} labelled points in {n_classes} classes: nothing for NCA to "
                "separate, using the identity metric",
            )
            self.fit_report_["converged"] = True
            self._set_metric(np.eye(d))
            return

        nca = NeighborhoodComponentsAnalysis(
            n_components=self.n_components,
            init=self.init,
            max_iter=int(self.max_iter),
            tol=float(self.tol),
            random_state=int(self.random_state),
        )
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ConvergenceWarning)
            nca.fit(Xl, y)
        converged = not any(issubclass(w.category, ConvergenceWarning) for w in caught)
        self.fit_report_.update({"n_iter": int(nca.n_iter_), "converged": converged})
        if not converged:
            log.info("%s: NCA stopped at max_iter = %d", self.name, self.max_iter)
        A = np.asarray(nca.components_, dtype=float)
        M = A.T @ A
        if not np.any(M):
            self._warn("n_zero_metric", 1, "NCA's map is zero: using the identity")
            M = np.eye(d)
        self._set_metric(M)


# --------------------------------------------------------------------------- collision counting


@numba.njit(cache=True)
def _count_invalid(Q, offsets, candidates, lengths, cx, cy, r2, link_obs, link_cnt, out):
    """out[c] = number of colliding configurations of densified path candidates[c]."""
    for c in range(candidates.shape[0]):
        j = candidates[c]
        n = 0
        for i in range(offsets[j], offsets[j + 1]):
            if config_collides(
                Q[i, 0], Q[i, 1], Q[i, 2], Q[i, 3], lengths, cx, cy, r2, link_obs, link_cnt
            ):
                n += 1
        out[c] = n


class CollisionCountSelector:
    """Retrieve the stored path with the fewest invalid states in the new problem.

    OMPL's Lightning (experience-based planning) takes the ``n_candidates`` stored paths
    whose start and goal are nearest to the query's, collision-checks each in the new
    problem and repairs the one with the fewest invalid states.  Here every path is
    densified at the study's joint resolution ``resolution`` (e, the discretisation of
    :func:`primsel.motion.arm.densify`, the same states the adaptation checks) and its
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
        self.n_candidates = _check_positive_int(n_candidates, "n_candidates", allow_none=True)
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
        """Library indices (increasing) checked for query ``query_id`` in a library of n_paths."""
        n_paths = _check_positive_int(n_paths, "n_paths")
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
    def _pack(paths: Sequence[np.ndarray], resolution: float):
        if isinstance(paths, np.ndarray) or len(paths) == 0:
            raise ValueError("paths must be a non-empty sequence of (m, 4) waypoint arrays")
        dense = []
        for j, p in enumerate(paths):
            if p is None:
                raise ValueError(f"path {j} is None (an unsolved library problem): drop it first")
            dense.append(densify(check_path_array(p, name=f"path {j}"), resolution))
        offsets = np.zeros(len(dense) + 1, dtype=np.int64)
        offsets[1:] = np.cumsum([q.shape[0] for q in dense])
        return np.ascontiguousarray(np.concatenate(dense)), offsets

    def select_problems(
        self,
        paths: Sequence[np.ndarray],
        problems: Sequence[Problem],
        arm: Arm,
        query_ids: Sequence[int] | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Select a library path for each problem.

        ``paths``: the library's (m_j, 4) waypoint arrays; ``problems``: the new problems;
        ``arm``: the arm (link lengths; start and goal are those of the paths);
        ``query_ids``: stable ids keying Lightning's candidate draw (default 0..n-1).

        Returns ``(indices (n,), invalid_counts (n,), seconds_per_query (n,))``: the
        selected library index, the number of invalid states of that path in the problem,
        and the wall time of each query.
        """
        if not isinstance(arm, Arm):
            raise TypeError(f"arm must be a primsel.motion.arm.Arm, got {type(arm).__name__}")
        problems = list(problems)
        for i, p in enumerate(problems):
            if not isinstance(p, Problem):
                raise TypeError(f"problem {i} is a {type(p).__name__}, not a Problem")
        n = len(problems)
        if query_ids is None:
            ids = list(range(n))
        else:
            ids = list(query_ids)
            if len(ids) != n:
                raise ValueError(f"{len(ids)} query ids for {n} problems")
        Q, offsets = self._pack(paths, self.resolution)
        m = offsets.shape[0] - 1
        lengths = np.ascontiguousarray(arm.lengths, dtype=np.float64)
        # The draw stands in for Lightning's start/goal nearest-neighbour lookup, which ties
        # here; its seeding (~50 us a query) is an artefact of this reading: not timed.
        cand_lists = [self.candidates(m, q) for q in ids]

        # warm the compiled kernel (load from numba's cache) so no query pays for it
        warm = obstacle_tables(lengths, np.zeros((0, 2)), np.zeros(0))
        _count_invalid(Q, offsets, np.zeros(1, dtype=np.int64), lengths, *warm, np.zeros(1, int))

        indices = np.zeros(n, dtype=np.int64)
        invalid = np.zeros(n, dtype=np.int64)
        seconds = np.zeros(n)
        for i, problem in enumerate(problems):
            t0 = time.perf_counter()
            tables = obstacle_tables(lengths, problem.centres, problem.radii)
            cand = cand_lists[i]
            counts = np.empty(cand.shape[0], dtype=np.int64)
            _count_invalid(Q, offsets, cand, lengths, *tables, counts)
            best = int(np.argmin(counts))  # first minimum; candidates are increasing
            seconds[i] = time.perf_counter() - t0
            indices[i] = cand[best]
            invalid[i] = counts[best]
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
        return {"resolution": self.resolution}


# --------------------------------------------------------------------------- registry

#: The baselines by name (not in the paper; see the module docstring).  Only
#: :class:`NCASelector` is a feature-space selector (saved and loaded like any learner).
BASELINES: dict[str, type] = {
    NCASelector.name: NCASelector,
    LightningSelector.name: LightningSelector,
    FullScanSelector.name: FullScanSelector,
}

#: The baselines that are :class:`~primsel.learners.base.PrimitiveSelector` subclasses.
FEATURE_BASELINES: dict[str, type[PrimitiveSelector]] = {
    k: v for k, v in BASELINES.items() if issubclass(v, PrimitiveSelector)
}


def make_baseline(name: str, **params):
    """Construct a baseline by its name (``nca_global``, ``lightning``, ``fullscan``)."""
    try:
        cls = BASELINES[name]
    except KeyError:
        raise ValueError(f"unknown baseline {name!r}; allowed: {sorted(BASELINES)}") from None
    return cls(**params)


__all__ = [
    "BASELINES",
    "FEATURE_BASELINES",
    "CollisionCountSelector",
    "FullScanSelector",
    "LightningSelector",
    "NCASelector",
    "make_baseline",
]
