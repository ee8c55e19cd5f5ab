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
* :class:`BoostedCostSelector` (``cost_boosted``): the same one-model-per-primitive scheme
  with scikit-learn's ``HistGradientBoostingRegressor`` (gradient-boosted trees), which fits
  costs that are not linear in the features.
* :class:`PairwiseCostSelector` (``cost_pairwise``): one boosted-tree model over every
  training edge (i, j), with the inputs [x_i, p_j, |x_i - p_j|]; a primitive with few
  edges borrows strength from the others when the cost is a shared function of problem
  and primitive.

``distances`` returns the predicted costs. The per-primitive models cost one prediction
per primitive for each query; the pairwise model predicts all k pairs of a query at once.

The boosted selectors are deterministic: scikit-learn's automatic early stopping (which
draws a random validation split above 10,000 samples) is switched off, the
``random_state`` is always passed, and scikit-learn runs on one OpenMP thread, so neither
the fit nor the model file depends on the number of cores. Their model files hold
the fitted scikit-learn estimators pickled into a byte array, so a file is tied to the
scikit-learn version that wrote it (scikit-learn warns when it unpickles an estimator
from another version); as with any pickle, load only files from a trusted source.

One ``HistGradientBoostingRegressor`` over all edges with the primitive index as a
categorical feature is the other way to boost per primitive. It fits and selects faster,
but chose worse primitives than the per-primitive models on the synthetic datasets, and
scikit-learn allows at most 255 categories (primitives), so it is not provided.
"""

from __future__ import annotations

import functools
import math
import pickle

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


def _check_seed(value, name: str) -> int:
    """``value`` as an int, or ``ValueError`` naming ``name`` unless it is in [0, 2**32)."""
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    if not ok or not 0 <= value < 2**32:
        raise ValueError(f"{name} must be an integer in [0, 2**32), got {value!r}")
    return int(value)


def _check_nonnegative(value, name: str, positive: bool = False) -> float:
    """``value`` as a float, or ``ValueError`` naming ``name`` unless finite and >= 0 (> 0)."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if not ok or not math.isfinite(value) or value < 0 or (positive and value == 0):
        kind = "a positive" if positive else "a non-negative"
        raise ValueError(f"{name} must be {kind} finite number, got {value!r}")
    return float(value)


def _boosting_params(sel) -> dict:
    """Validated ``HistGradientBoostingRegressor`` keyword arguments of a boosted selector.

    Early stopping is always off and the seed always passed, so a fit is deterministic.
    """
    leaves = check_positive_int(sel.max_leaf_nodes, "max_leaf_nodes")
    if leaves < 2:
        raise ValueError(f"max_leaf_nodes must be at least 2, got {sel.max_leaf_nodes!r}")
    return {
        "max_iter": check_positive_int(sel.max_iter, "max_iter"),
        "learning_rate": _check_nonnegative(sel.learning_rate, "learning_rate", positive=True),
        "max_leaf_nodes": leaves,
        "min_samples_leaf": check_positive_int(sel.min_samples_leaf, "min_samples_leaf"),
        "l2_regularization": _check_nonnegative(sel.l2_regularization, "l2_regularization"),
        "early_stopping": False,
        "random_state": _check_seed(sel.random_state, "random_state"),
    }


@functools.cache
def _openmp_controller():
    """threadpoolctl's view of the loaded thread pools, after scikit-learn's OpenMP is loaded.

    Built once: scanning the loaded libraries takes about a millisecond, as long as a query.
    """
    import sklearn.ensemble  # noqa: F401  (loads the OpenMP runtime the controller must see)
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def _one_thread():
    """Context capping OpenMP at one thread around a boosted fit or prediction.

    scikit-learn's gradient boosting sums in parallel and records its thread count in the
    fitted estimator; one thread makes both the fit and the pickled model independent of
    the cores. Predictions do not depend on the thread count, but the small ones of a
    query are faster without starting a team of threads.
    """
    return _openmp_controller().limit(limits=1, user_api="openmp")


def _to_bytes(obj) -> np.ndarray:
    """``obj`` pickled into a uint8 array: model files are read with ``allow_pickle=False``."""
    return np.frombuffer(pickle.dumps(obj, protocol=4), dtype=np.uint8).copy()


def _from_bytes(array: np.ndarray):
    """The object pickled by :func:`_to_bytes`."""
    return pickle.loads(np.asarray(array, dtype=np.uint8).tobytes())


class BoostedCostSelector(PrimitiveSelector):
    """One gradient-boosted tree model per primitive predicts its cost; select the lowest.

    Each primitive gets a scikit-learn ``HistGradientBoostingRegressor`` fitted on the
    training problems that have an edge to it (features -> cost); early stopping is off,
    ``random_state`` is passed and the fit runs on one OpenMP thread, so two fits on the
    same data are identical. A query costs one ``predict`` call per primitive (on one
    OpenMP thread as well).

    Parameters
    ----------
    max_iter : int
        Boosting iterations (trees) per primitive.
    learning_rate : float
        Shrinkage of each tree, > 0.
    max_leaf_nodes : int
        Maximum leaves per tree, >= 2.
    min_samples_leaf : int
        Minimum training edges per leaf.
    l2_regularization : float
        L2 penalty on the leaf values, >= 0.
    min_edges : int
        A primitive with fewer training edges than this predicts a constant: its mean edge
        cost, or the mean over all edges when it has none (as in
        :class:`RidgeCostSelector`). Counted in ``fit_report_["n_constant_fallback"]``.
    random_state : int
        Seed passed to every regressor, in [0, 2**32).

    Attributes
    ----------
    models_ : list of HistGradientBoostingRegressor or None
        The fitted regressor per primitive; ``None`` for the constant fallbacks.
    constant_ : (k,) ndarray
        Mean training edge cost per primitive (the overall mean without edges); the
        prediction of the fallbacks.
    """

    name = "cost_boosted"
    kind = "regression"

    def __init__(
        self,
        max_iter: int = 100,
        learning_rate: float = 0.1,
        max_leaf_nodes: int = 31,
        min_samples_leaf: int = 20,
        l2_regularization: float = 0.0,
        min_edges: int = 5,
        random_state: int = 0,
    ):
        self.max_iter = max_iter
        self.learning_rate = learning_rate
        self.max_leaf_nodes = max_leaf_nodes
        self.min_samples_leaf = min_samples_leaf
        self.l2_regularization = l2_regularization
        self.min_edges = min_edges
        self.random_state = random_state

    def _fit(self, P, X, cost, split) -> None:
        from sklearn.ensemble import HistGradientBoostingRegressor

        params = _boosting_params(self)
        min_edges = check_positive_int(self.min_edges, "min_edges")
        mean, n_edges = _mean_edge_costs(cost)
        overall = float(np.nanmean(cost)) if (n_edges > 0).any() else 0.0
        self.constant_ = np.where(np.isnan(mean), overall, mean)
        self.models_ = []
        with _one_thread():
            for j in range(cost.shape[1]):
                rows = ~np.isnan(cost[:, j])
                if rows.sum() < min_edges:
                    self.models_.append(None)
                    continue
                model = HistGradientBoostingRegressor(**params)
                self.models_.append(model.fit(X[rows], cost[rows, j]))
        fallback = sum(m is None for m in self.models_)
        self._warn(
            "n_constant_fallback",
            fallback,
            f"{fallback} primitive(s) with fewer than {min_edges} edges predict a constant",
        )

    def _distances(self, X) -> np.ndarray:
        D = np.empty((X.shape[0], self.n_primitives_))
        with _one_thread():
            for j, model in enumerate(self.models_):
                D[:, j] = self.constant_[j] if model is None else model.predict(X)
        return D

    def _state(self):
        return {"constant": self.constant_, "models": _to_bytes(self.models_)}

    def _set_state(self, state):
        self.constant_ = state["constant"]
        self.models_ = _from_bytes(state["models"])


def _edge_inputs(Xe: np.ndarray, Pe: np.ndarray) -> np.ndarray:
    """Rows [x, p, |x - p|] of aligned problem and primitive feature rows."""
    return np.hstack([Xe, Pe, np.abs(Xe - Pe)])


class PairwiseCostSelector(PrimitiveSelector):
    """One gradient-boosted tree model over all (problem, primitive) edges; select the lowest.

    A single scikit-learn ``HistGradientBoostingRegressor`` is fitted on every training edge
    (i, j) with the inputs [x_i, p_j, |x_i - p_j|] and the target cost(i, j); a new problem
    x gets the primitive j with the lowest prediction for [x, p_j, |x - p_j|]. Because the
    model is shared, a primitive with few edges is predicted from the others. Early stopping
    is off, ``random_state`` is passed and the fit runs on one OpenMP thread, so two fits on
    the same data are identical. A query costs one ``predict`` call on k rows (on one OpenMP
    thread as well). With no training edge at all every score is 0 and the first primitive
    is chosen (``fit_report_["n_no_edges_at_all"]``).

    Parameters
    ----------
    max_iter : int
        Boosting iterations (trees).
    learning_rate : float
        Shrinkage of each tree, > 0.
    max_leaf_nodes : int
        Maximum leaves per tree, >= 2.
    min_samples_leaf : int
        Minimum training edges per leaf.
    l2_regularization : float
        L2 penalty on the leaf values, >= 0.
    random_state : int
        Seed passed to the regressor, in [0, 2**32).

    Attributes
    ----------
    model_ : HistGradientBoostingRegressor or None
        The fitted regressor; ``None`` without any training edge.
    """

    name = "cost_pairwise"
    kind = "regression"

    #: Pair rows predicted at once (bounds the memory of ``distances`` on large batches).
    _chunk_rows = 65536

    def __init__(
        self,
        max_iter: int = 100,
        learning_rate: float = 0.1,
        max_leaf_nodes: int = 31,
        min_samples_leaf: int = 20,
        l2_regularization: float = 0.0,
        random_state: int = 0,
    ):
        self.max_iter = max_iter
        self.learning_rate = learning_rate
        self.max_leaf_nodes = max_leaf_nodes
        self.min_samples_leaf = min_samples_leaf
        self.l2_regularization = l2_regularization
        self.random_state = random_state

    @staticmethod
    def pair_features(X: np.ndarray, P: np.ndarray) -> np.ndarray:
        """The model inputs [x_i, p_j, |x_i - p_j|] of every (problem, primitive) pair.

        Parameters
        ----------
        X : (n, d) ndarray
            Problem features.
        P : (k, d) ndarray
            Primitive features.

        Returns
        -------
        (n * k, 3 d) float ndarray
            Row i * k + j holds the inputs of problem i with primitive j.
        """
        n, k = X.shape[0], P.shape[0]
        return _edge_inputs(np.repeat(X, k, axis=0), np.tile(P, (n, 1)))

    def _fit(self, P, X, cost, split) -> None:
        from sklearn.ensemble import HistGradientBoostingRegressor

        params = _boosting_params(self)
        i, j = np.nonzero(~np.isnan(cost))
        if i.size == 0:
            self._warn("n_no_edges_at_all", 1, "no training edge at all: the first primitive")
            self.model_ = None
            return
        inputs = _edge_inputs(X[i], P[j])
        with _one_thread():
            self.model_ = HistGradientBoostingRegressor(**params).fit(inputs, cost[i, j])

    def _distances(self, X) -> np.ndarray:
        n, k = X.shape[0], self.n_primitives_
        if self.model_ is None:
            return np.zeros((n, k))
        D = np.empty((n, k))
        step = max(1, self._chunk_rows // k)
        for start in range(0, n, step):
            block = X[start : start + step]
            pairs = self.pair_features(block, self.primitives_)
            with _one_thread():
                D[start : start + step] = self.model_.predict(pairs).reshape(block.shape[0], k)
        return D

    def _state(self):
        return {"model": _to_bytes(self.model_)}

    def _set_state(self, state):
        self.model_ = _from_bytes(state["model"])


__all__ = ["BoostedCostSelector", "ConstantSelector", "PairwiseCostSelector", "RidgeCostSelector"]
