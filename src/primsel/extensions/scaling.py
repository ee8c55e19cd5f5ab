"""Library-size scaling (not from the paper): selection time per query against the size.

A size-s library is the first s primitives of one planned pool
(:func:`primsel.motion.study.library_prefix`); this module measures how long one selection
takes and fits the linear time model a + b k per selector, from which it derives where two
selectors cross over.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

from primsel.extensions.collision_count import select_for_test_problems
from primsel.selection.evaluation import selection_row


def selection_time_per_query(selector, X, repeats: int = 3) -> dict[str, float]:
    """Measured wall time of ``selector.select`` per query, batched and one query at a time.

    ``batch_s``: min over ``repeats`` of (time of ``select(X)``) / n, the throughput view;
    ``single_*``: ``select(X[i:i+1])`` per query (what an online pipeline pays, Python call
    overhead included): median and mean over queries of the per-query minimum over repeats.
    One untimed call first, so lazy set-up (e.g. a k-d tree, BLAS warm-up) is not charged.

    Parameters
    ----------
    selector : object
        Anything with ``select(X)``, usually a fitted
        :class:`~primsel.selection.base.PrimitiveSelector`.
    X : (n, d) array_like
        Queries, n >= 1.
    repeats : int
        Timed repetitions, >= 1.

    Returns
    -------
    dict
        ``n_queries`` and the times in seconds ``batch_s``, ``single_median_s``,
        ``single_mean_s``, ``single_max_s`` (measurements, not reproducible).

    Raises
    ------
    TypeError
        If ``selector`` has no ``select``.
    ValueError
        If ``X`` is not a non-empty 2-D array or ``repeats`` not a positive integer.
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


def linear_time_model(sizes, seconds) -> dict[str, float]:
    """Least-squares fit ``seconds = intercept_s + per_primitive_s * size``.

    The selection time of a local metric grows linearly in the library size (k d^2 per
    query); a global metric's k-d tree query and the per-call overhead are near flat.

    Parameters
    ----------
    sizes : (m,) array_like
        Library sizes, at least two distinct ones.
    seconds : (m,) array_like
        Finite time per query (s) at each size.

    Returns
    -------
    dict
        ``intercept_s`` and ``per_primitive_s`` (s and s per primitive).

    Raises
    ------
    ValueError
        On fewer than two pairs or distinct sizes, unequal lengths or non-finite times.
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

    Parameters
    ----------
    a, b : mapping
        Linear models as returned by :func:`linear_time_model`.

    Returns
    -------
    float
        The crossover size (a library size, possibly fractional), 0 or ``inf``.
    """
    da = a["intercept_s"] - b["intercept_s"]
    ds = a["per_primitive_s"] - b["per_primitive_s"]
    if ds > 0:
        return max(0.0, -da / ds)
    if ds == 0 and da > 0:
        return 0.0
    return math.inf


def size_reaching(model: Mapping[str, float], seconds: float) -> float:
    """Library size at which the linear model's time reaches ``seconds`` (inf if never).

    Parameters
    ----------
    model : mapping
        A linear model as returned by :func:`linear_time_model`.
    seconds : float
        Time budget per query (s).

    Returns
    -------
    float
        The size, >= 0 (0 if the intercept already reaches it); for a model that does
        not grow, 0 if its intercept reaches ``seconds`` and ``inf`` otherwise.
    """
    if model["per_primitive_s"] <= 0:
        return 0.0 if model["intercept_s"] >= seconds else math.inf
    return max(0.0, (seconds - model["intercept_s"]) / model["per_primitive_s"])


def size_rows(
    size: int,
    data: dict,
    learners: dict,
    fullscan,
    arm,
    repeats: int = 3,
) -> tuple[list[dict], list[dict]]:
    """Loss and selection-time rows of one library size, the full scan included.

    Parameters
    ----------
    size : int
        The library size of the cell.
    data : dict of arrays
        The cell's motion ``data.npz``.
    learners : dict
        Learner name -> (its ``eval.json`` dict, its fitted selector), in table order.
    fullscan : CollisionCountSelector or None
        The full collision scan; None leaves it out (it needs the planar_arm domain).
    arm : Arm or MotionDomain
        The robot, for the full scan (an Arm or the planar_arm domain).
    repeats : int
        Repeats of the selection-time measurement.

    Returns
    -------
    losses : list of dict
        size, method, train/test loss, accuracy, selected cost, best_cost (mean min cost).
    times : list of dict
        size, method, kind, n_features and
        :func:`selection_time_per_query`'s columns (measurements).
    """
    cost = data["test_cost"]
    best = float(cost.min(axis=1).mean())
    d = int(data["test_X"].shape[1])
    losses, times = [], []
    for name, (ev, selector) in learners.items():
        keys = ("train_loss", "test_loss", "test_accuracy", "test_selected_cost")
        losses.append({"size": size, "method": name, **{k: ev[k] for k in keys}, "best_cost": best})
        t = selection_time_per_query(selector, data["test_X"], repeats=repeats)
        times.append({"size": size, "method": name, "kind": selector.kind, "n_features": d, **t})
    if fullscan is None:
        return losses, times
    idx, _, secs = select_for_test_problems(fullscan, data, arm)
    losses.append(
        {"size": size, "method": "fullscan", "train_loss": float("nan")}
        | {**selection_row(cost, idx), "best_cost": best}
    )
    times.append(
        {"size": size, "method": "fullscan", "kind": "collision scan", "n_features": d}
        | {
            "n_queries": int(secs.size),
            "single_median_s": float(np.median(secs)),
            "single_mean_s": float(secs.mean()),
            "single_max_s": float(secs.max()),
        }
    )
    return losses, times


__all__ = [
    "crossover_size",
    "linear_time_model",
    "selection_time_per_query",
    "size_reaching",
    "size_rows",
]
