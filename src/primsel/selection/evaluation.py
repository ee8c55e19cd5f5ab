"""Evaluation of a primitive selector: adaptation loss (eq. 4) and accuracy (eq. 3)."""

from __future__ import annotations

import time

import numpy as np

from primsel.selection.nearfar import best_costs


def adaptation_loss(cost: np.ndarray, selected: np.ndarray) -> dict:
    """Mean over points of c(g(x), x) - c*(x) (eq. 4, averaged).

    ``cost`` is (n, k) with NaN for unknown costs.  A point counts only where the cost of
    its selected primitive is known (always, for complete test costs); ``coverage`` is
    the fraction of points that counted.  c*(x) is the best known cost of the point.

    Parameters
    ----------
    cost : (n, k) array_like
        Costs, NaN where unknown.
    selected : (n,) int array_like
        Selected primitive per point.

    Returns
    -------
    dict
        ``loss`` (mean regret over counted points, NaN if none), ``n_points``,
        ``n_covered`` and ``coverage`` (NaN for n = 0).

    Raises
    ------
    ValueError
        If ``selected`` does not have shape (n,).
    """
    cost = np.asarray(cost, dtype=float)
    selected = np.asarray(selected, dtype=np.int64)
    if selected.shape != (cost.shape[0],):
        raise ValueError(f"selected must have shape ({cost.shape[0]},), got {selected.shape}")
    chosen = cost[np.arange(cost.shape[0]), selected]
    regret = chosen - best_costs(cost)
    known = ~np.isnan(regret)
    n_known = int(known.sum())
    return {
        "loss": float(regret[known].mean()) if n_known else float("nan"),
        "n_points": int(cost.shape[0]),
        "n_covered": n_known,
        "coverage": n_known / cost.shape[0] if cost.shape[0] else float("nan"),
    }


def optimal_primitives(cost: np.ndarray) -> np.ndarray:
    """y*(x): index of each point's best-cost primitive (ties: lowest index).

    Parameters
    ----------
    cost : (n, k) array_like
        Costs, NaN where unknown (never chosen; an all-NaN row gives 0).

    Returns
    -------
    (n,) int ndarray
    """
    cost = np.asarray(cost, dtype=float)
    return np.argmin(np.where(np.isnan(cost), np.inf, cost), axis=1)


def selection_accuracy(cost: np.ndarray, selected: np.ndarray) -> float:
    """Fraction of points whose selected primitive is an optimal one (ties count).

    Parameters
    ----------
    cost : (n, k) array_like
        Costs; a point whose selected cost is NaN counts as wrong.
    selected : (n,) int array_like
        Selected primitive per point.

    Returns
    -------
    float
        Fraction in [0, 1] (eq. 3).
    """
    cost = np.asarray(cost, dtype=float)
    chosen = cost[np.arange(cost.shape[0]), np.asarray(selected, dtype=np.int64)]
    return float(np.mean(chosen <= best_costs(cost)))


def evaluate(selector, train_X, train_cost, test_X, test_cost) -> dict:
    """Train/test adaptation loss and test accuracy of a fitted selector.

    Parameters
    ----------
    selector : PrimitiveSelector
        A fitted selector.
    train_X : (n_train, d) array_like
        Training problem features.
    train_cost : (n_train, k) ndarray
        Training costs, NaN where unknown (the loss counts only known selected costs).
    test_X : (n_test, d) array_like
        Test problem features.
    test_cost : (n_test, k) ndarray
        Test costs (complete in both studies).

    Returns
    -------
    dict
        ``train_loss``, ``train_coverage``, ``test_loss`` (eq. 4), ``test_accuracy``
        (eq. 3), ``test_selected_cost`` (mean cost of the selected primitives),
        ``n_train`` and ``n_test``.
    """
    train = adaptation_loss(train_cost, selector.select(train_X))
    sel_test = selector.select(test_X)
    test = adaptation_loss(test_cost, sel_test)
    return {
        "train_loss": train["loss"],
        "train_coverage": train["coverage"],
        "test_loss": test["loss"],
        "test_accuracy": selection_accuracy(test_cost, sel_test),
        # absolute cost of the selected primitives (the expected failure rate in the motion
        # study), beside the regret-style loss
        "test_selected_cost": float(np.nanmean(test_cost[np.arange(len(sel_test)), sel_test])),
        "n_train": train["n_points"],
        "n_test": test["n_points"],
    }


def selection_row(cost: np.ndarray, selected: np.ndarray) -> dict:
    """Test-set columns of any selection, learned or not: loss, accuracy, selected cost.

    Parameters
    ----------
    cost : (n, k) array
        Complete test costs.
    selected : (n,) int array
        The primitive chosen for each test problem.

    Returns
    -------
    dict
        ``test_loss`` (eq. 4), ``test_accuracy`` (eq. 3) and ``test_selected_cost`` (the
        mean cost of the chosen primitives), as in :func:`evaluate`.
    """
    cost = np.asarray(cost, dtype=float)
    selected = np.asarray(selected, dtype=np.int64)
    return {
        "test_loss": adaptation_loss(cost, selected)["loss"],
        "test_accuracy": selection_accuracy(cost, selected),
        "test_selected_cost": float(cost[np.arange(len(selected)), selected].mean()),
    }


def fit_and_evaluate(selector, data: dict, split, train_cost_key: str = "train_cost"):
    """Fit ``selector`` on a study's ``data.npz`` arrays and evaluate it.

    Parameters
    ----------
    selector : PrimitiveSelector
        Unfitted selector.
    data : dict of arrays
        ``primitives``, ``train_X``, ``train_cost`` (NaN = no edge), ``test_X``,
        ``test_cost`` and, when ``train_cost_key`` names it, the complete training costs.
    split : NearFarSplit
        The near/far split of the training edges (paper III.D).
    train_cost_key : str
        Costs the training loss is measured on (``train_cost_full`` where the synthetic
        study has every training cost).

    Returns
    -------
    result : dict
        :func:`evaluate`'s columns.
    fit_seconds : float
        Wall time of the fit (a measurement, kept out of deterministic files).
    """
    t0 = time.perf_counter()
    selector.fit(data["primitives"], data["train_X"], data["train_cost"], split=split)
    fit_seconds = time.perf_counter() - t0
    result = evaluate(
        selector, data["train_X"], data[train_cost_key], data["test_X"], data["test_cost"]
    )
    return result, fit_seconds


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
        ``n_queries``, ``repeats`` and the times in seconds ``batch_s``, ``single_median_s``,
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
        "repeats": int(repeats),
        "batch_s": float(batch),
        "single_median_s": float(np.median(single)),
        "single_mean_s": float(np.mean(single)),
        "single_max_s": float(np.max(single)),
    }


def recorded_selection_time(record: dict, selector, X, repeats: int = 3) -> dict[str, float]:
    """The selection time a fit job recorded, when it timed the same queries; else measured.

    A fit job times its selector on the first test problems (``selection_timing`` in its
    ``eval.json``); a table over the same queries reuses that measurement instead of taking
    it again.

    Parameters
    ----------
    record : dict
        The selector's ``eval.json``.
    selector : object
        The fitted selector (timed when the record has no matching measurement).
    X : (n, d) array_like
        The queries the table times.
    repeats : int
        Timed repetitions the table asks for.

    Returns
    -------
    dict
        :func:`selection_time_per_query`'s columns.
    """
    timing = record.get("selection_timing")
    n = int(np.asarray(X).shape[0])
    if timing and timing.get("n_queries") == n and timing.get("repeats") == repeats:
        return dict(timing)
    return selection_time_per_query(selector, X, repeats)
