"""Library-size scaling (not from the paper): selection time per query against the size.

A size-s library is the first s primitives of one planned pool
(:func:`primsel.motion.study.library_prefix`); this module measures how long one selection
takes and fits the linear time model a + b k per selector, from which it derives where two
selectors cross over.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from primsel.intervals import paired_comparison_columns, per_problem_regret
from primsel.selection.collision_count import select_for_test_problems
from primsel.selection.evaluation import (
    recorded_selection_time,
    selection_row,
    selection_time_per_query,
)
from primsel.selection.registry import COST_PREDICTORS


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
    intervals: Mapping | None = None,
    timing_queries: int | None = None,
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
    intervals : mapping, optional
        ``level``, ``n_resamples``, ``seed`` of the paired bootstrap over test problems
        (:func:`~primsel.intervals.paired_comparison_columns`); its defaults
        when not given.
    timing_queries : int, optional
        Time the first this many test problems (all when None).

    Returns
    -------
    losses : list of dict
        size, method, train/test loss, accuracy, selected cost, best_cost (mean min cost)
        and the interval columns against Euclidean and the constant choice.
    times : list of dict
        size, method, kind, n_features and
        :func:`selection_time_per_query`'s columns (measurements).
    """
    cost = data["test_cost"]
    best = float(cost.min(axis=1).mean())
    d = int(data["test_X"].shape[1])
    losses, times, regrets = [], [], {}
    for name, (ev, selector) in learners.items():
        keys = ("train_loss", "test_loss", "test_accuracy", "test_selected_cost")
        losses.append({"size": size, "method": name, **{k: ev[k] for k in keys}, "best_cost": best})
        t = recorded_selection_time(ev, selector, data["test_X"][:timing_queries], repeats)
        times.append({"size": size, "method": name, "kind": selector.kind, "n_features": d, **t})
        regrets[name] = per_problem_regret(cost, selector.select(data["test_X"]))
    if fullscan is None:
        return _with_intervals(losses, regrets, intervals), times
    idx, _, secs = select_for_test_problems(fullscan, data, arm)
    regrets["fullscan"] = per_problem_regret(cost, idx)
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
    return _with_intervals(losses, regrets, intervals), times


def _with_intervals(losses: list[dict], regrets: dict, intervals: Mapping | None) -> list[dict]:
    cols = paired_comparison_columns(regrets, best_of=COST_PREDICTORS, **dict(intervals or {}))
    return [row | cols[row["method"]] for row in losses]


__all__ = [
    "crossover_size",
    "linear_time_model",
    "selection_time_per_query",
    "size_reaching",
    "size_rows",
]
