"""The motion study's cost steps (paper V.B): failure rates of (problem, primitive) pairs.

The workflow computes the rates in shards (:func:`cost_pairs`, :func:`cost_shard`) and
assembles them, with the library and the problems, into the study's ``data.npz``
(:func:`assemble_data`).  A pair's rate depends only on (seed, split, problem, primitive,
trial), so shard counts never change a number.  :func:`cost_shard` also accepts an
:class:`~primsel.motion.arm.Arm` for its ``domain`` (the planar arm domain of that arm).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from primsel.motion.domain import MotionDomain
from primsel.motion.study import packed_arrays
from primsel.seeding import rng

#: stream names of the adaptation random numbers per cost split
COST_STREAMS = {"train": "adapt-train", "test": "adapt-test"}


def cost_pairs(
    split: str,
    seed: int,
    n_problems: int,
    n_library: int,
    edges_per_problem: int,
    first_test_primitive: int = 0,
):
    """(problem ids, primitive ids) of a split's pairs, problem-major.

    Pair costs depend only on (seed, split, problem, primitive, trial), so a pair has the
    same cost whichever job computes it.

    Parameters
    ----------
    split : {"train", "test"}
        Train: each problem gets ``min(edges_per_problem, n_library)`` distinct primitives
        of the first ``n_library``, drawn from (seed, "motion-edges", problem id), sorted.
        Test: every problem gets primitives ``first_test_primitive .. n_library - 1``.
    seed : int
        The study's seed.
    n_problems, n_library, edges_per_problem : int
        Problems of the split (ids from 0), library size, primitives per train problem.
    first_test_primitive : int
        Test only: the first column (0: all; the library-size scaling computes only the
        columns beyond the main library).

    Returns
    -------
    pair_problem, pair_primitive : numpy.ndarray
        int64 (n_pairs,) each.

    Raises
    ------
    ValueError
        For another ``split``.
    """
    if split == "test":
        cols = np.arange(first_test_primitive, max(n_library, first_test_primitive))
        return np.repeat(np.arange(n_problems), cols.size), np.tile(cols, n_problems)
    if split != "train":
        raise ValueError(f"split must be 'train' or 'test', got {split!r}")
    m = min(edges_per_problem, n_library)
    prim = np.concatenate(
        [
            np.sort(rng(seed, "motion-edges", i).choice(n_library, m, replace=False))
            for i in range(n_problems)
        ]
    )
    return np.repeat(np.arange(n_problems), m), prim


def cost_shard(
    paths: Sequence[np.ndarray],
    problems: Sequence,
    pair_problem: np.ndarray,
    pair_primitive: np.ndarray,
    *,
    split: str,
    seed: int,
    n_trials: int,
    params: Any,
    domain: MotionDomain,
) -> tuple[dict, dict]:
    """Failure rates of a shard of pairs: arrays for the shard file and timing stats.

    Parameters
    ----------
    paths : sequence of numpy.ndarray
        The library's paths (primitive ids index them).
    problems : sequence
        The split's problems (problem ids index them).
    pair_problem, pair_primitive : numpy.ndarray
        The shard's pairs.
    split : {"train", "test"}
        Selects the random-number stream (:data:`COST_STREAMS`).
    seed : int
        The study's seed.
    n_trials : int
        Trials per pair.
    params : object
        ``domain.adapt_params`` of the ``motion.adapt`` section.
    domain : MotionDomain
        The robot.

    Returns
    -------
    arrays : dict
        Per pair: ids, ``rate``, ``colliding``, ``endpoint_collisions``, ``cap_hits``,
        ``successes``, ``uncertified_successes`` (successful trials whose adapted path is not
        certified over the whole motion), ``mean_rounds``, ``mean_checks``.
    timing : dict
        Pair, trial and check counts and wall times.
    """
    rates, st = domain.failure_rates(
        paths,
        problems,
        pair_problem,
        pair_primitive,
        n_trials=n_trials,
        seed=seed,
        stream=COST_STREAMS[split],
        params=params,
    )
    arrays = {
        "pair_problem": np.asarray(pair_problem, dtype=np.int64),
        "pair_primitive": np.asarray(pair_primitive, dtype=np.int64),
        "rate": rates,
        "colliding": st["colliding"],
        "endpoint_collisions": st["endpoint_collisions"],
        "cap_hits": st["cap_hits"],
        "successes": st["successes"],
        "uncertified_successes": st["uncertified_successes"],
        "mean_rounds": st["mean_rounds"],
        "mean_checks": st["mean_checks"],
    }
    timing = {
        k: st[k]
        for k in (
            "n_pairs",
            "n_colliding",
            "trials",
            "checks",
            "seconds",
            "trial_seconds",
            "n_threads",
        )
    }
    timing["seconds_per_check"] = (
        st["trial_seconds"] / max(int(st["checks"]), 1) if st["trials"] else math.nan
    )
    return arrays, timing


def assemble_cost_matrix(shards: Sequence[dict], n_problems: int, n_library: int) -> dict:
    """Concatenate cost shards into (n_problems, n_library) matrices (NaN = no pair).

    Parameters
    ----------
    shards : sequence of dict
        :func:`cost_shard` arrays, every pair inside the matrix shape.
    n_problems, n_library : int
        The matrix shape.

    Returns
    -------
    dict
        ``cost`` (failure rates) and ``mean_checks``, float64, NaN where no shard has the
        pair; ``colliding`` bool, ``colliding | endpoint_collisions`` of the pair.

    Raises
    ------
    ValueError
        If a (problem, primitive) pair is in more than one shard.
    """
    out = {k: np.full((n_problems, n_library), np.nan) for k in ("cost", "mean_checks")}
    colliding = np.zeros((n_problems, n_library), dtype=bool)
    seen = np.zeros((n_problems, n_library), dtype=np.int64)
    for s in shards:
        i, j = s["pair_problem"], s["pair_primitive"]
        out["cost"][i, j] = s["rate"]
        out["mean_checks"][i, j] = s["mean_checks"]
        colliding[i, j] = s["colliding"] | s["endpoint_collisions"]
        np.add.at(seen, (i, j), 1)
    if seen.max(initial=0) > 1:
        raise ValueError("a (problem, primitive) pair appears in more than one cost shard")
    out["colliding"] = colliding
    return out


def assemble_data(
    problems_arrays: dict,
    library: dict,
    train_shards: Sequence[dict],
    test_shards: Sequence[dict],
) -> tuple[dict, dict]:
    """The study's ``data.npz`` arrays and a per-split cost summary.

    Parameters
    ----------
    problems_arrays : dict
        ``problems.npz`` (:func:`primsel.motion.study.sample_pools`).
    library : dict
        The library file; its K primitives are the columns.
    train_shards, test_shards : sequence of dict
        :func:`cost_shard` arrays; pairs with primitives beyond K (a larger library's) are
        left out.

    Returns
    -------
    data : dict
        ``primitives`` (library X), ``primitive_*`` (candidate ids, packed paths and
        problems), ``grid``, and per split ``{split}_X``, ``_cost``, ``_mean_checks``,
        ``_colliding`` (:func:`assemble_cost_matrix`) and its packed problems.
    summary : dict
        Per split: problem and pair counts, colliding fraction, mean rate, fractions of
        rates 0, 1 and in between, problems whose best rate is 0 or 1 or that have no pair.

    Raises
    ------
    ValueError
        If a test (problem, primitive) pair is missing, or a pair is in two shards.
    """
    k = int(np.asarray(library["X"]).shape[0])
    out = {
        "primitives": library["X"],
        "primitive_candidate_ids": library["candidate_ids"],
        # ragged paths, packed: path j is primitive_path_points[offsets[j]:offsets[j + 1]]
        "primitive_path_points": library["path_points"],
        "primitive_path_offsets": library["path_offsets"],
        "grid": problems_arrays["grid"],
    }
    # the packed problems, without the sampler's bookkeeping (n_rejected)
    problem_keys = [k for k in packed_arrays(library, "problem_") if k != "n_rejected"]
    for key in problem_keys:
        out[f"primitive_{key}"] = library[f"problem_{key}"]
    summary = {}
    for split, shards in (("train", train_shards), ("test", test_shards)):
        n = problems_arrays[f"{split}_X"].shape[0]
        inside = [_pairs_below(s, k) for s in shards]
        m = assemble_cost_matrix(inside, n, k)
        out[f"{split}_X"] = problems_arrays[f"{split}_X"]
        out[f"{split}_cost"] = m["cost"]
        out[f"{split}_mean_checks"] = m["mean_checks"]
        out[f"{split}_colliding"] = m["colliding"]
        for key in problem_keys:
            out[f"{split}_{key}"] = problems_arrays[f"{split}_{key}"]
        known = ~np.isnan(m["cost"])
        if split == "test" and not known.all():
            raise ValueError(
                f"test costs must be complete: {int((~known).sum())} of {known.size} "
                "(problem, primitive) pairs are missing from the test shards"
            )
        costs = m["cost"][known]
        colliding = costs[m["colliding"][known]]
        trials = {
            key: int(sum(np.asarray(s[key]).sum() for s in inside if key in s))
            for key in ("successes", "uncertified_successes")
        }
        best = np.nanmin(np.where(known, m["cost"], np.inf), axis=1)
        summary[split] = {
            "n_problems": int(n),
            "n_pairs": int(known.sum()),
            "colliding_fraction": float(m["colliding"][known].mean()),
            "mean_rate": float(costs.mean()),
            "fraction_rate_0": float(np.mean(costs == 0)),
            "fraction_rate_1": float(np.mean(costs == 1)),
            "fraction_graded": float(np.mean((costs > 0) & (costs < 1))),
            "fraction_graded_of_colliding": float(np.mean((colliding > 0) & (colliding < 1)))
            if colliding.size
            else math.nan,
            "successful_trials": trials["successes"],
            "successful_trials_uncertified": trials["uncertified_successes"],
            "problems_with_a_free_primitive": int(np.sum(best == 0)),
            "problems_no_primitive_adapts": int(np.sum(best == 1)),
            "problems_without_edges": int(np.sum(~known.any(axis=1))),
        }
    return out, summary


def first_problems(problems_arrays: dict, n_train: int, n_test: int) -> dict:
    """A ``problems.npz`` cut to its first ``n_train`` / ``n_test`` problems.

    Parameters
    ----------
    problems_arrays : dict of arrays
        ``grid`` and, per split, the packed problems ``{split}_<key>`` and features
        ``{split}_X`` (first axis the problem).
    n_train, n_test : int
        Number of leading problems kept per split.

    Returns
    -------
    dict of arrays
        ``grid`` and every ``train_*`` / ``test_*`` array, cut (the library candidates'
        arrays are dropped: :func:`assemble_data` does not read them).

    Raises
    ------
    ValueError
        If a count is outside [1, the split's size].
    """
    out = {"grid": problems_arrays["grid"]}
    for split, n in (("train", n_train), ("test", n_test)):
        have = problems_arrays[f"{split}_X"].shape[0]
        if not 1 <= n <= have:
            raise ValueError(f"n_{split} must lie in [1, {have}], got {n}")
        for key, arr in problems_arrays.items():
            if key.startswith(f"{split}_"):
                out[key] = arr[:n]
    return out


def assemble_first(
    problems_arrays: dict,
    library: dict,
    train_shards: Sequence[dict],
    test_shards: Sequence[dict],
    *,
    n_train: int,
    n_test: int,
) -> tuple[dict, dict]:
    """:func:`assemble_data` of the first ``n_train`` / ``n_test`` problems.

    Pair costs are keyed by problem, so shards computed for more problems hold the costs
    of the first ones exactly: the pairs beyond are left out.

    Parameters
    ----------
    problems_arrays, library, train_shards, test_shards
        As in :func:`assemble_data`.
    n_train, n_test : int
        Leading problems kept per split (see :func:`first_problems`).

    Returns
    -------
    data, summary : dict
        As :func:`assemble_data`, over the kept problems.
    """
    return assemble_data(
        first_problems(problems_arrays, n_train, n_test),
        library,
        [_pairs_of_first(s, n_train) for s in train_shards],
        [_pairs_of_first(s, n_test) for s in test_shards],
    )


def _pairs_of_first(shard: dict, n_problems: int) -> dict:
    """The pairs of a cost shard whose problem index is below ``n_problems``."""
    keep = np.asarray(shard["pair_problem"]) < n_problems
    return {key: np.asarray(v)[keep] for key, v in shard.items()}


def _pairs_below(shard: dict, k: int) -> dict:
    """The pairs of a cost shard whose primitive index is below ``k``."""
    keep = np.asarray(shard["pair_primitive"]) < k
    if keep.all():
        return shard
    return {key: np.asarray(v)[keep] for key, v in shard.items()}


def cost_timing_summary(timings: Sequence[dict]) -> dict:
    """Totals of the cost shards' timing records (wall times: not reproducible).

    Parameters
    ----------
    timings : sequence of dict
        The ``timing`` dicts of :func:`cost_shard`.

    Returns
    -------
    dict
        Summed seconds, trials, checks and trial seconds; seconds per check and trials per
        second (NaN when there were none).
    """
    trials = int(sum(t["trials"] for t in timings))
    checks = int(sum(t["checks"] for t in timings))
    trial_seconds = float(sum(t["trial_seconds"] for t in timings))
    return {
        "cost_seconds_total": float(sum(t["seconds"] for t in timings)),
        "trials": trials,
        "checks": checks,
        "trial_seconds": trial_seconds,
        "seconds_per_check": trial_seconds / checks if checks else math.nan,
        "trials_per_second": trials / trial_seconds if trial_seconds else math.nan,
    }
