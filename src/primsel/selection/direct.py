"""Direct adaptation-loss minimisation, global metric (paper section IV).

As printed, eq. (17) sums the negative part of min_j d_M(p_j, x) - d_M(y*, x); that is 0 at
M = 0, so M = 0 is a (useless) global minimiser.  We minimise instead a margin- and
cost-weighted convex surrogate of the adaptation loss (4) against the worst impostor (see
:class:`DirectGlobalSelector`).
"""

from __future__ import annotations

import numpy as np

from primsel.selection.base import GlobalMetricSelector
from primsel.selection.optim import EdgeGeometry, minimize_psd


class DirectObjective:
    """Loss and subgradient of the cost-weighted worst-impostor hinge (class doc)."""

    def __init__(self, P, X, cost, margin=1.0, reg=0.0):
        n, k = cost.shape
        self.n = n
        self.margin, self.reg = float(margin), float(reg)
        has = ~np.isnan(cost)
        c = np.where(has, cost, np.inf)
        ystar = np.argmin(c, axis=1)
        cstar = c[np.arange(n), ystar]
        with np.errstate(invalid="ignore"):
            gap = c - cstar[:, None]  # inf where no edge, nan for points without edges
        imp = has & (gap > 0)
        rows = np.flatnonzero(imp.any(axis=1))
        self.rows = rows
        self.n_points_without_impostor = int(n - len(rows))
        self.n_points_lt2_edges = int((has.sum(1) < 2).sum())
        e = max(int(imp[rows].sum(1).max(initial=0)), 1)
        nr = len(rows)
        # padded (nr, e) impostor slots: primitive index and gap (gap 0 on padding)
        self.jimp = np.zeros((nr, e), dtype=np.int64)
        self.g = np.zeros((nr, e))
        r_idx, j_idx = np.nonzero(imp[rows])
        off = np.concatenate([[0], np.cumsum(np.bincount(r_idx, minlength=nr))])
        slot = np.arange(len(r_idx)) - off[r_idx]
        self.jimp[r_idx, slot] = j_idx
        self.g[r_idx, slot] = gap[rows[r_idx], j_idx]
        self.jy = ystar[rows]
        self.geom = EdgeGeometry(P, X)
        self.shape = (n, k)

    def terms(self, M):
        """(nr, e) weighted hinges g_j (margin + d(y*, x) - d(p_j, x)); 0 on padding.

        Parameters
        ----------
        M : (d, d) ndarray
            The metric.

        Returns
        -------
        (nr, e) float ndarray
            One row per point with an impostor (``self.rows``), one column per impostor
            slot; the hinge argument before the max with 0 (can be negative).
        """
        D = self.geom.distances(M)[self.rows]
        r = np.arange(len(self.rows))
        dy = D[r, self.jy]
        di = D[r[:, None], self.jimp]
        return self.g * (self.margin + dy[:, None] - di)

    def __call__(self, M):
        reg_loss = self.reg * float((M * M).sum())
        nr = len(self.rows)
        if nr == 0:
            return reg_loss, 2.0 * self.reg * M
        T = self.terms(M)
        r = np.arange(nr)
        a = np.argmax(T, axis=1)
        tmax = T[r, a]
        on = tmax > 0
        loss = float(tmax[on].sum()) / self.n + reg_loss
        ga = self.g[r, a] * on / self.n
        W = np.zeros(self.shape)
        W[self.rows, self.jy] += ga
        W[self.rows, self.jimp[r, a]] -= ga  # an impostor is never y*, no collision
        return loss, self.geom.outer_sum(W) + 2.0 * self.reg * M


def direct_bruteforce(P, X, cost, M, margin=1.0, reg=0.0):
    """Reference: the surrogate loss and subgradient point by point (tests).

    Parameters
    ----------
    P : (k, d) ndarray
        Primitive features.
    X : (n, d) ndarray
        Training problem features.
    cost : (n, k) ndarray
        Costs, NaN where the edge is missing.
    M : (d, d) ndarray
        The metric.
    margin, reg : float
        As in :class:`DirectGlobalSelector`.

    Returns
    -------
    loss : float
        The surrogate loss of :class:`DirectGlobalSelector` at ``M``.
    grad : (d, d) ndarray
        A subgradient (that of the first worst impostor on ties).
    """
    n = X.shape[0]
    loss = 0.0
    G = np.zeros_like(M)
    for i in range(n):
        js = np.flatnonzero(~np.isnan(cost[i]))
        if len(js) < 2:
            continue
        ys = js[np.argmin(cost[i, js])]
        cs = cost[i, ys]
        vy = X[i] - P[ys]
        best, bj = 0.0, None
        for j in js:
            g = cost[i, j] - cs
            if g <= 0:
                continue
            vj = X[i] - P[j]
            t = g * (margin + vy @ M @ vy - vj @ M @ vj)
            if t > best:
                best, bj = t, j
        if bj is not None:
            loss += best
            vj = X[i] - P[bj]
            g = cost[i, bj] - cs
            G += g * (np.outer(vy, vy) - np.outer(vj, vj))
    return loss / n + reg * (M * M).sum(), G / n + 2 * reg * M


class DirectGlobalSelector(GlobalMetricSelector):
    """Global metric minimising a convex surrogate of the adaptation loss (4).

    Objective (exact)::

        loss(M) = (1/n) sum_x max(0, max_{j in I(x)} g_j(x) [margin + d_M(y*(x), x)
                                                              - d_M(p_j, x)])
                  + reg ||M||_F^2

    over PSD M, by projected gradient descent from M = I, where n is the number of
    training points, d_M(p, x) = (x - p)^T M (x - p), E(x) the primitives with an edge to x
    (non-NaN cost), y*(x) = argmin_{j in E(x)} c(j, x) the best of them, c*(x) its cost,
    g_j(x) = c(j, x) - c*(x) the cost gap and I(x) = {j in E(x) : g_j(x) > 0} the possible
    impostors.  Points with fewer than two edges or no positive gap contribute 0.

    Properties: each summand is a maximum of affine functions of M, so the loss is convex
    (strictly, with reg > 0).  At M = 0 it equals margin * (1/n) sum_x max_j g_j(x) (the
    mean largest gap), not 0, so the degenerate minimiser of the printed eq. (17) is gone.
    Upper bound: let j^(x) be any nearest primitive of x under M among E(x) (selection
    restricted to the point's edges; any tie-breaking) and L_hard(M) = (1/n) sum_x
    g_{j^(x)}(x), the training adaptation loss (4) (exactly (4) when no edge is missing).
    If g_{j^} > 0 then j^ is in I(x) and d_M(y*, x) >= d_M(p_{j^}, x), so that summand is
    >= g_{j^} * margin; hence loss(M) >= margin * L_hard(M) for every PSD M, i.e. loss is an
    upper bound of (4) for margin >= 1 and loss / margin is one for any margin > 0.

    Compared with eq. (17): the worst impostor is the one with the largest gap-weighted
    margin violation (for a correctly scaled M, the nearest primitive among those that cost
    more than y*), and each violation is weighted by what choosing it would cost.
    """

    name = "direct_global"

    def __init__(
        self,
        margin: float = 1.0,
        reg: float = 0.0,
        lr: float = 0.1,
        max_iter: int = 200,
        tol: float = 1e-5,
    ):
        self.margin = margin
        self.reg = reg
        self.lr = lr
        self.max_iter = max_iter
        self.tol = tol

    def _fit(self, P, X, cost, split) -> None:
        if not self.margin > 0:
            raise ValueError(f"margin must be > 0, got {self.margin}")
        if not self.reg >= 0:
            raise ValueError(f"reg must be >= 0, got {self.reg}")
        if not self.lr > 0:
            raise ValueError(f"lr must be > 0, got {self.lr}")
        d = P.shape[1]
        obj = DirectObjective(P, X, cost, self.margin, self.reg)
        self.fit_report_["n_points_with_impostors"] = int(len(obj.rows))
        self._warn(
            "n_points_lt2_edges",
            obj.n_points_lt2_edges,
            f"{obj.n_points_lt2_edges} training point(s) have fewer than 2 edges and "
            "do not enter the loss",
        )
        if len(obj.rows) == 0:
            self._warn(
                "n_no_impostors",
                1,
                "no point has an edge costlier than its best "
                "one: nothing to learn, the metric stays the identity",
            )
            self._set_metric(np.eye(d))
            return
        res = minimize_psd(
            obj, np.eye(d), lr=self.lr, max_iter=int(self.max_iter), tol=self.tol, name=self.name
        )
        self.fit_report_.update(res.report())
        if res.zero_grad_at_start:
            self._warn(
                "n_zero_gradient_at_start",
                1,
                "zero gradient at the identity: the metric stays the identity",
            )
        self._set_metric(res.M)
        if np.allclose(self.M_, 0.0):
            self._warn("n_zero_metric", 1, "the learned metric is zero: using the identity")
            self._set_metric(np.eye(d))
