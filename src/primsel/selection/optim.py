"""Projected gradient descent on the cone of PSD matrices (one matrix or a stack of k).

Used by the LMNN (global and local) and the direct adaptation-loss learners.  The
objective is given as ``fun(M) -> (loss, grad)`` with ``M`` of shape (d, d) or (k, d, d);
``grad`` is a (sub)gradient of the same shape.

Step-size rule (no line search, one objective evaluation per iteration):

* the first trial step moves ``M`` by ``lr * ||M0||_F`` (Frobenius, over the whole stack):
  ``step = lr * ||M0||_F / ||G0||_F``, so ``lr`` does not depend on the data size or the
  scale of the loss;
* a trial ``M' = Proj_PSD(M - step * G)`` that does not increase the loss is accepted and the
  step grows by ``grow`` (1.05); one that increases it is rejected and the step is multiplied
  by ``shrink`` (0.5).  The current iterate is therefore always the best one seen;
* stop after ``max_iter`` evaluations, or when the decrease of the loss over the last
  ``window`` accepted iterations is below ``tol * window * |loss(M0)|`` (a windowed
  "relative improvement < tol", robust to one short step after a rejection; relative to
  the initial loss so that a loss that decays geometrically to 0 on separable data also
  stops), or when the step has shrunk by 1e-12 (a kink that no step along the subgradient
  improves).

Progress is logged every ``log_every`` iterations on the logger ``primsel.selection.optim``
(INFO), so workflow job logs show the learner's epochs.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh, lapack

log = logging.getLogger(__name__)

# from this dimension on, a partial eigendecomposition (negative part only) is cheaper
_PARTIAL_EIGH_MIN_D = 32


def psd_project_stack(M: np.ndarray) -> np.ndarray:
    """Project a (d, d) matrix or a (k, d, d) stack onto the PSD cone, matrix by matrix.

    A symmetric matrix that is already positive definite is its own projection; this is
    checked with a Cholesky factorisation (about 20x cheaper than an eigendecomposition for
    d = 100), and only the others are eigendecomposed and have their negative eigenvalues
    clipped.

    Parameters
    ----------
    M : (d, d) or (k, d, d) array_like
        Matrix or stack; only the symmetric part of each matrix is used.

    Returns
    -------
    float ndarray
        Same shape as ``M``: the symmetric PSD projection of each matrix.
    """
    M = np.asarray(M, dtype=float)
    single = M.ndim == 2
    S = M[None] if single else M
    S = 0.5 * (S + np.transpose(S, (0, 2, 1)))
    out = S.copy()
    bad = []
    for j in range(S.shape[0]):
        _, info = lapack.dpotrf(S[j], lower=1, clean=0, overwrite_a=0)
        if info != 0:
            bad.append(j)
    if bad and S.shape[-1] >= _PARTIAL_EIGH_MIN_D:
        # large d: only the negative eigenpairs (MRRR), M - V_- diag(w_-) V_-^T
        for j in bad:
            w, V = eigh(S[j], subset_by_value=(-np.inf, 0.0), driver="evr", check_finite=False)
            out[j] = S[j] - (V * w) @ V.T
            out[j] = 0.5 * (out[j] + out[j].T)
    elif bad:
        w, V = np.linalg.eigh(S[bad])
        w = np.clip(w, 0.0, None)
        out[bad] = (V * w[:, None, :]) @ np.transpose(V, (0, 2, 1))
    return out[0] if single else out


@dataclass
class OptResult:
    """Outcome of :func:`minimize_psd`."""

    M: np.ndarray
    loss: float
    n_iter: int  # objective evaluations after the initial one (accepted + rejected)
    n_accepted: int
    trace: list[float] = field(default_factory=list)  # loss after each accepted step
    reason: str = ""  # why it stopped
    zero_grad_at_start: bool = False
    seconds: float = 0.0

    def report(self) -> dict:
        """JSON-ready summary for ``fit_report_`` (the wall time rounded to 0.1 ms)."""
        return {
            "n_iter": self.n_iter,
            "n_accepted": self.n_accepted,
            "final_loss": float(self.loss),
            "initial_loss": float(self.trace[0]) if self.trace else float(self.loss),
            "stop_reason": self.reason,
            "optim_seconds": round(self.seconds, 4),
            "loss_trace": [float(v) for v in self.trace],
        }


def minimize_psd(
    fun: Callable[[np.ndarray], tuple[float, np.ndarray]],
    M0: np.ndarray,
    *,
    lr: float = 0.1,
    max_iter: int = 200,
    tol: float = 1e-5,
    window: int = 10,
    grow: float = 1.05,
    shrink: float = 0.5,
    grad_mask: np.ndarray | None = None,
    log_every: int = 50,
    name: str = "psd-gd",
) -> OptResult:
    """Minimise ``fun`` over PSD matrices (or stacks of them) from ``M0``; see the module doc.

    Parameters
    ----------
    fun : callable
        ``fun(M) -> (loss, grad)``, ``grad`` a (sub)gradient with the shape of ``M``.
    M0 : (d, d) or (k, d, d) ndarray
        Start; projected on the PSD cone first.
    lr : float
        First trial step as a fraction of ``||M0||_F`` (1 if ``M0`` is zero).
    max_iter : int
        Maximum number of objective evaluations after the initial one.
    tol : float
        Relative-improvement threshold over ``window`` accepted iterations.
    window : int
        Number of accepted iterations the improvement is measured over.
    grow, shrink : float
        Step factors after an accepted and after a rejected trial.
    grad_mask : (k,) bool array_like, optional
        For a stack: matrices with False are frozen at ``M0`` (their gradient is zeroed).
    log_every : int
        Log progress every this many iterations (0: never).
    name : str
        Prefix of the log messages.

    Returns
    -------
    OptResult
        The best iterate, its loss, the iteration counts, the loss trace, the stop
        reason and the wall time.

    Raises
    ------
    FloatingPointError
        If the loss or gradient at the start is not finite.
    """
    t0 = time.perf_counter()
    M = psd_project_stack(M0)
    f, G = fun(M)
    f = float(f)
    if grad_mask is not None:
        G = G * np.asarray(grad_mask, dtype=float)[:, None, None]
    trace = [f]
    gnorm = float(np.linalg.norm(G))
    if not np.isfinite(f) or not np.isfinite(gnorm):
        raise FloatingPointError(f"{name}: non-finite loss or gradient at the start")
    if gnorm == 0.0:
        log.info("%s: zero gradient at the start (loss %.6g); keeping M0", name, f)
        return OptResult(
            M, f, 0, 0, trace, "zero gradient at start", True, time.perf_counter() - t0
        )
    scale_f = max(abs(f), 1e-300)  # improvements are measured relative to the start
    scale = float(np.linalg.norm(M)) or 1.0
    step = lr * scale / gnorm
    step_min = step * 1e-12
    n_iter = n_acc = 0
    reason = "max_iter"
    log.info("%s: start loss %.6g, |grad| %.3g, step %.3g", name, f, gnorm, step)
    while n_iter < max_iter:
        n_iter += 1
        M_new = psd_project_stack(M - step * G)
        f_new, G_new = fun(M_new)
        f_new = float(f_new)
        if np.isfinite(f_new) and f_new <= f:
            M, f, G = M_new, f_new, G_new
            if grad_mask is not None:
                G = G * np.asarray(grad_mask, dtype=float)[:, None, None]
            n_acc += 1
            trace.append(f)
            step *= grow
            if float(np.linalg.norm(G)) == 0.0:
                reason = "zero gradient"
                break
            if len(trace) > window:
                ref = trace[-1 - window]
                if ref - f <= tol * window * scale_f:
                    reason = "converged (relative improvement < tol)"
                    break
        else:
            step *= shrink
            if step < step_min:
                reason = "step underflow"
                break
        if log_every and n_iter % log_every == 0:
            log.info("%s: iter %d loss %.6g step %.3g (accepted %d)", name, n_iter, f, step, n_acc)
    seconds = time.perf_counter() - t0
    log.info(
        "%s: stopped after %d iterations (%d accepted, %s), loss %.6g, %.2f s",
        name,
        n_iter,
        n_acc,
        reason,
        f,
        seconds,
    )
    return OptResult(M, f, n_iter, n_acc, trace, reason, False, seconds)


class EdgeGeometry:
    """Squared distances and outer-product sums over the edges (x_i, p_j) for one metric M.

    With W the dense (n, k) edge weights (0 off the edge set),
    ``sum_ij W_ij (x_i - p_j)(x_i - p_j)^T = X^T diag(W 1) X - X^T W P - P^T W^T X
    + P^T diag(W^T 1) P`` and ``d_M(p_j, x_i) = x_i^T M x_i - 2 x_i^T M p_j + p_j^T M p_j``,
    so a distance evaluation or a gradient costs O(n d (d + k)) instead of O(E d^2) for E
    edges (10x less for complete edges, 5-10x for the motion shape).
    """

    def __init__(self, P: np.ndarray, X: np.ndarray):
        self.P = np.ascontiguousarray(P, dtype=float)
        self.X = np.ascontiguousarray(X, dtype=float)

    def distances(self, M: np.ndarray) -> np.ndarray:
        """(n, k) squared distances under M (clipped at 0 against round-off).

        Parameters
        ----------
        M : (d, d) ndarray
            The metric.

        Returns
        -------
        (n, k) float ndarray
            d_M(p_j, x_i) for every (point, primitive) pair, edge or not.
        """
        XM = self.X @ M
        PM = self.P @ M
        D = (
            np.einsum("nd,nd->n", XM, self.X)[:, None]
            - 2.0 * XM @ self.P.T
            + np.einsum("kd,kd->k", PM, self.P)[None, :]
        )
        return np.maximum(D, 0.0)

    def outer_sum(self, W: np.ndarray) -> np.ndarray:
        """sum_ij W_ij (x_i - p_j)(x_i - p_j)^T for dense (n, k) weights W (symmetric).

        Parameters
        ----------
        W : (n, k) ndarray
            Edge weights, 0 off the edge set.

        Returns
        -------
        (d, d) float ndarray
            The weighted outer-product sum, symmetrised.
        """
        X, P = self.X, self.P
        XtWP = X.T @ (W @ P)
        G = (X.T * W.sum(1)) @ X + (P.T * W.sum(0)) @ P - XtWP - XtWP.T
        return 0.5 * (G + G.T)
