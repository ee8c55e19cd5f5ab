"""Covariance (local) and KISSME (global and local) metrics (paper III.E, III.F).

Covariance: A_j = mean over near points of (x - p_j)(x - p_j)^T, M^j = (A_j + lambda I)^-1.
KISSME: M = (A + lambda I)^-1 - (B + lambda I)^-1 projected on the PSD cone, with B the
same second moment over far points.  The printed eq. (11), |T_j| A_j - |T-bar_j| B_j,
drops the inverses; the text and the KISSME paper take the difference of precision
matrices, and so do we (README, "Reading the paper").  Global KISSME pools the near and
far differences of all primitives.

A primitive without near points (or without far points) has no second moment to
estimate: its A_j (B_j) falls back to the identity, which is counted in ``fit_report_``.
"""

from __future__ import annotations

import numpy as np

from primsel.selection.base import GlobalMetricSelector, LocalMetricSelector, psd_project


def second_moments(P: np.ndarray, X: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per primitive j: sum over masked points of (x - p_j)(x - p_j)^T, and the count.

    Parameters
    ----------
    P : (k, d) ndarray
        Primitive features.
    X : (n, d) ndarray
        Training problem features.
    mask : (n, k) bool ndarray
        Which points enter primitive j's sum (e.g. ``split.near``).

    Returns
    -------
    S : (k, d, d) float ndarray
        Unnormalised second moments (zero for a primitive without masked points).
    counts : (k,) int ndarray
        Number of masked points per primitive.
    """
    k, d = P.shape
    S = np.zeros((k, d, d))
    counts = mask.sum(axis=0)
    for j in range(k):
        V = X[mask[:, j]] - P[j]
        S[j] = V.T @ V
    return S, counts


def _mean_moments(S, counts):
    """Per-primitive means; identity where a primitive has no points (returned mask)."""
    d = S.shape[1]
    empty = counts == 0
    A = np.where(empty[:, None, None], np.eye(d), S / np.maximum(counts, 1)[:, None, None])
    return A, empty


def _inv_reg(A: np.ndarray, reg: float) -> np.ndarray:
    d = A.shape[-1]
    # A + reg I is symmetric positive definite for reg > 0; solve rather than invert.
    return np.linalg.solve(A + reg * np.eye(d), np.broadcast_to(np.eye(d), A.shape))


class CovarianceLocalSelector(LocalMetricSelector):
    """Local metric sphering the near points of each primitive: M^j = (A_j + reg I)^-1."""

    name = "covariance_local"

    def __init__(self, reg: float = 0.1):
        self.reg = reg

    def _fit(self, P, X, cost, split) -> None:
        if not self.reg > 0:
            raise ValueError(f"reg must be > 0, got {self.reg}")
        S, counts = second_moments(P, X, split.near)
        A, empty = _mean_moments(S, counts)
        self._warn(
            "n_primitives_fallback_identity",
            int(empty.sum()),
            f"{int(empty.sum())} primitive(s) without near points use the identity covariance",
        )
        self.Ms_ = _inv_reg(A, self.reg)
        self.Ms_ = 0.5 * (self.Ms_ + np.transpose(self.Ms_, (0, 2, 1)))


class KISSMELocalSelector(LocalMetricSelector):
    """Local KISSME: M^j = PSD[(A_j + reg I)^-1 - (B_j + reg I)^-1]."""

    name = "kissme_local"

    def __init__(self, reg: float = 0.1):
        self.reg = reg

    def _fit(self, P, X, cost, split) -> None:
        if not self.reg > 0:
            raise ValueError(f"reg must be > 0, got {self.reg}")
        Sn, cn = second_moments(P, X, split.near)
        Sf, cf = second_moments(P, X, split.far)
        A, empty_near = _mean_moments(Sn, cn)
        B, empty_far = _mean_moments(Sf, cf)
        self._warn(
            "n_primitives_fallback_identity",
            int((empty_near | empty_far).sum()),
            f"{int(empty_near.sum())} primitive(s) without near and {int(empty_far.sum())} "
            "without far points use the identity for the missing second moment",
        )
        near_precision = _inv_reg(A, self.reg)
        Ms = np.stack([psd_project(M) for M in near_precision - _inv_reg(B, self.reg)])
        # A zero metric would make p_j the nearest primitive of every problem; such a
        # primitive keeps its covariance metric instead.
        zero = np.array([np.allclose(M, 0.0) for M in Ms])
        Ms[zero] = near_precision[zero]
        self.Ms_ = Ms
        self._warn(
            "n_primitives_zero_metric",
            int(zero.sum()),
            f"{int(zero.sum())} primitive metric(s) projected to zero (far points no wider "
            "than near); they use the covariance metric (A_j + reg I)^-1",
        )


class KISSMEGlobalSelector(GlobalMetricSelector):
    """Global KISSME, pooling near and far differences over all primitives."""

    name = "kissme_global"

    def __init__(self, reg: float = 0.1):
        self.reg = reg

    def _fit(self, P, X, cost, split) -> None:
        if not self.reg > 0:
            raise ValueError(f"reg must be > 0, got {self.reg}")
        d = P.shape[1]
        Sn, cn = second_moments(P, X, split.near)
        Sf, cf = second_moments(P, X, split.far)
        n_near, n_far = int(cn.sum()), int(cf.sum())
        A = Sn.sum(0) / n_near if n_near else np.eye(d)
        B = Sf.sum(0) / n_far if n_far else np.eye(d)
        self._warn(
            "n_fallback_identity",
            int(n_near == 0) + int(n_far == 0),
            "no near or no far edges at all: the missing second moment is the identity",
        )
        M = _inv_reg(A, self.reg) - _inv_reg(B, self.reg)
        self._set_metric(M)
        if np.allclose(self.M_, 0.0):
            self._warn("n_zero_metric", 1, "the metric projected to zero; using the identity")
            self._set_metric(np.eye(d))
