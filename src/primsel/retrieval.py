"""Top-k retrieval with fallback, library subsets and selection timing (issue 4, parts 2-3).

Not in the paper.  The paper tries one primitive and plans from scratch when its adaptation
fails; here a learner's ranking is used further: try the k nearest primitives under its
metric in order, adapting each once, and plan only when all k fail.

Reading of the failure rates (why the product is exact, not an approximation)
------------------------------------------------------------------------------
``cost[i, j]`` is the failure rate of one adaptation trial of primitive j on problem i,
estimated over 100 trials.  The random numbers of a trial are keyed by (seed, stream,
problem, primitive, trial) (:mod:`primsel.motion.rng`), so trials of *different* primitives
on the same problem use independent random numbers: conditionally on the problem, the
events "primitive j fails" are independent and

    P(first k tried all fail | problem i) = prod_{m < k} cost[i, ranking[i, m]].

The problem-to-problem correlation of the primitives (a hard problem makes every primitive
fail) is kept, because the product is taken per problem before averaging.  The only
approximation is that the 100-trial estimate stands for the true rate; in particular an
estimated rate of 0 means "never fails", which is what makes top-K with a zero-rate
primitive fail-free.

Expected online time: attempt m+1 (m = 0..k-1) runs exactly when the first m failed, and
its duration depends only on its own random numbers, so it is independent of that event:

    E[T_k | i] = sum_{m < k} P(first m fail | i) t_adapt[i, ranking[i, m]]
                 + P(first k fail | i) t_plan[i]

with ``t_adapt`` the *mean* time of one attempt over all trials (successful and failed,
e.g. ``test_mean_checks x seconds_per_check``) and P(first 0 fail) = 1.  Selection time is
not in the formula (add it separately; it is microseconds against milliseconds).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

#: Keys of a motion ``data.npz`` whose *columns* are the primitives (split arrays (n, K)).
COLUMN_SUFFIXES = ("_cost", "_mean_checks", "_colliding")


# --------------------------------------------------------------------------- top-k


def _check_ranking(ranking, n: int, n_primitives: int, k_max: int) -> np.ndarray:
    ranking = np.asarray(ranking)
    if ranking.ndim != 2 or ranking.shape[0] != n:
        raise ValueError(f"ranking must have shape ({n}, >= k_max), got {ranking.shape}")
    if not np.issubdtype(ranking.dtype, np.integer):
        raise ValueError(f"ranking must hold integer primitive indices, got dtype {ranking.dtype}")
    if isinstance(k_max, bool) or not isinstance(k_max, (int, np.integer)) or k_max < 1:
        raise ValueError(f"k_max must be a positive integer, got {k_max!r}")
    if k_max > ranking.shape[1]:
        raise ValueError(f"k_max={k_max} but the ranking has only {ranking.shape[1]} columns")
    r = ranking[:, :k_max].astype(np.int64)
    if r.size and (r.min() < 0 or r.max() >= n_primitives):
        raise ValueError(f"ranking indices must lie in [0, {n_primitives})")
    s = np.sort(r, axis=1)
    if np.any(s[:, 1:] == s[:, :-1]):
        raise ValueError("a ranking row repeats a primitive; top-k tries distinct primitives")
    return r


def _check_rates(cost) -> np.ndarray:
    cost = np.asarray(cost, dtype=np.float64)
    if cost.ndim != 2 or cost.shape[1] < 1:
        raise ValueError(f"cost must be a (n, K) failure-rate matrix, got shape {cost.shape}")
    if np.isnan(cost).any():
        raise ValueError("cost must be complete (no NaN): top-k needs every (query, primitive)")
    if np.any(cost < 0) or np.any(cost > 1):
        raise ValueError("cost must hold failure rates in [0, 1]")
    return cost


def topk_failure(cost, ranking, k_max: int) -> tuple[np.ndarray, np.ndarray]:
    """Failure probability of trying the first k ranked primitives, k = 1..k_max.

    ``cost`` (n, K): complete failure rates; ``ranking`` (n, >= k_max): per-query primitive
    indices in the order they are tried (e.g. ``selector.select_topk(X, k_max)``).
    Returns ``(mean (k_max,), per_query (n, k_max))`` with ``per_query[i, k-1]`` =
    prod_{m < k} cost[i, ranking[i, m]] (independent trials, see the module docstring) and
    ``mean`` its average over queries.  Non-increasing in k by construction.
    """
    cost = _check_rates(cost)
    r = _check_ranking(ranking, cost.shape[0], cost.shape[1], k_max)
    rates = np.take_along_axis(cost, r, axis=1)
    per_query = np.cumprod(rates, axis=1)
    return per_query.mean(axis=0), per_query


def topk_expected_time(
    cost, ranking, adapt_seconds, plan_seconds, k_max: int
) -> tuple[np.ndarray, np.ndarray]:
    """Expected online time of top-k retrieval with a from-scratch fallback, k = 1..k_max.

    ``adapt_seconds`` (n, K): mean wall time of one adaptation attempt per (query,
    primitive), e.g. ``test_mean_checks * seconds_per_check``; ``plan_seconds``: the
    fallback's time, a scalar or (n,) per query.  Returns ``(mean (k_max,), per_query
    (n, k_max))`` with E[T_k] = sum_{m<k} P(first m fail) t_adapt(m-th) + P(all k fail)
    t_plan (module docstring: exact under the independence of trials).
    """
    cost = _check_rates(cost)
    n, K = cost.shape
    r = _check_ranking(ranking, n, K, k_max)
    t = np.asarray(adapt_seconds, dtype=np.float64)
    if t.shape != (n, K):
        raise ValueError(f"adapt_seconds must have shape {(n, K)}, got {t.shape}")
    if not np.isfinite(t).all() or np.any(t < 0):
        raise ValueError("adapt_seconds must be finite and >= 0")
    tp = np.asarray(plan_seconds, dtype=np.float64)
    if tp.ndim == 0:
        tp = np.full(n, float(tp))
    elif tp.shape != (n,):
        raise ValueError(f"plan_seconds must be a scalar or shape ({n},), got {tp.shape}")
    if not np.isfinite(tp).all() or np.any(tp < 0):
        raise ValueError("plan_seconds must be finite and >= 0")
    fail = np.cumprod(np.take_along_axis(cost, r, axis=1), axis=1)  # P(first k fail)
    reach = np.hstack([np.ones((n, 1)), fail[:, :-1]])  # P(attempt k is made)
    adapt = np.cumsum(reach * np.take_along_axis(t, r, axis=1), axis=1)
    per_query = adapt + fail * tp[:, None]
    return per_query.mean(axis=0), per_query


def topk_rows(
    name: str, cost, ranking, adapt_seconds, plan_seconds, k_max: int
) -> list[dict[str, float]]:
    """Table rows (one per k) for one learner: failure rate, expected time, speedup.

    ``speedup`` is the mean planning time over the expected online time, as the paper's
    five-fold figure (which is this row at k = 1 with nominal times).
    """
    f, _ = topk_failure(cost, ranking, k_max)
    t, _ = topk_expected_time(cost, ranking, adapt_seconds, plan_seconds, k_max)
    t_plan = float(np.mean(np.broadcast_to(np.asarray(plan_seconds, dtype=float), (len(cost),))))
    return [
        {
            "learner": name,
            "k": k + 1,
            "failure_rate": float(f[k]),
            "expected_s": float(t[k]),
            "speedup": t_plan / float(t[k]) if t[k] > 0 else float("inf"),
        }
        for k in range(k_max)
    ]


# --------------------------------------------------------------------------- library size


def _positive_size(size, K: int) -> int:
    if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size < 1:
        raise ValueError(f"size must be a positive integer, got {size!r}")
    if size > K:
        raise ValueError(f"size={size} exceeds the library's {K} primitives")
    return int(size)


def library_subset(data: Mapping[str, np.ndarray], size: int) -> dict[str, np.ndarray]:
    """The motion data restricted to a library of the first ``size`` primitives.

    The sweep's libraries are nested prefixes of one planned pool (issue 4: planning is
    never repeated between sizes), so a size-s library is rows / columns 0..s-1:

    * ``primitives`` and every ``primitive_*`` array (except the packed paths): first rows;
    * the packed paths (``[primitive_]path_points`` + ``[primitive_]path_offsets``): the
      first ``size`` paths, offsets re-cut;
    * every ``{split}_cost``, ``{split}_mean_checks``, ``{split}_colliding``: first columns;
    * everything else (features, problem obstacles, the grid): unchanged (copied).

    Training rows whose edges all fall outside the subset keep all-NaN cost rows (no edge);
    the learners treat them as points without neighbours.
    """
    if "primitives" not in data:
        raise KeyError("data has no 'primitives' array (is it a motion data.npz?)")
    K = int(np.asarray(data["primitives"]).shape[0])
    s = _positive_size(size, K)
    out: dict[str, np.ndarray] = {}
    keys = list(data.keys())
    for key in keys:
        a = np.asarray(data[key])
        if key.endswith("path_points"):
            continue  # handled with its offsets
        if key.endswith("path_offsets"):
            points_key = key[: -len("offsets")] + "points"
            if points_key not in data:
                raise KeyError(f"{key} has no matching {points_key}")
            if a.shape != (K + 1,):
                raise ValueError(f"{key} must have shape ({K + 1},), got {a.shape}")
            off = a[: s + 1].copy()
            out[key] = off
            out[points_key] = np.asarray(data[points_key])[: off[-1]].copy()
        elif key == "primitives" or key.startswith("primitive_"):
            if a.ndim < 1 or a.shape[0] != K:
                raise ValueError(f"{key} must have {K} rows (one per primitive), got {a.shape}")
            out[key] = a[:s].copy()
        elif key.endswith(COLUMN_SUFFIXES):
            if a.ndim != 2 or a.shape[1] != K:
                raise ValueError(f"{key} must have {K} columns (one per primitive), got {a.shape}")
            out[key] = a[:, :s].copy()
        else:
            out[key] = a.copy()
    return out


# --------------------------------------------------------------------------- selection time


def selection_time_per_query(selector, X, repeats: int = 3) -> dict[str, float]:
    """Measured wall time of ``selector.select`` per query, batched and one query at a time.

    ``batch_s``: min over ``repeats`` of (time of ``select(X)``) / n, the throughput view;
    ``single_*``: ``select(X[i:i+1])`` per query (what an online pipeline pays, Python call
    overhead included): median and mean over queries of the per-query minimum over repeats.
    One untimed call first, so lazy set-up (e.g. a k-d tree, BLAS warm-up) is not charged.
    """
    if not hasattr(selector, "select"):
        raise TypeError(f"selector must have a select(X) method, got {type(selector).__name__}")
    X = np.asarray(X, dtype=np.float64)
    if X.ndim != 2 or X.shape[0] < 1:
        raise ValueError(f"X must be a non-empty (n, d) array, got shape {X.shape}")
    if isinstance(repeats, bool) or not isinstance(repeats, (int, np.integer)) or repeats < 1:
        raise ValueError(f"repeats must be a positive integer, got {repeats!r}")
    n = X.shape[0]
    selector.select(X[:1])
    batch = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        selector.select(X)
        batch = min(batch, (time.perf_counter() - t0) / n)
    single = np.full(n, np.inf)
    for _ in range(repeats):
        for i in range(n):
            t0 = time.perf_counter()
            selector.select(X[i : i + 1])
            single[i] = min(single[i], time.perf_counter() - t0)
    return {
        "n_queries": int(n),
        "batch_s": float(batch),
        "single_median_s": float(np.median(single)),
        "single_mean_s": float(np.mean(single)),
        "single_max_s": float(np.max(single)),
    }


def selection_flops(kind: str, k: int, d: int, rank: int | None = None) -> dict[str, float]:
    """Multiply-adds per query of the selection rule (an analytic model for the scaling plot).

    * ``local`` (eq. 8, one matrix per primitive): for each primitive a difference (d), a
      matrix-vector product (d^2) and a dot product (d): k (d^2 + 2d), linear in k with a
      d^2 constant (d = 100 here: ~10^4 per primitive).
    * ``global`` (one matrix M = L^T L, rank r): map the query, r d, then a k-d tree query
      in r dimensions: between ~r log2(k) (low r, a tree that prunes) and k r (no pruning,
      the usual case for r ~ 100 and k <= a few thousand).  The bounds are returned as
      ``low`` and ``high``.
    * ``none`` (Euclidean / random): as ``global`` with r = d and no mapping.

    For d = 100 the local rule costs ~(d^2 + 2d) / (d + r) ~ 50x the brute-force global
    rule per primitive; the global rule's fixed mapping cost r d equals the local rule's
    cost of a single primitive, so local is never cheaper for k >= 1.  In wall time both are
    hidden under the per-call overhead (~10-50 us) until k d^2 reaches ~10^5-10^6
    multiply-adds, i.e. k ~ 10-100 at d = 100 (see docs/online.md for the measurement).
    """
    for name, v in (("k", k), ("d", d)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise ValueError(f"{name} must be a positive integer, got {v!r}")
    r = d if rank is None else int(rank)
    if not 1 <= r <= d:
        raise ValueError(f"rank must lie in [1, d={d}], got {rank!r}")
    if kind == "local":
        c = float(k * (d * d + 2 * d))
        return {"low": c, "high": c}
    if kind in ("global", "none"):
        fixed = 0.0 if kind == "none" else float(r * d)
        return {"low": fixed + r * max(1.0, np.log2(k)), "high": fixed + float(k * r)}
    raise ValueError(f"kind must be 'local', 'global' or 'none', got {kind!r}")


# --------------------------------------------------------------------------- scaling fits


def linear_time_model(sizes, seconds) -> dict[str, float]:
    """Least-squares fit ``seconds = intercept_s + per_primitive_s * size``.

    The selection time of a local metric grows linearly in the library size (k d^2 per
    query); a global metric's k-d tree query and the per-call overhead are near flat.
    """
    k = np.asarray(sizes, dtype=np.float64)
    t = np.asarray(seconds, dtype=np.float64)
    if k.ndim != 1 or k.shape != t.shape or k.size < 2:
        raise ValueError("need at least two (size, seconds) pairs of equal length")
    if np.unique(k).size < 2:
        raise ValueError("need at least two distinct sizes")
    if not np.all(np.isfinite(t)):
        raise ValueError("seconds must be finite")
    slope, intercept = np.polyfit(k, t, 1)
    return {"intercept_s": float(intercept), "per_primitive_s": float(slope)}


def crossover_size(a: Mapping[str, float], b: Mapping[str, float]) -> float:
    """Smallest library size from which linear model ``a`` stays slower than ``b``.

    0 when ``a`` is slower at every size >= 0; ``inf`` when ``a`` grows no faster than
    ``b`` and so is not slower for all large libraries.
    """
    da = a["intercept_s"] - b["intercept_s"]
    ds = a["per_primitive_s"] - b["per_primitive_s"]
    if ds > 0:
        return max(0.0, -da / ds)
    if ds == 0 and da > 0:
        return 0.0
    return math.inf


def size_reaching(model: Mapping[str, float], seconds: float) -> float:
    """Library size at which the linear model's time reaches ``seconds`` (inf if never)."""
    if model["per_primitive_s"] <= 0:
        return 0.0 if model["intercept_s"] >= seconds else math.inf
    return max(0.0, (seconds - model["intercept_s"]) / model["per_primitive_s"])


__all__ = [
    "COLUMN_SUFFIXES",
    "crossover_size",
    "linear_time_model",
    "size_reaching",
    "library_subset",
    "selection_flops",
    "selection_time_per_query",
    "topk_expected_time",
    "topk_failure",
    "topk_rows",
]
