"""Selectors that predict the adaptation cost instead of learning a metric (not from the paper).

The simplest alternatives a user would try before metric learning:

* :class:`ConstantSelector` (``constant``): one primitive for every problem, the one with the
  lowest mean cost over its training edges. It ignores the problem, so any learned selector
  has to beat it to show that the features carry information.
* :class:`RidgeCostSelector` (``cost_ridge``): one ridge regression per primitive, fitted on
  the training problems that have an edge to it (features -> cost), the penalty chosen by
  scikit-learn's ``RidgeCV`` (efficient leave-one-out on the training edges only); a new
  problem gets the primitive with the lowest predicted cost. This is the idea of
  classifier-equipped experience libraries (one model per stored experience).

Selection costs one prediction per primitive: ``distances`` returns the predicted costs.
"""

from __future__ import annotations

import numpy as np

from primsel.selection.base import PrimitiveSelector, check_positive_int


def _mean_edge_costs(cost: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(mean cost over the edges of each primitive, edges per primitive); NaN = no edge."""
    known = ~np.isnan(cost)
    n_edges = known.sum(axis=0)
    total = np.where(known, cost, 0.0).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(n_edges > 0, total / np.maximum(n_edges, 1), np.nan)
    return mean, n_edges


class ConstantSelector(PrimitiveSelector):
    """The same primitive for every problem: the lowest mean cost over its training edges.

    A primitive without any training edge has no mean; it is never chosen (its score is
    +inf) and is counted in ``fit_report_["n_primitives_without_edges"]``. With no edge at
    all, every score is 0 and the first primitive is chosen
    (``fit_report_["n_no_edges_at_all"]``).

    Attributes
    ----------
    mean_cost_ : (k,) ndarray
        Mean training cost per primitive (+inf without edges).
    """

    name = "constant"
    kind = "none"

    def __init__(self):
        pass

    def _fit(self, P, X, cost, split) -> None:
        mean, n_edges = _mean_edge_costs(cost)
        self._warn(
            "n_primitives_without_edges",
            int((n_edges == 0).sum()),
            f"{int((n_edges == 0).sum())} primitive(s) without training edges are never chosen",
        )
        if not (n_edges > 0).any():
            self._warn("n_no_edges_at_all", 1, "no training edge at all: the first primitive")
            mean = np.zeros(P.shape[0])
        self.mean_cost_ = np.where(np.isnan(mean), np.inf, mean)

    def _distances(self, X) -> np.ndarray:
        return np.broadcast_to(self.mean_cost_, (X.shape[0], self.n_primitives_)).copy()

    def _state(self):
        return {"mean_cost": self.mean_cost_}

    def _set_state(self, state):
        self.mean_cost_ = state["mean_cost"]


class RidgeCostSelector(PrimitiveSelector):
    """One ridge regression per primitive predicts its cost; select the lowest prediction.

    Parameters
    ----------
    alphas : sequence of float
        Penalties ``RidgeCV`` chooses from, by leave-one-out error on each primitive's
        training edges.
    min_edges : int
        A primitive with fewer training edges than this predicts a constant: its mean edge
        cost, or the mean over all edges when it has none. Counted in
        ``fit_report_["n_constant_fallback"]``.

    Attributes
    ----------
    coef_ : (k, d) ndarray
        Regression weights per primitive (zero rows for the fallbacks).
    intercept_ : (k,) ndarray
        Intercepts per primitive.
    alpha_ : (k,) ndarray
        The chosen penalty per primitive (NaN for the fallbacks).
    """

    name = "cost_ridge"
    kind = "regression"

    def __init__(self, alphas=(1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1000.0), min_edges: int = 5):
        self.alphas = alphas
        self.min_edges = min_edges

    def _fit(self, P, X, cost, split) -> None:
        from sklearn.linear_model import RidgeCV

        alphas = np.asarray(self.alphas, dtype=float).reshape(-1)
        if alphas.size == 0 or not np.all(np.isfinite(alphas)) or np.any(alphas <= 0):
            raise ValueError(f"alphas must be positive finite numbers, got {self.alphas!r}")
        min_edges = check_positive_int(self.min_edges, "min_edges")
        mean, n_edges = _mean_edge_costs(cost)
        overall = float(np.nanmean(cost)) if (n_edges > 0).any() else 0.0
        k, d = cost.shape[1], X.shape[1]
        self.coef_ = np.zeros((k, d))
        self.intercept_ = np.where(np.isnan(mean), overall, mean)
        self.alpha_ = np.full(k, np.nan)
        fallback = 0
        for j in range(k):
            rows = ~np.isnan(cost[:, j])
            if rows.sum() < min_edges:
                fallback += 1
                continue
            model = RidgeCV(alphas=alphas).fit(X[rows], cost[rows, j])
            self.coef_[j] = model.coef_
            self.intercept_[j] = model.intercept_
            self.alpha_[j] = model.alpha_
        self._warn(
            "n_constant_fallback",
            fallback,
            f"{fallback} primitive(s) with fewer than {min_edges} edges predict a constant",
        )

    def _distances(self, X) -> np.ndarray:
        return X @ self.coef_.T + self.intercept_

    def _state(self):
        return {"coef": self.coef_, "intercept": self.intercept_, "alpha": self.alpha_}

    def _set_state(self, state):
        self.coef_ = state["coef"]
        self.intercept_ = state["intercept"]
        self.alpha_ = state["alpha"]


__all__ = ["ConstantSelector", "RidgeCostSelector"]
