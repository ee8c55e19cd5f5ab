"""LMNN metric learning for primitive selection, global (eq. 15) and local (paper III.G).

Notation: T_j (near) and Tbar_j (far) are the near/far sets of primitive p_j (only existing
training edges enter them), d_M(p, x) = (x - p)^T M (x - p), [z]_+ = max(z, 0).

Global, eq. (15)::

    loss(M) = a (1 - mu) sum_j sum_{i in T_j} d_M(p_j, x_i)
            + b mu sum_j sum_{i in T_j} sum_{l in Tbar_j} [margin + d_M(p_j, x_i) - d_M(p_j, x_l)]_+

minimised over PSD M by projected gradient descent from M = I.  The factors (a, b) are set
by ``normalize``, with N_pull = sum_j |T_j| (near pairs) and N_trip = sum_j |T_j| |Tbar_j|
(triplets):

* ``"pairs"`` (default): a = b = 1 / N_pull.  A common constant: the minimiser is exactly
  that of the printed eq. (15), and the loss is "per near pair" so its value (the reported
  trace) does not grow with the data.  (The optimiser normalises its first step by the
  gradient norm and its stopping rule is relative, so step sizes and tolerances do not
  depend on the data size either way.)
* ``"separate"``: a = 1 / N_pull, b = 1 / N_trip (mean pull vs mean hinge).  This reweights
  mu by N_trip / N_pull (~ the mean |Tbar_j|, ~900 on the Noisy baseline): mu = 0.5 then
  gives the pull term ~900x more weight than in eq. (15), which shrinks the metric and
  roughly doubles the Noisy test loss (0.068 vs 0.033 over seeds in our runs); mu ~ 0.97
  recovers eq. (15)'s behaviour.  Offered for experiments only.
* ``"none"``: a = b = 1, the printed sums.

Local (the coupled multi-metric form consistent with the classifier (8); the printed eq.
(16) measures the impostor x_l with M^l about p_j, which matches no classifier)::

    loss(M^1..M^k) = a (1 - mu) sum_x sum_{j : x in T_j} d_{M^j}(p_j, x)
                   + b mu sum_x sum_{j : x in T_j} sum_{l : x in Tbar_l}
                         [margin + d_{M^j}(p_j, x) - d_{M^l}(p_l, x)]_+

with the same (a, b) choices, N_pull the number of near edges and
N_trip = sum_x |near(x)| |far(x)| (default a = b = 1 / N_pull): a point near
p_j and far from p_l should be closer to p_j under p_j's metric than to p_l under p_l's
metric, by a margin; that is exactly what selection by (8) needs.  All M^j are trained
jointly by projected gradient descent on the stack, from M^j = I.  Per point the triplets
are (its near primitives) x (its far primitives), vectorised over points as padded
(n, a, b) arrays; distances and gradients per primitive over its edges only.

Degenerate cases (recorded in ``fit_report_``, logged): a primitive without near or without
far points (contributes no triplets; in the local form a primitive without far points
would have only its pull term and collapse to M^j = 0, i.e. be selected everywhere, so its
metric is frozen at the identity); no triplets at all, or a zero gradient at the start
(keep the identity); a global metric that ends at zero (fall back to the identity), a
local M^j that ends at zero (fall back to the mean of the other learned M^l, which has
their scale).
"""

from __future__ import annotations

import numpy as np

from primsel.selection.base import GlobalMetricSelector, LocalMetricSelector
from primsel.selection.optim import EdgeGeometry, minimize_psd

NORMALIZE = ("pairs", "separate", "none")


def _normalisers(normalize: str, n_pull: int, n_trip: int) -> tuple[float, float]:
    """Factors (a, b) of the pull and hinge sums for each ``normalize`` choice."""
    if normalize == "pairs":
        return 1.0 / max(n_pull, 1), 1.0 / max(n_pull, 1)
    if normalize == "separate":
        return 1.0 / max(n_pull, 1), 1.0 / max(n_trip, 1)
    if normalize == "none":
        return 1.0, 1.0
    raise ValueError(f"normalize must be one of {NORMALIZE}, got {normalize!r}")


# --------------------------------------------------------------------------- global


class LMNNGlobalObjective:
    """Exact loss and subgradient of the global LMNN loss (15), by sorted counts."""

    def __init__(self, P, X, near, far, mu=0.5, margin=1.0, normalize="pairs"):
        k = P.shape[0]
        self.mu, self.margin = float(mu), float(margin)
        jn, in_ = np.nonzero(near.T)  # primitive-major order
        jf, if_ = np.nonzero(far.T)
        self.n_near_j = np.bincount(jn, minlength=k)
        self.n_far_j = np.bincount(jf, minlength=k)
        self.near_off = np.concatenate([[0], np.cumsum(self.n_near_j)])
        self.far_off = np.concatenate([[0], np.cumsum(self.n_far_j)])
        self.n_pull = int(self.n_near_j.sum())
        self.n_trip = int((self.n_near_j * self.n_far_j).sum())
        self.geom = EdgeGeometry(P, X)
        self.k = k
        self.jn, self.jf = jn, jf
        self.flat_n = in_ * k + jn  # into the raveled (n, k) distance matrix
        self.flat_f = if_ * k + jf
        self.n_far = len(jf)
        self.a, self.b = _normalisers(normalize, self.n_pull, self.n_trip)

    def __call__(self, M):
        """Loss and subgradient; one sort of all far distances, grouped by primitive.

        Sorting the keys j * big + d_l (big > every distance + margin) sorts the far
        distances of each primitive in their own block; the near queries j * big + margin
        + d_i then fall in their primitive's block, so a single searchsorted gives every
        c_i, and a histogram of the c_i per primitive gives every n_l.
        """
        mu, m, k = self.mu, self.margin, self.k
        D = self.geom.distances(M).reshape(-1)
        dn, df = D[self.flat_n], D[self.flat_f]
        jn, jf = self.jn, self.jf
        big = max(dn.max(initial=0.0), df.max(initial=0.0)) + m + 1.0
        order = np.argsort(jf * big + df)
        fs = df[order]  # jf is grouped ascending, so jf[order] == jf
        pos = np.searchsorted(jf * big + fs, jn * big + (m + dn), side="left")
        start = self.far_off[jn]
        cnt = pos - start  # c_i: far l of p_j with d_l < margin + d_i
        pref = np.concatenate([[0.0], np.cumsum(fs)])
        hinge = float(np.sum(cnt * (m + dn) - (pref[pos] - pref[start])))
        # n_l for the far point at sorted rank r in block j: #near i of j with c_i > r
        hist = np.bincount(pos + jn, minlength=self.n_far + k)
        C = np.concatenate([[0], np.cumsum(hist)])  # C[t] = #{bins < t}
        base = self.far_off[jf] + jf
        rank = np.arange(self.n_far) - self.far_off[jf]
        n_le = C[base + rank + 1] - C[base]
        cntf = np.empty(self.n_far)
        cntf[order] = self.n_near_j[jf] - n_le
        W = np.zeros(self.geom.X.shape[0] * k)
        W[self.flat_n] = (1.0 - mu) * self.a + mu * self.b * cnt
        W[self.flat_f] = -mu * self.b * cntf
        loss = (1.0 - mu) * self.a * float(dn.sum()) + mu * self.b * hinge
        return loss, self.geom.outer_sum(W.reshape(-1, k))


def lmnn_global_bruteforce(P, X, near, far, M, mu=0.5, margin=1.0, normalize="pairs"):
    """Reference: the global loss and subgradient by enumerating every triplet (tests).

    Parameters
    ----------
    P : (k, d) ndarray
        Primitive features.
    X : (n, d) ndarray
        Training problem features.
    near, far : (n, k) bool ndarray
        The near/far masks of :class:`~primsel.selection.nearfar.NearFarSplit`.
    M : (d, d) ndarray
        The metric.
    mu, margin, normalize
        As in :class:`LMNNGlobalSelector`.

    Returns
    -------
    loss : float
        The global loss (15) with the ``normalize`` factors.
    grad : (d, d) ndarray
        Its subgradient (hinges active where strictly positive).
    """
    k = P.shape[0]
    loss_pull = loss_h = 0.0
    G_pull = np.zeros_like(M)
    G_h = np.zeros_like(M)
    n_pull = n_trip = 0
    for j in range(k):
        for i in np.flatnonzero(near[:, j]):
            vi = X[i] - P[j]
            di = vi @ M @ vi
            loss_pull += di
            G_pull += np.outer(vi, vi)
            n_pull += 1
            for l_ in np.flatnonzero(far[:, j]):
                vl = X[l_] - P[j]
                h = margin + di - vl @ M @ vl
                n_trip += 1
                if h > 0:
                    loss_h += h
                    G_h += np.outer(vi, vi) - np.outer(vl, vl)
    a, b = _normalisers(normalize, n_pull, n_trip)
    return ((1 - mu) * a * loss_pull + mu * b * loss_h, (1 - mu) * a * G_pull + mu * b * G_h)


class _LMNNBase:
    def _check_params(self):
        if not 0.0 <= self.mu <= 1.0:
            raise ValueError(f"mu must be in [0, 1], got {self.mu}")
        if not self.margin > 0:
            raise ValueError(f"margin must be > 0, got {self.margin}")
        if not self.lr > 0:
            raise ValueError(f"lr must be > 0, got {self.lr}")
        _normalisers(self.normalize, 1, 1)
        if int(self.max_iter) < 0:
            raise ValueError(f"max_iter must be >= 0, got {self.max_iter}")

    def _record(self, res):
        self.fit_report_.update(res.report())
        if res.zero_grad_at_start:
            self._warn(
                "n_zero_gradient_at_start",
                1,
                "zero gradient at the identity: the metric stays the identity",
            )


class LMNNGlobalSelector(_LMNNBase, GlobalMetricSelector):
    """Global LMNN (eq. 15) by projected gradient descent from M = I; see the module doc.

    loss(M) = a (1-mu) sum_j sum_{i in T_j} d_M(p_j,x_i)
              + b mu sum_j sum_{i in T_j} sum_{l in Tbar_j} [margin + d_M(p_j,x_i)
              - d_M(p_j,x_l)]_+
    normalize="pairs" (default): a = b = 1/N_pull (same minimiser as eq. 15);
    "separate": a = 1/N_pull, b = 1/N_trip; "none": a = b = 1.
    """

    name = "lmnn_global"

    def __init__(
        self,
        mu: float = 0.5,
        margin: float = 1.0,
        lr: float = 0.1,
        max_iter: int = 200,
        tol: float = 1e-5,
        normalize: str = "pairs",
    ):
        self.mu = mu
        self.margin = margin
        self.lr = lr
        self.max_iter = max_iter
        self.tol = tol
        self.normalize = normalize

    def _fit(self, P, X, cost, split) -> None:
        self._check_params()
        d = P.shape[1]
        obj = LMNNGlobalObjective(P, X, split.near, split.far, self.mu, self.margin, self.normalize)
        k = P.shape[0]
        no_near = int((obj.n_near_j == 0).sum())
        no_far = int(((obj.n_far_j == 0) & (obj.n_near_j > 0)).sum())
        self._warn(
            "n_primitives_without_triplets",
            no_near + no_far,
            f"{no_near} of {k} primitive(s) have no near points and {no_far} no far "
            "points: they contribute no triplets",
        )
        if obj.n_trip == 0:
            self._warn(
                "n_no_triplets", 1, "no (near, far) triplets at all: the metric stays the identity"
            )
            self._set_metric(np.eye(d))
            return
        res = minimize_psd(
            obj, np.eye(d), lr=self.lr, max_iter=int(self.max_iter), tol=self.tol, name=self.name
        )
        self._record(res)
        self._set_metric(res.M)
        if np.allclose(self.M_, 0.0):
            self._warn("n_zero_metric", 1, "the learned metric is zero: using the identity")
            self._set_metric(np.eye(d))


# --------------------------------------------------------------------------- local


def _pad_by_row(rows, values, keep):
    """Padded (n', e) array of ``values`` grouped by ``rows``, for the rows with keep set.

    Returns the padded values (0 on padding) and the validity mask.
    """
    sel = keep[rows]
    rows, values = rows[sel], values[sel]
    order = np.argsort(rows, kind="stable")
    rows, values = rows[order], values[order]
    kept = np.flatnonzero(keep)
    r = np.searchsorted(kept, rows)  # compact row index
    cnt = np.bincount(r, minlength=len(kept))
    off = np.concatenate([[0], np.cumsum(cnt)])
    slot = np.arange(len(r)) - off[r]
    e = max(int(cnt.max(initial=0)), 1)
    out = np.zeros((len(kept), e), dtype=values.dtype)
    ok = np.zeros((len(kept), e), dtype=bool)
    out[r, slot] = values
    ok[r, slot] = True
    return out, ok


class LMNNLocalObjective:
    """Loss and subgradient of the coupled local LMNN loss over the stack M (k, d, d).

    Edges are held twice: per primitive, padded (k, L, d) for the distances and the
    gradient (batched matrix products); per point with triplets, as padded slots of its
    near and of its far edges (indices into the per-primitive layout), so the triplets of
    all points are one (n', a, b) array.
    """

    def __init__(self, P, X, near, far, mu=0.5, margin=1.0, normalize="pairs"):
        k, d = P.shape
        n = X.shape[0]
        self.k, self.d = k, d
        self.mu, self.margin = float(mu), float(margin)
        edge = near | far
        je, ie = np.nonzero(edge.T)  # primitive-major
        cnt_j = np.bincount(je, minlength=k)
        off = np.concatenate([[0], np.cumsum(cnt_j)])
        rank = np.arange(len(je)) - off[je]  # slot within the primitive
        L = max(int(cnt_j.max(initial=0)), 1)
        self.Vp = np.zeros((k, L, d))
        self.Vp[je, rank] = X[ie] - P[je]
        self.flat = je * L + rank  # index of each edge in the flattened (k*L) layout
        is_near = near[ie, je]
        # per point with triplets: padded slots of its near and of its far edges
        n_near_i = np.bincount(ie[is_near], minlength=n)
        n_far_i = np.bincount(ie[~is_near], minlength=n)
        keep = (n_near_i > 0) & (n_far_i > 0)
        self.n_trip = int((n_near_i * n_far_i).sum())
        self.tn_idx, self.tn_ok = _pad_by_row(ie[is_near], self.flat[is_near], keep)
        self.tf_idx, self.tf_ok = _pad_by_row(ie[~is_near], self.flat[~is_near], keep)
        self.pull_idx = self.flat[is_near]
        self.n_pull = int(is_near.sum())
        self.n_near_j = near.sum(0)
        self.n_far_j = far.sum(0)
        self.a, self.b = _normalisers(normalize, self.n_pull, self.n_trip)
        self._L = L

    def distances(self, Ms):
        """(k*L,) flattened edge distances under the stack Ms.

        Parameters
        ----------
        Ms : (k, d, d) ndarray
            One metric per primitive.

        Returns
        -------
        (k * L,) float ndarray
            d_{M^j}(p_j, x) of every edge in the padded per-primitive layout (L = most
            edges of one primitive); 0 on padding. ``self.flat`` indexes the real edges.
        """
        return np.einsum("kld,kld->kl", self.Vp @ Ms, self.Vp).reshape(-1)

    def __call__(self, Ms):
        mu, m = self.mu, self.margin
        D = self.distances(Ms)
        w = np.zeros(D.shape[0])
        w[self.pull_idx] = (1.0 - mu) * self.a  # each edge once
        loss = (1.0 - mu) * self.a * float(D[self.pull_idx].sum())
        if self.tn_idx.shape[0]:
            Dn = np.where(self.tn_ok, D[self.tn_idx], -np.inf)  # (n', a) near slots
            Df = np.where(self.tf_ok, D[self.tf_idx], np.inf)  # (n', b) far slots
            H = m + Dn[:, :, None] - Df[:, None, :]  # padding gives -inf: inactive
            act = H > 0
            loss += mu * self.b * float(H[act].sum())
            size = w.shape[0]
            # each real edge sits in one slot; padded slots point at edge 0 with weight 0
            w += np.bincount(
                self.tn_idx.reshape(-1), weights=act.sum(2).reshape(-1), minlength=size
            ) * (mu * self.b)
            w -= np.bincount(
                self.tf_idx.reshape(-1), weights=act.sum(1).reshape(-1), minlength=size
            ) * (mu * self.b)
        W = w.reshape(self.k, self._L)
        G = np.transpose(self.Vp * W[:, :, None], (0, 2, 1)) @ self.Vp
        return loss, 0.5 * (G + np.transpose(G, (0, 2, 1)))


def lmnn_local_bruteforce(P, X, near, far, Ms, mu=0.5, margin=1.0, normalize="pairs"):
    """Reference: the local loss and subgradient by enumerating every triplet (tests).

    Parameters
    ----------
    P : (k, d) ndarray
        Primitive features.
    X : (n, d) ndarray
        Training problem features.
    near, far : (n, k) bool ndarray
        The near/far masks of :class:`~primsel.selection.nearfar.NearFarSplit`.
    Ms : (k, d, d) ndarray
        One metric per primitive.
    mu, margin, normalize
        As in :class:`LMNNLocalSelector`.

    Returns
    -------
    loss : float
        The coupled local loss with the ``normalize`` factors.
    grad : (k, d, d) ndarray
        Its subgradient with respect to each M^j.
    """
    n, k = near.shape
    lp = lh = 0.0
    Gp = np.zeros_like(Ms)
    Gh = np.zeros_like(Ms)
    n_pull = n_trip = 0
    for i in range(n):
        for j in np.flatnonzero(near[i]):
            vj = X[i] - P[j]
            dj = vj @ Ms[j] @ vj
            lp += dj
            Gp[j] += np.outer(vj, vj)
            n_pull += 1
            for l_ in np.flatnonzero(far[i]):
                vl = X[i] - P[l_]
                h = margin + dj - vl @ Ms[l_] @ vl
                n_trip += 1
                if h > 0:
                    lh += h
                    Gh[j] += np.outer(vj, vj)
                    Gh[l_] -= np.outer(vl, vl)
    a, b = _normalisers(normalize, n_pull, n_trip)
    return (1 - mu) * a * lp + mu * b * lh, (1 - mu) * a * Gp + mu * b * Gh


class LMNNLocalSelector(_LMNNBase, LocalMetricSelector):
    """Local LMNN, coupled multi-metric form, all M^j jointly from M^j = I (module doc).

    loss = a (1-mu) sum_x sum_{j: x in T_j} d_{M^j}(p_j,x)
           + b mu sum_x sum_{j: x in T_j} sum_{l: x in Tbar_l}
             [margin + d_{M^j}(p_j,x) - d_{M^l}(p_l,x)]_+
    (a, b) as for the global learner (default a = b = 1/N_pull, N_pull = near edges).
    """

    name = "lmnn_local"

    def __init__(
        self,
        mu: float = 0.5,
        margin: float = 1.0,
        lr: float = 0.1,
        max_iter: int = 150,
        tol: float = 1e-5,
        normalize: str = "pairs",
    ):
        self.mu = mu
        self.margin = margin
        self.lr = lr
        self.max_iter = max_iter
        self.tol = tol
        self.normalize = normalize

    def _fit(self, P, X, cost, split) -> None:
        self._check_params()
        k, d = P.shape
        eye = np.broadcast_to(np.eye(d), (k, d, d)).copy()
        obj = LMNNLocalObjective(P, X, split.near, split.far, self.mu, self.margin, self.normalize)
        no_near = int((obj.n_near_j == 0).sum())
        no_far = obj.n_far_j == 0
        self._warn(
            "n_primitives_pushed_only",
            no_near,
            f"{no_near} of {k} primitive(s) have no near points (only pushed away)",
        )
        self._warn(
            "n_primitives_frozen_identity",
            int(no_far.sum()),
            f"{int(no_far.sum())} of {k} primitive(s) have no far points: their "
            "metric would collapse to 0; frozen at the identity",
        )
        if obj.n_trip == 0:
            self._warn(
                "n_no_triplets", 1, "no (near, far) triplets at all: all metrics stay the identity"
            )
            self.Ms_ = eye
            return
        res = minimize_psd(
            obj,
            eye,
            lr=self.lr,
            max_iter=int(self.max_iter),
            tol=self.tol,
            grad_mask=~no_far,
            name=self.name,
        )
        self._record(res)
        Ms = res.M
        zero = np.array([np.allclose(Mj, 0.0) for Mj in Ms])
        # a zero M^j would make p_j the nearest primitive of every problem under (8); it
        # takes the mean of the other learned metrics (same scale), or the identity
        fallback = Ms[~zero].mean(0) if (~zero).any() else np.eye(d)
        Ms[zero] = fallback
        self._warn(
            "n_zero_metric",
            int(zero.sum()),
            f"{int(zero.sum())} learned metric(s) are zero: using the mean of the "
            "other learned metrics",
        )
        self.Ms_ = Ms
