"""scikit-learn's Neighborhood Components Analysis as a primitive selector (not from the paper).

NCA is the metric learner a user gets with ``pip install scikit-learn``; the LMNN packages a
user would reach for do not run on the current stack (see ``docs/baselines.md``).  Selection
is the nearest primitive in the NCA space, a global metric M = A^T A, so it shares the k-d
tree, save/load and evaluation code of every other global selector.
"""

from __future__ import annotations

import logging
import math
import warnings

import numpy as np

from primsel.selection.base import GlobalMetricSelector, check_positive_int

log = logging.getLogger(__name__)


class NCASelector(GlobalMetricSelector):
    """Nearest primitive under the metric of scikit-learn's NeighborhoodComponentsAnalysis.

    Training set: every training point with at least one edge, labelled with its optimal
    primitive among its edges (lowest index on ties, as
    :func:`primsel.selection.evaluation.optimal_primitives`); each primitive is one class.
    NCA learns a linear map A (``components_``, shape (n_components, d)) that makes the
    leave-one-out soft nearest-neighbour classifier of these labels accurate; the
    selector's metric is M = A^T A, so selection is the nearest primitive in the NCA space
    (a k-d tree query, like every global metric of the project).  The primitives themselves
    are not training samples (a user has only the training edges), and NCA sees only the
    label, not the cost: how much worse a non-optimal primitive is does not enter, unlike
    in the paper's learners.

    Degenerate cases are handled and counted in ``fit_report_`` (never an exception):

    * ``n_unlabelled_points``: points with no edge have no label and are dropped (the split
      summary's ``n_points_without_edges`` counts them too);
    * ``n_primitives_never_optimal``: primitives that are no point's optimum form no class
      (they stay in the library and can still be selected);
    * ``n_singleton_classes``: classes with one member: NCA accepts them (such a point just
      has no same-class neighbour to pull towards), they are counted because they carry
      little information;
    * ``n_identity_fallback``: fewer than 2 labelled points or fewer than 2 classes leave
      nothing to separate: the metric is the identity (the Euclidean selector).

    Hyper-parameters are those of scikit-learn's class: ``n_components`` (None = d),
    ``init`` ("auto", "pca", "lda", "identity", "random"), ``max_iter`` (L-BFGS-B
    iterations; 50 as scikit-learn), ``tol`` and ``random_state`` (used by ``init="random"``
    only; recorded for reproducibility).
    """

    name = "nca_global"

    def __init__(
        self,
        n_components: int | None = None,
        init: str = "auto",
        max_iter: int = 50,
        tol: float = 1e-5,
        random_state: int = 0,
    ):
        self.n_components = n_components
        self.init = init
        self.max_iter = max_iter
        self.tol = tol
        self.random_state = random_state

    def _check_params(self, d: int) -> None:
        n_components = check_positive_int(self.n_components, "n_components", allow_none=True)
        if n_components is not None and n_components > d:
            raise ValueError(f"n_components = {n_components} exceeds the feature dimension {d}")
        check_positive_int(self.max_iter, "max_iter")
        if not (isinstance(self.tol, (int, float)) and math.isfinite(self.tol) and self.tol >= 0):
            raise ValueError(f"tol must be a non-negative number, got {self.tol!r}")
        allowed = ("auto", "pca", "lda", "identity", "random")
        if self.init not in allowed:
            raise ValueError(f"init must be one of {allowed}, got {self.init!r}")
        if isinstance(self.random_state, bool) or not isinstance(
            self.random_state, (int, np.integer)
        ):
            raise ValueError(f"random_state must be an integer, got {self.random_state!r}")

    def _fit(self, P, X, cost, split) -> None:
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.neighbors import NeighborhoodComponentsAnalysis

        k, d = P.shape
        self._check_params(d)
        has_edge = ~np.all(np.isnan(cost), axis=1)
        self._warn(
            "n_unlabelled_points",
            int((~has_edge).sum()),
            f"{int((~has_edge).sum())} training points have no edge: dropped (no label)",
        )
        Xl = X[has_edge]
        y = np.argmin(np.where(np.isnan(cost[has_edge]), np.inf, cost[has_edge]), axis=1)
        counts = np.bincount(y, minlength=k)
        n_never = int((counts == 0).sum())
        n_single = int((counts == 1).sum())
        n_classes = int((counts > 0).sum())
        self._warn(
            "n_primitives_never_optimal",
            n_never,
            f"{n_never} of {k} primitives are no training point's optimum: no class for them",
        )
        self._warn(
            "n_singleton_classes",
            n_single,
            f"{n_single} classes have a single member",
        )
        self.fit_report_.update(
            {"n_classes": n_classes, "n_labelled_points": int(Xl.shape[0]), "n_iter": 0}
        )
        if Xl.shape[0] < 2 or n_classes < 2:
            self._warn(
                "n_identity_fallback",
                1,
                f"{Xl.shape[0]} labelled points in {n_classes} classes: nothing for NCA to "
                "separate, using the identity metric",
            )
            self.fit_report_["converged"] = True
            self._set_metric(np.eye(d))
            return

        nca = NeighborhoodComponentsAnalysis(
            n_components=self.n_components,
            init=self.init,
            max_iter=int(self.max_iter),
            tol=float(self.tol),
            random_state=int(self.random_state),
        )
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ConvergenceWarning)
            nca.fit(Xl, y)
        converged = not any(issubclass(w.category, ConvergenceWarning) for w in caught)
        self.fit_report_.update({"n_iter": int(nca.n_iter_), "converged": converged})
        if not converged:
            log.info("%s: NCA stopped at max_iter = %d", self.name, self.max_iter)
        A = np.asarray(nca.components_, dtype=float)
        M = A.T @ A
        if not np.any(M):
            self._warn("n_zero_metric", 1, "NCA's map is zero: using the identity")
            M = np.eye(d)
        self._set_metric(M)
