"""Evaluation of a primitive selector: adaptation loss (eq. 4) and accuracy (eq. 3)."""

from __future__ import annotations

import numpy as np

from primsel.nearfar import best_costs


def adaptation_loss(cost: np.ndarray, selected: np.ndarray) -> dict:
    """Mean over points of c(g(x), x) - c*(x) (eq. 4, averaged).

    ``cost`` is (n, k) with NaN for unknown costs.  A point counts only where the cost of
    its selected primitive is known (always, for complete test costs); ``coverage`` is
    the fraction of points that counted.  c*(x) is the best known cost of the point.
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
    """y*(x): index of each point's best-cost primitive (ties: lowest index)."""
    cost = np.asarray(cost, dtype=float)
    return np.argmin(np.where(np.isnan(cost), np.inf, cost), axis=1)


def selection_accuracy(cost: np.ndarray, selected: np.ndarray) -> float:
    """Fraction of points whose selected primitive is an optimal one (ties count)."""
    cost = np.asarray(cost, dtype=float)
    chosen = cost[np.arange(cost.shape[0]), np.asarray(selected, dtype=np.int64)]
    return float(np.mean(chosen <= best_costs(cost)))


def evaluate(selector, train_X, train_cost, test_X, test_cost) -> dict:
    """Train/test adaptation loss and test accuracy of a fitted selector."""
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
