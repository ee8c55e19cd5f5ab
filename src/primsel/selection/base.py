"""Common API of the primitive selectors (scikit-learn-like).

A selector is fitted on

* ``primitives``: (k, d) primitive feature vectors p_j,
* ``X``: (n, d) training problem features x_i,
* ``cost``: (n, k) adaptation costs c(j, x_i), NaN where the edge (x_i, p_j) is not
  in the training set D,
* ``eps`` (or a precomputed :class:`~primsel.selection.nearfar.NearFarSplit`),

and then answers ``distances(X) -> (n, k)`` and ``select(X) -> (n,)`` (eq. 5 / eq. 8:
the primitive with the smallest learned distance).  Global selectors hold one PSD
matrix ``M_`` and a linear map ``L_`` with M = L^T L, so that selection is a Euclidean
nearest-neighbour query of the mapped problem among the mapped primitives (a k-d tree).
Local selectors hold one PSD matrix per primitive, ``Ms_`` of shape (k, d, d).

Hyper-parameters are constructor arguments; fitted state ends in ``_``; nothing is
global.  ``fit_report_`` records what happened during the fit (iterations, the loss
trace, and every degenerate case that fell back, with counts) so the workflow can
report it.
"""

from __future__ import annotations

import inspect
import json
import logging
from typing import ClassVar

import numpy as np
from scipy.spatial import cKDTree

from primsel.io import json_default, save_npz
from primsel.selection.nearfar import NearFarSplit, near_far_split

log = logging.getLogger(__name__)


# --------------------------------------------------------------------------- helpers


def check_positive_int(value, name: str, allow_none: bool = False) -> int | None:
    """``value`` as an int, or ``ValueError`` naming ``name`` unless it is a positive integer.

    Parameters
    ----------
    value : object
        The value to check; a Python or NumPy integer >= 1 (``bool`` is rejected).
    name : str
        Name of the parameter, used in the error message.
    allow_none : bool
        Accept ``None`` (and return it).

    Returns
    -------
    int or None
        ``int(value)``, or ``None`` when ``value`` is ``None`` and ``allow_none`` is set.

    Raises
    ------
    ValueError
        If ``value`` is not a positive integer (nor an allowed ``None``).
    """
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        kind = "a positive integer or None" if allow_none else "a positive integer"
        raise ValueError(f"{name} must be {kind}, got {value!r}")
    return int(value)


def psd_project(M: np.ndarray) -> np.ndarray:
    """The closest (Frobenius) symmetric PSD matrix to ``M``: clip negative eigenvalues.

    Parameters
    ----------
    M : (d, d) array_like
        Square matrix; only its symmetric part 0.5 (M + M^T) is used.

    Returns
    -------
    (d, d) float ndarray
        Symmetric PSD projection of ``M``.
    """
    M = np.asarray(M, dtype=float)
    S = 0.5 * (M + M.T)
    w, V = np.linalg.eigh(S)
    w = np.clip(w, 0.0, None)
    return (V * w) @ V.T


def psd_factor(M: np.ndarray, rtol: float = 1e-12) -> np.ndarray:
    """A map L with L^T L = M for symmetric PSD ``M`` (rows for the non-zero eigenvalues).

    Parameters
    ----------
    M : (d, d) ndarray
        Symmetric PSD matrix (its symmetric part is used).
    rtol : float
        Eigenvalues at or below ``rtol`` times the largest one count as zero.

    Returns
    -------
    (r, d) float ndarray
        L with r = numerical rank, rows in order of decreasing eigenvalue; at least one
        row (a zero row when M = 0, so that the mapped space is never empty).
    """
    w, V = np.linalg.eigh(0.5 * (M + M.T))
    keep = w > rtol * max(w.max(initial=0.0), 1e-300)
    if not keep.any():
        return np.zeros((1, M.shape[0]))
    return (V[:, keep] * np.sqrt(w[keep])).T[::-1].copy()


def sq_mahalanobis_to_primitives(X: np.ndarray, P: np.ndarray, L: np.ndarray) -> np.ndarray:
    """(n, k) squared distances ||L (x_i - p_j)||^2 under one global map ``L``.

    Parameters
    ----------
    X : (n, d) ndarray
        Problem features.
    P : (k, d) ndarray
        Primitive features.
    L : (r, d) ndarray
        Linear map of the metric M = L^T L.

    Returns
    -------
    (n, k) float ndarray
        Squared distances, clipped at 0 against round-off.
    """
    XL, PL = X @ L.T, P @ L.T
    D = (XL * XL).sum(1)[:, None] + (PL * PL).sum(1)[None, :] - 2.0 * XL @ PL.T
    return np.maximum(D, 0.0)


def sq_local_distances(X: np.ndarray, P: np.ndarray, Ms: np.ndarray) -> np.ndarray:
    """(n, k) squared distances (x_i - p_j)^T M^j (x_i - p_j), one metric per primitive.

    Parameters
    ----------
    X : (n, d) ndarray
        Problem features.
    P : (k, d) ndarray
        Primitive features.
    Ms : (k, d, d) ndarray
        One PSD metric per primitive.

    Returns
    -------
    (n, k) float ndarray
        Squared distances, clipped at 0 against round-off.
    """
    n, k = X.shape[0], P.shape[0]
    D = np.empty((n, k))
    for j in range(k):  # k matrix products, each vectorised over all points
        V = X - P[j]
        D[:, j] = np.einsum("nd,nd->n", V @ Ms[j], V)
    return np.maximum(D, 0.0)


def check_features(X, d: int | None = None, name: str = "X") -> np.ndarray:
    """``X`` as a finite 2-D float array, optionally with ``d`` columns.

    Parameters
    ----------
    X : array_like
        Feature matrix, expected (n, d).
    d : int, optional
        Required number of features (columns); not checked when ``None``.
    name : str
        Name used in error messages.

    Returns
    -------
    (n, d) float ndarray
        ``X`` converted to float.

    Raises
    ------
    ValueError
        If ``X`` is not 2-D, has a number of columns other than ``d``, or holds NaN or
        infinite values.
    """
    X = np.asarray(X, dtype=float)
    if X.ndim != 2:
        raise ValueError(f"{name} must be a 2-D array (n, d), got shape {X.shape}")
    if d is not None and X.shape[1] != d:
        raise ValueError(f"{name} has {X.shape[1]} features, the selector was fitted on {d}")
    if not np.isfinite(X).all():
        raise ValueError(f"{name} contains NaN or infinite values")
    return X


def check_fit_inputs(primitives, X, cost):
    """Validate the arguments of :meth:`PrimitiveSelector.fit`.

    Parameters
    ----------
    primitives : (k, d) array_like
        Primitive features; finite.
    X : (n, d) array_like
        Training problem features; finite, same d as ``primitives``.
    cost : (n, k) array_like
        Adaptation costs, NaN where the edge is not in the training set.

    Returns
    -------
    P : (k, d) float ndarray
    X : (n, d) float ndarray
    cost : (n, k) float ndarray

    Raises
    ------
    ValueError
        On a wrong shape, non-finite features, an infinite cost or no primitive.
    """
    P = check_features(primitives, name="primitives")
    X = check_features(X, d=P.shape[1], name="X")
    cost = np.asarray(cost, dtype=float)
    if cost.shape != (X.shape[0], P.shape[0]):
        raise ValueError(
            f"cost must have shape (n_points, n_primitives) = {(X.shape[0], P.shape[0])}, "
            f"got {cost.shape}"
        )
    if np.isinf(cost).any():
        raise ValueError("cost contains infinite values; use NaN for a missing edge")
    if P.shape[0] < 1:
        raise ValueError("at least one primitive is needed")
    return P, X, cost


# --------------------------------------------------------------------------- base classes


class PrimitiveSelector:
    """Base class: fit / distances / select / save / load."""

    name: ClassVar[str] = "base"
    kind: ClassVar[str] = "none"  # "global", "local" or "none"

    # ---- parameters (scikit-learn convention: the constructor's keyword arguments)
    @classmethod
    def _param_names(cls) -> list[str]:
        sig = inspect.signature(cls.__init__)
        return [p for p in sig.parameters if p != "self"]

    def get_params(self) -> dict:
        """The constructor parameters and their current values (scikit-learn convention)."""
        return {p: getattr(self, p) for p in self._param_names()}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({args})"

    # ---- fitting
    def fit(self, primitives, X, cost, eps: float = 0.1, split: NearFarSplit | None = None):
        """Fit on primitives (k, d), points X (n, d), edge costs (n, k) with NaN = no edge.

        Parameters
        ----------
        primitives : (k, d) array_like
            Primitive feature vectors p_j.
        X : (n, d) array_like
            Training problem features x_i (same d).
        cost : (n, k) array_like
            Adaptation costs c(j, x_i) >= 0, NaN where the edge (x_i, p_j) is not in the
            training set; infinite values are rejected.
        eps : float
            Near/far tolerance of paper III.D, used only when ``split`` is not given.
        split : NearFarSplit, optional
            The near/far split of ``cost``; computed with ``eps`` when not given (the
            workflow computes it once in its own rule and passes it in).

        Returns
        -------
        self
            The fitted selector (``primitives_``, ``n_features_in_``, ``n_primitives_``,
            ``fit_report_`` and the subclass's fitted state are set).

        Raises
        ------
        ValueError
            On invalid inputs (see :func:`check_fit_inputs`), a ``split`` whose shape is
            not that of ``cost``, or invalid hyper-parameters of the subclass.
        """
        P, X, cost = check_fit_inputs(primitives, X, cost)
        if split is None:
            split = near_far_split(cost, eps)
        elif split.near.shape != cost.shape:
            raise ValueError(f"split has shape {split.near.shape}, but cost has shape {cost.shape}")
        self.primitives_ = P
        self.n_features_in_ = P.shape[1]
        self.n_primitives_ = P.shape[0]
        self.fit_report_ = {"learner": self.name, "warnings": [], **split.summary()}
        self._fit(P, X, cost, split)
        self._after_fit()
        return self

    def _fit(self, P, X, cost, split) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def _after_fit(self) -> None:
        """Hook run after fitting and after loading (e.g. build search structures)."""

    def _warn(self, key: str, count: int, message: str) -> None:
        """Record a degenerate case that fell back: counted in fit_report_, logged once."""
        if count <= 0:
            return
        self.fit_report_[key] = self.fit_report_.get(key, 0) + int(count)
        self.fit_report_["warnings"].append(message)
        log.warning("%s: %s", self.name, message)

    def _check_fitted(self) -> None:
        if not hasattr(self, "primitives_"):
            raise RuntimeError(f"{type(self).__name__} is not fitted; call fit() first")

    # ---- prediction
    def distances(self, X) -> np.ndarray:
        """(n, k) learned distances from each problem to each primitive.

        Parameters
        ----------
        X : (n, d) array_like
            Problem features, finite, with the d of the fit.

        Returns
        -------
        (n, k) float ndarray
            Learned (squared, for the metric selectors) distance of problem i to
            primitive j; random scores for :class:`~primsel.selection.simple.RandomSelector`.

        Raises
        ------
        RuntimeError
            If the selector is not fitted.
        ValueError
            If ``X`` is not a finite (n, d) array.
        """
        self._check_fitted()
        return self._distances(check_features(X, d=self.n_features_in_))

    def _distances(self, X) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def select(self, X) -> np.ndarray:
        """(n,) index of the selected primitive per problem (nearest under the metric).

        Parameters
        ----------
        X : (n, d) array_like
            Problem features, finite, with the d of the fit.

        Returns
        -------
        (n,) int ndarray
            Index into the fitted primitives of the smallest distance (ties: lowest index).
        """
        return np.argmin(self.distances(X), axis=1)

    def select_topk(self, X, n: int) -> np.ndarray:
        """(n_points, n) primitive indices in order of increasing learned distance.

        Parameters
        ----------
        X : (n_points, d) array_like
            Problem features, finite, with the d of the fit.
        n : int
            Number of primitives per problem; clipped to the number of primitives k.

        Returns
        -------
        (n_points, min(n, k)) int ndarray
            Primitive indices, nearest first (stable sort: ties by lowest index).
        """
        D = self.distances(X)
        n = min(int(n), D.shape[1])
        return np.argsort(D, axis=1, kind="stable")[:, :n]

    # ---- persistence
    def _state(self) -> dict[str, np.ndarray]:
        return {}

    def _set_state(self, state: dict[str, np.ndarray]) -> None:
        pass

    def save(self, path) -> None:
        """Save parameters and fitted state to an ``.npz`` file.

        The file holds the learner name, the parameters and ``fit_report_`` (without its
        ``*_seconds`` wall times, so refitting gives an identical file) as JSON, the
        primitives and the subclass's fitted arrays. It is written atomically.

        Parameters
        ----------
        path : str or path-like
            Target ``.npz`` file.

        Raises
        ------
        RuntimeError
            If the selector is not fitted.
        """
        self._check_fitted()
        # Wall times stay out of the model file, so refitting gives an identical file.
        report = {k: v for k, v in self.fit_report_.items() if not k.endswith("_seconds")}
        meta = {"learner": self.name, "params": self.get_params(), "fit_report": report}
        save_npz(
            path,
            __meta__=np.array(json.dumps(meta, default=json_default, sort_keys=True)),
            primitives=self.primitives_,
            **self._state(),
        )

    @classmethod
    def load(cls, path) -> PrimitiveSelector:
        """Load a selector saved with :meth:`save` (of this class or, from the base, any).

        Parameters
        ----------
        path : str or path-like
            An ``.npz`` file written by :meth:`save`.

        Returns
        -------
        PrimitiveSelector
            A fitted instance of the class named in the file.

        Raises
        ------
        TypeError
            If the file names a selector that is not feature-based, or (called on a
            subclass) a class that is not that subclass.
        ValueError
            If the file names an unregistered selector.
        """
        from primsel.selection.registry import entry, selector_class

        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["__meta__"]))
            arrays = {k: z[k] for k in z.files if k != "__meta__"}
        name = meta["learner"]
        if entry(name).inputs != "features":
            raise TypeError(f"{path} names {name!r}, which is not a feature-based selector")
        klass = selector_class(name)
        if cls is not PrimitiveSelector and not issubclass(klass, cls):
            raise TypeError(f"{path} holds a {klass.__name__}, not a {cls.__name__}")
        obj = klass(**meta["params"])
        obj.primitives_ = arrays.pop("primitives")
        obj.n_features_in_ = obj.primitives_.shape[1]
        obj.n_primitives_ = obj.primitives_.shape[0]
        obj.fit_report_ = meta["fit_report"]
        obj._set_state(arrays)
        obj._after_fit()
        return obj


class GlobalMetricSelector(PrimitiveSelector):
    """One PSD matrix ``M_`` for the whole problem space; selection by k-d tree."""

    kind = "global"

    def _set_metric(self, M: np.ndarray) -> None:
        self.M_ = psd_project(M)

    @property
    def L_(self) -> np.ndarray:
        """Linear map with M = L^T L (rows for the non-zero eigenvalues of M)."""
        self._check_fitted()
        return self._L

    def transform(self, X) -> np.ndarray:
        """Map problems into the space where the learned metric is Euclidean.

        Parameters
        ----------
        X : (n, d) array_like
            Problem features, finite, with the d of the fit.

        Returns
        -------
        (n, r) float ndarray
            ``X @ L_.T``, r = rank of ``M_`` (at least 1).
        """
        return check_features(X, d=self.n_features_in_) @ self.L_.T

    def _after_fit(self) -> None:
        self._L = psd_factor(self.M_)
        self._tree = cKDTree(self.primitives_ @ self._L.T)

    def _distances(self, X) -> np.ndarray:
        return sq_mahalanobis_to_primitives(X, self.primitives_, self._L)

    def select(self, X) -> np.ndarray:
        """(n,) nearest primitive per problem, by a k-d tree query in the mapped space.

        Parameters
        ----------
        X : (n, d) array_like
            Problem features, finite, with the d of the fit.

        Returns
        -------
        (n,) int64 ndarray
            Index of the primitive nearest under ``M_`` (the same choice as
            :meth:`PrimitiveSelector.select` up to exact ties and round-off).
        """
        # A nearest-neighbour query in the mapped space: what a motion library does online.
        self._check_fitted()
        _, idx = self._tree.query(self.transform(X), k=1)
        return np.asarray(idx, dtype=np.int64).reshape(-1)

    def _state(self):
        return {"M": self.M_}

    def _set_state(self, state):
        self.M_ = state["M"]


class LocalMetricSelector(PrimitiveSelector):
    """One PSD matrix per primitive, ``Ms_`` (k, d, d); selection by eq. (8)."""

    kind = "local"

    def _distances(self, X) -> np.ndarray:
        return sq_local_distances(X, self.primitives_, self.Ms_)

    def _state(self):
        return {"Ms": self.Ms_}

    def _set_state(self, state):
        self.Ms_ = state["Ms"]
