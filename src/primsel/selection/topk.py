"""Top-k retrieval with fallback: a learner's ranking used beyond its first choice.

The paper tries one primitive and plans from scratch when its adaptation fails; here a
learner's ranking is used further: try the k nearest primitives under its metric in order,
adapting each once, and plan only when all k fail. It is a way of using any selector's
ranking (``select_topk``), not a selector of its own, so :mod:`primsel.selection.registry`
has no entry for it; the paper has no top-k.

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

import numpy as np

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

    Parameters
    ----------
    cost : (n, K) array_like
        Complete failure rates in [0, 1] (no NaN).
    ranking : (n, >= k_max) int array_like
        Per-query primitive indices in the order they are tried (e.g.
        ``selector.select_topk(X, k_max)``); the first ``k_max`` of a row are distinct.
    k_max : int
        Largest k, >= 1.

    Returns
    -------
    mean : (k_max,) float ndarray
        ``per_query`` averaged over queries; non-increasing in k by construction.
    per_query : (n, k_max) float ndarray
        ``per_query[i, k-1]`` = prod_{m < k} cost[i, ranking[i, m]] (independent trials,
        see the module docstring).

    Raises
    ------
    ValueError
        On a malformed ``cost`` or ``ranking``, or an invalid ``k_max``.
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

    E[T_k] = sum_{m<k} P(first m fail) t_adapt(m-th) + P(all k fail) t_plan (module
    docstring: exact under the independence of trials).

    Parameters
    ----------
    cost : (n, K) array_like
        Complete failure rates in [0, 1].
    ranking : (n, >= k_max) int array_like
        Per-query primitive indices in the order they are tried.
    adapt_seconds : (n, K) array_like
        Mean wall time (s) of one adaptation attempt per (query, primitive), e.g.
        ``test_mean_checks * seconds_per_check``; finite, >= 0.
    plan_seconds : float or (n,) array_like
        The fallback's time (s), one for all queries or one per query; finite, >= 0.
    k_max : int
        Largest k, >= 1.

    Returns
    -------
    mean : (k_max,) float ndarray
        Expected time (s) averaged over queries.
    per_query : (n, k_max) float ndarray
        Expected time (s) per query and k.

    Raises
    ------
    ValueError
        On malformed inputs (shapes, NaN or negative times, rates outside [0, 1]).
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

    Parameters
    ----------
    name : str
        The learner's name (the ``learner`` column).
    cost, ranking, adapt_seconds, plan_seconds, k_max
        As in :func:`topk_expected_time`.

    Returns
    -------
    list of dict
        One row per k = 1..k_max: ``learner``, ``k``, ``failure_rate``, ``expected_s``
        (s) and ``speedup`` (inf where the expected time is 0).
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


__all__ = ["topk_expected_time", "topk_failure", "topk_rows"]
