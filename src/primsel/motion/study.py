"""The motion study's pipeline steps as plain functions (the workflow scripts call these).

This module samples the problem pools, plans the library and cuts it to size; the costs of
(problem, primitive) pairs and the study's data file are made in :mod:`primsel.motion.costs`.

Pools: ``library`` candidates (planned; the first ``n_library`` solved ones with distinct
paths, in id order, form the library), ``train`` and ``test`` problems.  Every draw is
keyed by (seed, pool, id) and every plan by (seed, "plan", candidate id), so shard and core
counts never change a number.

The robot is a :class:`~primsel.motion.domain.MotionDomain` (``motion.domain``, made by
:func:`~primsel.motion.domain.make_domain`); these functions use nothing else of it.
Functions taking a ``domain`` also accept an :class:`~primsel.motion.arm.Arm` (the planar
arm domain of that arm), for callers written against the arm.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence

import numpy as np

from primsel.motion.domain import MotionDomain
from primsel.motion.planning import plan
from primsel.seeding import derive_seed

log = logging.getLogger(__name__)

POOLS = ("library", "train", "test")
#: packed arrays of a library file that are not per primitive (the ragged paths)
PATH_KEYS = ("path_points", "path_offsets")


def packed_arrays(arrays: dict, prefix: str) -> dict:
    """The arrays of ``arrays`` named ``{prefix}{key}``, by ``key``.

    Parameters
    ----------
    arrays : dict
        A file's arrays (``problems.npz``, a library file).
    prefix : str
        The name prefix, e.g. ``"train_"`` or ``"problem_"``.

    Returns
    -------
    dict
        ``key -> array`` for every name ``{prefix}{key}``.
    """
    return {k[len(prefix) :]: v for k, v in arrays.items() if k.startswith(prefix)}


# --------------------------------------------------------------------------- problems


def sample_pools(domain: MotionDomain, seed: int, sizes: dict[str, int]) -> tuple[dict, dict]:
    """Problems and features of every pool, as arrays for ``problems.npz``, and a summary.

    Parameters
    ----------
    domain : MotionDomain
        With problem settings (it samples and computes features).
    seed : int
        The study's seed.
    sizes : dict
        Pool name (the sampling stream) -> number of problems.

    Returns
    -------
    arrays : dict
        ``grid``, then per pool ``{pool}_{key}`` for the keys of ``domain.pack_problems``
        and ``{pool}_X`` (features).
    summary : dict
        Per pool ``n_problems`` and ``domain.problem_summary``.
    """
    out: dict[str, np.ndarray] = {"grid": domain.feature_grid()}
    summary = {}
    for pool, n in sizes.items():
        problems = domain.sample_many(seed, pool, range(n))
        for key, arr in domain.pack_problems(problems).items():
            out[f"{pool}_{key}"] = arr
        out[f"{pool}_X"] = domain.features(problems)
        summary[pool] = {"n_problems": int(n), **domain.problem_summary(problems)}
        log.info("pool %s: %s", pool, summary[pool])
    return out, summary


def pool_problems(arrays: dict, pool: str, domain: MotionDomain) -> list:
    """The problems of pool ``pool`` of a ``problems.npz`` file.

    Parameters
    ----------
    arrays : dict
        The file's arrays.
    pool : str
        "library" (candidates), "train" or "test".
    domain : MotionDomain
        The domain that packed them.

    Returns
    -------
    list
        ``domain.unpack_problems`` of the pool's arrays.
    """
    packed = packed_arrays(arrays, f"{pool}_")
    packed.pop("X", None)
    return domain.unpack_problems(packed)


def shard_ranges(n: int, n_shards: int) -> list[range]:
    """Contiguous, balanced index ranges (a fixed function of n and the shard count).

    Parameters
    ----------
    n, n_shards : int
        Number of indices; number of shards (>= 1).

    Returns
    -------
    list of range
        ``n_shards`` consecutive ranges covering ``range(n)``, sizes differing by <= 1.
    """
    bounds = np.linspace(0, n, n_shards + 1).round().astype(int)
    return [range(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


# --------------------------------------------------------------------------- planning

STATUS_CODES = {"solved": 0, "unsolved": 1, "invalid start or goal": 2, "failed verification": 3}

#: Two stored paths are the same primitive when they have the same number of waypoints and
#: no coordinate of any waypoint differs by more than this (rad for the arm). PRM* with
#: simplification returns exactly the start-goal segment whenever that motion is free, so
#: many candidates share one path bit for bit: the tolerance only absorbs rounding.
PATH_TOLERANCE = 1e-9


def plan_shard(
    problems: Sequence,
    ids: Sequence[int],
    domain: MotionDomain,
    seed: int,
    planning_cfg: dict,
    resolution: float,
) -> tuple[dict[str, np.ndarray], dict]:
    """Plan candidate problems ``ids``: arrays for a planning shard file, and its timings.

    Parameters
    ----------
    problems : sequence
        All candidate problems (``ids`` index them).
    ids : sequence of int
        The shard's candidates.
    domain : MotionDomain
        The robot (:func:`primsel.motion.planning.plan` plans in it).
    seed : int
        The study's seed; candidate i is planned with ``derive_seed(seed, "plan", i)``.
    planning_cfg : dict
        ``termination``, ``time_limit_s``, ``n_vertices``, ``simplify`` and optionally
        ``planner`` (default ``"prmstar"``; ``"rrtconnect"`` with ``termination`` time
        or checks) and ``n_checks`` (the cap of checks).
    resolution : float
        Resolution e of the motion checks and the verification.

    Returns
    -------
    arrays : dict
        ``ids``, ``solved``, ``cost``, ``vertices``, ``repaired``, ``status`` and the packed
        paths (identical between runs with ``termination: vertices``).
    timing : dict
        Wall times, kept apart for that reason.
    """
    results = []
    t0 = time.perf_counter()
    for n_done, i in enumerate(ids, start=1):
        res = plan(
            problems[i],
            domain,
            seed=derive_seed(seed, "plan", int(i)),
            termination=planning_cfg["termination"],
            time_limit_s=planning_cfg["time_limit_s"],
            n_vertices=planning_cfg["n_vertices"],
            resolution=resolution,
            simplify=planning_cfg["simplify"],
            planner=planning_cfg.get("planner", "prmstar"),
            n_checks=planning_cfg.get("n_checks", 100_000),
        )
        results.append(res)
        log.info(
            "planned %d/%d (candidate %d): %s, %d vertices, cost %.3f, %.2f s",
            n_done,
            len(ids),
            i,
            res.status,
            res.vertices,
            res.cost,
            res.seconds,
        )
    solved = np.array([r.solved and r.path is not None for r in results], dtype=bool)
    log.info("shard: %d/%d solved in %.1f s", int(solved.sum()), len(ids), time.perf_counter() - t0)
    timing = {"ids": [int(i) for i in ids], "seconds": [float(r.seconds) for r in results]}
    return {
        "ids": np.asarray(list(ids), dtype=np.int64),
        "solved": solved,
        "cost": np.array([r.cost for r in results], dtype=float),
        "vertices": np.array([r.vertices for r in results], dtype=np.int64),
        "repaired": np.array([r.repaired for r in results], dtype=bool),
        "status": np.array([STATUS_CODES.get(r.status, 1) for r in results], dtype=np.int64),
        **domain.pack_paths([r.path if s else None for r, s in zip(results, solved, strict=True)]),
    }, timing


def same_path(a: np.ndarray, b: np.ndarray, tol: float = PATH_TOLERANCE) -> bool:
    """True when two waypoint paths are the same primitive (:data:`PATH_TOLERANCE`).

    Parameters
    ----------
    a, b : numpy.ndarray
        Waypoint paths (m, dim).
    tol : float
        Largest absolute difference of a coordinate of two matching waypoints.

    Returns
    -------
    bool
        Same shape and every coordinate within ``tol``.
    """
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and bool(np.max(np.abs(a - b), initial=0.0) <= tol)


def first_distinct(
    paths: Sequence[np.ndarray | None],
    solved: np.ndarray,
    n: int,
    distinct: bool = True,
    tol: float = PATH_TOLERANCE,
) -> tuple[np.ndarray, np.ndarray]:
    """The first ``n`` solved candidates in id order, skipping repeated paths.

    Parameters
    ----------
    paths : sequence of numpy.ndarray or None
        Candidate i's stored path (None when unsolved).
    solved : numpy.ndarray
        Bool (n_candidates,).
    n : int
        Candidates to choose.
    distinct : bool
        Skip a solved candidate whose path equals (:func:`same_path`) one chosen before it;
        False keeps it (the paper's first solved candidates).
    tol : float
        Tolerance of :func:`same_path`.

    Returns
    -------
    chosen : numpy.ndarray
        Ids of the chosen candidates, increasing (fewer than ``n`` when too few qualify).
    duplicate : numpy.ndarray
        Bool (n_candidates,): solved candidates, up to the last one chosen, whose path
        repeats an earlier chosen path (skipped when ``distinct``, else chosen too).
    """
    chosen: list[int] = []
    duplicate = np.zeros(len(paths), dtype=bool)
    by_length: dict[int, list[np.ndarray]] = {}  # chosen paths by number of waypoints
    for i in np.flatnonzero(solved):
        if len(chosen) == n:
            break
        path = np.asarray(paths[i])
        same_length = by_length.setdefault(path.shape[0], [])
        duplicate[i] = any(same_path(path, q, tol) for q in same_length)
        if duplicate[i] and distinct:
            continue
        if not duplicate[i]:
            same_length.append(path)
        chosen.append(int(i))
    return np.asarray(chosen, dtype=np.int64), duplicate


def build_library(
    shards: Sequence[dict],
    problems_arrays: dict,
    n_library: int,
    domain: MotionDomain,
    resolution: float,
    timings: Sequence[dict] = (),
    distinct_paths: bool = True,
) -> tuple[dict, dict, dict]:
    """The first ``n_library`` solved candidates with distinct paths (in id order).

    A solved candidate whose path equals one already chosen (:func:`same_path`, within
    :data:`PATH_TOLERANCE`) is skipped and counted, unless ``distinct_paths`` is False.

    Parameters
    ----------
    shards : sequence of dict
        The planning shard files (together: every candidate id once).
    problems_arrays : dict
        ``problems.npz``.
    n_library : int
        Primitives to keep.
    domain : MotionDomain
        Unpacks the candidates and verifies every kept path at ``resolution``.
    resolution : float
        Resolution e of the verification.
    timings : sequence of dict
        The shards' timing records.
    distinct_paths : bool
        Skip repeated paths (``motion.pools.distinct_paths``); False: the paper's first
        solved candidates, repeats kept.

    Returns
    -------
    library : dict
        ``candidate_ids``, ``X``, ``problem_{key}`` (packed problems), packed paths.
    summary : dict
        Counts of the planning outcomes; ``n_unsolved_discarded`` and ``n_duplicates``
        count the unsolved and the repeated candidates up to the last one chosen.
    timing : dict
        Mean planning wall times (apart: they differ between runs).

    Raises
    ------
    ValueError
        If the shards do not cover the candidates exactly once, or fewer than
        ``n_library`` candidates qualify.
    """
    ids = np.concatenate([s["ids"] for s in shards])
    order = np.argsort(ids, kind="stable")
    ids = ids[order]
    if not np.array_equal(ids, np.arange(ids.size)):
        raise ValueError("planning shards do not cover the candidate ids exactly once")
    solved = np.concatenate([s["solved"] for s in shards])[order]
    paths = [p for s in shards for p in domain.unpack_paths(s["path_points"], s["path_offsets"])]
    paths = [paths[k] for k in order]
    cols = {
        k: np.concatenate([s[k] for s in shards])[order]
        for k in ("cost", "vertices", "repaired", "status")
    }
    chosen, duplicate = first_distinct(paths, solved, n_library, distinct_paths)
    if chosen.size < n_library:
        dup = f", {int(duplicate.sum())} skipped as repeated paths" if distinct_paths else ""
        raise ValueError(
            f"only {chosen.size} of {ids.size} candidate problems qualify ({int(solved.sum())} "
            f"solved{dup}), but {n_library} are needed: raise "
            "motion.pools.library_candidates (or the planning effort)"
        )
    candidates = pool_problems(problems_arrays, "library", domain)
    lib_problems = [candidates[i] for i in chosen]
    lib_paths = [paths[i] for i in chosen]
    for i, path in zip(chosen, lib_paths, strict=True):
        if not domain.path_is_valid(path, candidates[i], resolution):
            raise AssertionError(f"stored path of candidate {i} is not collision-free at e")
    library = {
        "candidate_ids": chosen.astype(np.int64),
        "X": problems_arrays["library_X"][chosen],
        **{f"problem_{k}": v for k, v in domain.pack_problems(lib_problems).items()},
        **domain.pack_paths(lib_paths),
    }
    status_names = {v: k for k, v in STATUS_CODES.items()}
    considered = slice(0, int(chosen[-1]) + 1)  # the candidates up to the last one needed
    summary = {
        "n_candidates_planned": int(ids.size),
        "n_candidates_considered": int(chosen[-1]) + 1,
        "n_solved": int(solved.sum()),
        "n_unsolved_discarded": int((~solved[considered]).sum()),
        "distinct_paths": bool(distinct_paths),
        "n_duplicates": int(duplicate[considered].sum()),
        "status_counts": {
            status_names[c]: int((cols["status"] == c).sum()) for c in np.unique(cols["status"])
        },
        "n_repaired": int(cols["repaired"].sum()),
        "vertices_mean": float(cols["vertices"].mean()),
        "path_cost_mean": float(np.nanmean(cols["cost"][solved])),
        "library_size": int(n_library),
    }
    seconds = np.full(ids.size, np.nan)
    for t in timings:
        seconds[np.asarray(t["ids"], dtype=np.int64)] = t["seconds"]
    timing = {
        "planning_seconds_mean": float(np.nanmean(seconds)) if timings else float("nan"),
        "planning_seconds_solved_mean": float(np.nanmean(seconds[solved]))
        if timings
        else float("nan"),
    }
    return library, summary, timing


def library_prefix(library: dict, n: int) -> dict:
    """The first ``n`` primitives of a library file (the pool's prefix is a smaller library).

    Parameters
    ----------
    library : dict
        A library file's arrays: per-primitive arrays (first axis K) and the packed paths.
    n : int
        1 <= n <= K.

    Returns
    -------
    dict
        Every per-primitive array cut to its first ``n`` rows (padded problem arrays keep
        their width), then ``path_offsets`` and ``path_points`` re-cut at ``n``.
    """
    k = int(np.asarray(library["X"]).shape[0])
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= k:
        raise ValueError(f"a prefix of a {k}-primitive library needs 1 <= n <= {k}, got {n!r}")
    out = {key: np.asarray(v)[:n].copy() for key, v in library.items() if key not in PATH_KEYS}
    offsets = np.asarray(library["path_offsets"])[: n + 1].copy()
    out["path_offsets"] = offsets
    out["path_points"] = np.asarray(library["path_points"])[: offsets[-1]].copy()
    return out


def library_problems(library: dict, domain: MotionDomain) -> list:
    """The problems of a library file's primitives.

    Parameters
    ----------
    library : dict
        The file's arrays (``problem_{key}``).
    domain : MotionDomain
        The domain that packed them.

    Returns
    -------
    list
        ``domain.unpack_problems`` of the ``problem_`` arrays.
    """
    return domain.unpack_problems(packed_arrays(library, "problem_"))
