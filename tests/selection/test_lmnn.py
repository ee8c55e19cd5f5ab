"""LMNN global and local, and the shared PSD projected-gradient optimiser."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.selection import LEARNERS, load_learner
from primsel.selection.lmnn import (
    LMNNGlobalObjective,
    LMNNGlobalSelector,
    LMNNLocalObjective,
    LMNNLocalSelector,
    lmnn_global_bruteforce,
    lmnn_local_bruteforce,
)
from primsel.selection.nearfar import near_far_split
from primsel.selection.optim import minimize_psd, psd_project_stack
from selection.learner_data import noise_dim_data, synthetic


def adaptation_loss(sel, T, test_cost):
    s = sel.select(T)
    return float(np.mean(test_cost[np.arange(len(T)), s] - test_cost.min(1)))


def random_pd(r, d, shift=0.2):
    A = r.standard_normal((d, d))
    return A @ A.T / d + shift * np.eye(d)


def sym_direction(r, shape):
    E = r.standard_normal(shape)
    return 0.5 * (E + np.swapaxes(E, -1, -2))


# --------------------------------------------------------------------------- global


@pytest.mark.parametrize("normalize", ["pairs", "separate", "none"])
@pytest.mark.parametrize("keep", [None, 0.6])
def test_global_sorted_counts_equal_bruteforce(normalize, keep):
    for seed in range(3):
        P, X, cost = synthetic(seed, keep=keep)
        s = near_far_split(cost, 0.1)
        M = random_pd(np.random.default_rng(seed), P.shape[1])
        obj = LMNNGlobalObjective(P, X, s.near, s.far, mu=0.3, margin=0.7, normalize=normalize)
        f, G = obj(M)
        fb, Gb = lmnn_global_bruteforce(
            P, X, s.near, s.far, M, mu=0.3, margin=0.7, normalize=normalize
        )
        assert f == pytest.approx(fb, rel=1e-12)
        np.testing.assert_allclose(G, Gb, rtol=1e-10, atol=1e-12 * np.abs(Gb).max())
        assert obj.n_trip == int((s.near.sum(0) * s.far.sum(0)).sum())


def _global_hinges(P, X, near, far, M, margin):
    h = []
    for j in range(P.shape[0]):
        dn = [(X[i] - P[j]) @ M @ (X[i] - P[j]) for i in np.flatnonzero(near[:, j])]
        dl = [(X[i] - P[j]) @ M @ (X[i] - P[j]) for i in np.flatnonzero(far[:, j])]
        h += [margin + a - b for a in dn for b in dl]
    return np.array(h)


def test_global_gradient_matches_finite_differences():
    r = np.random.default_rng(0)
    P, X, cost = synthetic(5, n=30, k=3, keep=0.8)
    s = near_far_split(cost, 0.1)
    M = random_pd(r, P.shape[1])
    # away from the hinge kinks: the loss is affine near M, so central differences are exact
    assert np.abs(_global_hinges(P, X, s.near, s.far, M, 1.0)).min() > 1e-4
    obj = LMNNGlobalObjective(P, X, s.near, s.far)
    f, G = obj(M)
    h = 1e-6
    for _ in range(5):
        E = sym_direction(r, M.shape)
        fd = (obj(M + h * E)[0] - obj(M - h * E)[0]) / (2 * h)
        assert fd == pytest.approx(float((G * E).sum()), rel=1e-6, abs=1e-9)


# --------------------------------------------------------------------------- local


@pytest.mark.parametrize("normalize", ["pairs", "separate", "none"])
@pytest.mark.parametrize("keep", [None, 0.6])
def test_local_loss_equals_bruteforce(normalize, keep):
    for seed in range(3):
        P, X, cost = synthetic(seed, keep=keep)
        k, d = P.shape
        s = near_far_split(cost, 0.1)
        r = np.random.default_rng(seed)
        Ms = np.stack([random_pd(r, d) for _ in range(k)])
        obj = LMNNLocalObjective(P, X, s.near, s.far, mu=0.4, margin=0.5, normalize=normalize)
        f, G = obj(Ms)
        fb, Gb = lmnn_local_bruteforce(
            P, X, s.near, s.far, Ms, mu=0.4, margin=0.5, normalize=normalize
        )
        assert f == pytest.approx(fb, rel=1e-12)
        np.testing.assert_allclose(G, Gb, rtol=1e-10, atol=1e-12 * np.abs(Gb).max())


def test_local_gradient_matches_finite_differences():
    r = np.random.default_rng(1)
    P, X, cost = synthetic(7, n=30, k=3, keep=0.8)
    k, d = P.shape
    s = near_far_split(cost, 0.1)
    Ms = np.stack([random_pd(r, d) for _ in range(k)])
    hinges = []
    for i in range(X.shape[0]):
        for j in np.flatnonzero(s.near[i]):
            for l_ in np.flatnonzero(s.far[i]):
                vj, vl = X[i] - P[j], X[i] - P[l_]
                hinges.append(1.0 + vj @ Ms[j] @ vj - vl @ Ms[l_] @ vl)
    assert len(hinges) > 10 and np.abs(hinges).min() > 1e-4
    obj = LMNNLocalObjective(P, X, s.near, s.far)
    f, G = obj(Ms)
    h = 1e-6
    for _ in range(5):
        E = sym_direction(r, Ms.shape)
        fd = (obj(Ms + h * E)[0] - obj(Ms - h * E)[0]) / (2 * h)
        assert fd == pytest.approx(float((G * E).sum()), rel=1e-6, abs=1e-9)


# --------------------------------------------------------------------------- fitting


@pytest.mark.parametrize("cls", [LMNNGlobalSelector, LMNNLocalSelector])
def test_fitted_metrics_are_psd_and_learn(cls):
    P, X, cost = synthetic(3, n=200, k=5)
    sel = cls(max_iter=60).fit(P, X, cost)
    Ms = sel.M_[None] if cls.kind == "global" else sel.Ms_
    assert np.linalg.eigvalsh(Ms).min() > -1e-9
    rep = sel.fit_report_
    assert rep["n_iter"] > 0 and rep["final_loss"] < rep["initial_loss"]
    assert np.all(np.diff(rep["loss_trace"]) <= 0)  # monotone: rejected steps are undone


@pytest.mark.parametrize("cls", [LMNNGlobalSelector, LMNNLocalSelector])
def test_learns_to_ignore_noise_dimension(cls):
    P, X, cost, T, test_cost = noise_dim_data(0)
    sel = cls().fit(P, X, cost)
    Ms = sel.M_[None] if cls.kind == "global" else sel.Ms_
    # weight on the noise dimension relative to the relevant one, raw and scaled by the
    # noise variance (amplitude 5); the local metrics of primitives with few near points
    # are less determined, so the local check is on the median
    ratio = Ms[:, 1, 1] / Ms[:, 0, 0]
    assert np.median(ratio) < 0.02
    assert np.median(25.0 * ratio) < (0.25 if cls.kind == "global" else 0.1)
    euclid = LEARNERS["euclidean"]().fit(P, X, cost)
    assert adaptation_loss(sel, T, test_cost) < 0.5 * adaptation_loss(euclid, T, test_cost)


@pytest.mark.parametrize("cls", [LMNNGlobalSelector, LMNNLocalSelector])
def test_save_load_round_trip(cls, tmp_path):
    P, X, cost = synthetic(4, n=80, k=4)
    sel = cls(mu=0.4, max_iter=30).fit(P, X, cost)
    sel.save(tmp_path / "m.npz")
    back = load_learner(tmp_path / "m.npz")
    assert type(back) is cls and back.get_params() == sel.get_params()
    Q = synthetic(9, n=50, k=4)[1]
    np.testing.assert_array_equal(back.distances(Q), sel.distances(Q))
    np.testing.assert_array_equal(back.select(Q), sel.select(Q))


@pytest.mark.parametrize("cls", [LMNNGlobalSelector, LMNNLocalSelector])
def test_missing_edges_only_existing_edges_matter(cls):
    P, X, cost = synthetic(2, n=80, k=4, keep=0.5)
    a = cls(max_iter=40).fit(P, X, cost)
    # a point without edges, with wild features, changes nothing
    X2 = np.vstack([X, 100.0 * np.ones(X.shape[1])])
    cost2 = np.vstack([cost, np.full(cost.shape[1], np.nan)])
    b = cls(max_iter=40).fit(P, X2, cost2)
    np.testing.assert_allclose(b.distances(X), a.distances(X), rtol=1e-10)
    assert b.fit_report_["n_points_without_edges"] == a.fit_report_["n_points_without_edges"] + 1


def test_degenerate_primitive_without_near_points():
    P, X, cost = synthetic(6, n=60, k=4)
    cost[:, 0] = cost.max() + 1.0  # primitive 0 is never within eps of the best
    for cls in (LMNNGlobalSelector, LMNNLocalSelector):
        sel = cls(max_iter=30).fit(P, X, cost)
        key = {"global": "n_primitives_without_triplets", "local": "n_primitives_pushed_only"}
        key = key[cls.kind]
        assert sel.fit_report_[key] == 1
        assert any("no near points" in w for w in sel.fit_report_["warnings"])
        assert np.isfinite(sel.distances(X)).all()


def test_degenerate_primitive_without_far_points_is_frozen_local():
    P, X, cost = synthetic(8, n=60, k=4, keep=0.7)
    cost[:, 1] = np.where(np.isnan(cost[:, 1]), np.nan, 0.0)  # best (near) wherever it exists
    sel = LMNNLocalSelector(max_iter=30).fit(P, X, cost)
    assert sel.fit_report_["n_primitives_frozen_identity"] == 1
    np.testing.assert_array_equal(sel.Ms_[1], np.eye(P.shape[1]))


def test_degenerate_no_triplets_keeps_identity():
    P, X, cost = synthetic(1, n=30, k=3)
    cost[:, 1:] = np.nan  # one edge per point: all near, nothing far
    for cls in (LMNNGlobalSelector, LMNNLocalSelector):
        sel = cls().fit(P, X, cost)
        assert sel.fit_report_["n_no_triplets"] == 1
        Ms = sel.M_[None] if cls.kind == "global" else sel.Ms_
        np.testing.assert_allclose(Ms, np.broadcast_to(np.eye(P.shape[1]), Ms.shape))


def test_degenerate_zero_gradient_at_start():
    # near points sit on their primitive (zero pull) and far points are beyond the margin
    P = np.array([[0.0, 0.0], [10.0, 0.0]])
    X = np.array([[0.0, 0.0], [10.0, 0.0]])
    cost = np.array([[0.0, 5.0], [5.0, 0.0]])
    sel = LMNNGlobalSelector().fit(P, X, cost)
    assert sel.fit_report_["n_zero_gradient_at_start"] == 1
    np.testing.assert_allclose(sel.M_, np.eye(2))


def test_all_edges_missing_for_everything():
    P, X, cost = synthetic(1, n=10, k=3)
    cost[:] = np.nan
    for cls in (LMNNGlobalSelector, LMNNLocalSelector):
        sel = cls().fit(P, X, cost)
        assert sel.fit_report_["n_no_triplets"] == 1


def test_invalid_params():
    P, X, cost = synthetic(0, n=20, k=3)
    with pytest.raises(ValueError, match="mu"):
        LMNNGlobalSelector(mu=1.5).fit(P, X, cost)
    with pytest.raises(ValueError, match="normalize"):
        LMNNLocalSelector(normalize="bogus").fit(P, X, cost)


# --------------------------------------------------------------------------- optimiser


def test_optimiser_finds_psd_projection_of_a_quadratic():
    r = np.random.default_rng(0)
    A = sym_direction(r, (5, 5))

    def fun(M):
        return float(((M - A) ** 2).sum()), 2.0 * (M - A)

    res = minimize_psd(fun, np.eye(5), lr=0.5, max_iter=500, tol=1e-12)
    target = psd_project_stack(A)
    np.testing.assert_allclose(res.M, target, atol=1e-5)
    assert res.n_iter > 0 and res.trace[-1] <= res.trace[0]


def test_optimiser_stack_and_mask():
    r = np.random.default_rng(1)
    A = sym_direction(r, (3, 4, 4))

    def fun(Ms):
        return float(((Ms - A) ** 2).sum()), 2.0 * (Ms - A)

    mask = np.array([True, False, True])
    res = minimize_psd(
        fun, np.broadcast_to(np.eye(4), (3, 4, 4)), lr=0.5, max_iter=500, tol=1e-12, grad_mask=mask
    )
    np.testing.assert_allclose(res.M[[0, 2]], psd_project_stack(A[[0, 2]]), atol=1e-5)
    np.testing.assert_array_equal(res.M[1], np.eye(4))


def test_psd_project_stack_matches_eigen_clipping():
    from primsel.selection.base import psd_project

    r = np.random.default_rng(2)
    for d in (3, 40):  # small-d and partial-eigendecomposition branches
        A = sym_direction(r, (4, d, d))
        A[0] = random_pd(r, d)  # already PD: returned as is
        B = psd_project_stack(A)
        for j in range(4):
            np.testing.assert_allclose(B[j], psd_project(A[j]), atol=1e-10)
        assert np.linalg.eigvalsh(B).min() > -1e-9
