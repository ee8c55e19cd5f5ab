"""Direct adaptation-loss minimisation (global), the convex worst-impostor surrogate."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.selection import LEARNERS, load_learner
from primsel.selection.direct import DirectGlobalSelector, DirectObjective, direct_bruteforce
from selection.learner_data import noise_dim_data, synthetic


def random_psd(r, d, rank=None):
    A = r.standard_normal((rank or d, d))
    return A.T @ A / d


def hard_train_loss(P, X, cost, M):
    """(4) on the training points, selecting among each point's edges (nearest under M)."""
    D = np.einsum("nkd,de,nke->nk", X[:, None] - P[None], M, X[:, None] - P[None])
    D = np.where(np.isnan(cost), np.inf, D)
    c = np.where(np.isnan(cost), np.inf, cost)
    has = np.isfinite(c).any(1)
    sel = np.argmin(D, axis=1)
    gaps = c[np.arange(len(c)), sel] - c.min(1)
    return float(np.where(has, gaps, 0.0).sum() / len(c))


@pytest.mark.parametrize("keep", [None, 0.5])
def test_loss_and_gradient_equal_bruteforce(keep):
    for seed in range(4):
        P, X, cost = synthetic(seed, keep=keep)
        r = np.random.default_rng(seed)
        M = random_psd(r, P.shape[1]) + 0.1 * np.eye(P.shape[1])
        obj = DirectObjective(P, X, cost, margin=0.8, reg=0.05)
        f, G = obj(M)
        fb, Gb = direct_bruteforce(P, X, cost, M, margin=0.8, reg=0.05)
        assert f == pytest.approx(fb, rel=1e-12)
        np.testing.assert_allclose(G, Gb, rtol=1e-10, atol=1e-12 * np.abs(Gb).max())


def test_gradient_matches_finite_differences():
    r = np.random.default_rng(3)
    P, X, cost = synthetic(11, n=30, k=4, keep=0.8)
    M = random_psd(r, P.shape[1]) + 0.1 * np.eye(P.shape[1])
    obj = DirectObjective(P, X, cost, reg=0.01)
    # away from kinks: every active max is unique by a clear gap and no hinge sits at 0
    T = obj.terms(M)
    Ts = np.sort(np.where(obj.g > 0, T, -np.inf), axis=1)
    assert np.all((Ts[:, -1] - Ts[:, -2] > 1e-4) | ~np.isfinite(Ts[:, -2]))
    assert np.abs(Ts[:, -1]).min() > 1e-4
    f, G = obj(M)
    h = 1e-6
    for _ in range(5):
        E = r.standard_normal(M.shape)
        E = 0.5 * (E + E.T)
        fd = (obj(M + h * E)[0] - obj(M - h * E)[0]) / (2 * h)
        assert fd == pytest.approx(float((G * E).sum()), rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("margin", [0.3, 1.0, 2.0])
def test_surrogate_bounds_hard_loss_and_value_at_zero(margin):
    P, X, cost = synthetic(2, n=60, k=5, keep=0.7)
    obj = DirectObjective(P, X, cost, margin=margin)
    r = np.random.default_rng(0)
    for _ in range(20):
        M = random_psd(r, P.shape[1], rank=int(r.integers(1, P.shape[1] + 1)))
        assert obj(M)[0] >= margin * hard_train_loss(P, X, cost, M) - 1e-12
    # at M = 0: margin * mean over points of the largest gap among their edges
    gaps = np.where(np.isnan(cost), -np.inf, cost - np.nanmin(cost, axis=1, keepdims=True))
    expected = margin * np.maximum(gaps.max(1), 0.0).sum() / len(cost)
    assert obj(np.zeros_like(M))[0] == pytest.approx(expected, rel=1e-12)
    assert expected > 0


def test_surrogate_is_convex():
    P, X, cost = synthetic(4, n=50, k=5)
    obj = DirectObjective(P, X, cost, reg=0.01)
    r = np.random.default_rng(1)
    for _ in range(20):
        A, B = random_psd(r, P.shape[1]), random_psd(r, P.shape[1])
        t = r.random()
        assert obj(t * A + (1 - t) * B)[0] <= t * obj(A)[0] + (1 - t) * obj(B)[0] + 1e-12


def test_fitted_metric_is_psd_and_loss_decreases():
    P, X, cost = synthetic(5, n=200, k=5)
    sel = DirectGlobalSelector(max_iter=80).fit(P, X, cost)
    assert np.linalg.eigvalsh(sel.M_).min() > -1e-9
    rep = sel.fit_report_
    assert rep["final_loss"] < rep["initial_loss"]
    assert np.all(np.diff(rep["loss_trace"]) <= 0)
    np.testing.assert_allclose(sel.L_.T @ sel.L_, sel.M_, atol=1e-9)


def test_learns_to_ignore_noise_dimension():
    P, X, cost, T, test_cost = noise_dim_data(0)
    sel = DirectGlobalSelector().fit(P, X, cost)
    M = sel.M_
    assert M[1, 1] < 0.02 * M[0, 0]  # raw weight
    assert 25.0 * M[1, 1] < 0.1 * M[0, 0]  # scaled by the noise amplitude
    euclid = LEARNERS["euclidean"]().fit(P, X, cost)

    def loss(s):
        pick = s.select(T)
        return float(np.mean(test_cost[np.arange(len(T)), pick] - test_cost.min(1)))

    assert loss(sel) < 0.2 * loss(euclid)


def test_beats_euclidean_on_small_noisy_data():
    def loss(s, T, test_cost):
        pick = s.select(T)
        return float(np.mean(test_cost[np.arange(len(T)), pick] - test_cost.min(1)))

    for seed in range(3):
        P, XT, cost_all = synthetic(20 + seed, n=700, k=8)
        X, cost, T, test_cost = XT[:400], cost_all[:400], XT[400:], cost_all[400:]
        sel = DirectGlobalSelector().fit(P, X, cost)
        eu = LEARNERS["euclidean"]().fit(P, X, cost)
        assert loss(sel, T, test_cost) < loss(eu, T, test_cost)


def test_save_load_round_trip(tmp_path):
    P, X, cost = synthetic(6, n=80, k=4)
    sel = DirectGlobalSelector(margin=0.5, reg=1e-3, max_iter=40).fit(P, X, cost)
    sel.save(tmp_path / "d.npz")
    back = load_learner(tmp_path / "d.npz")
    assert isinstance(back, DirectGlobalSelector) and back.get_params() == sel.get_params()
    Q = synthetic(7, n=30, k=4)[1]
    np.testing.assert_array_equal(back.distances(Q), sel.distances(Q))
    np.testing.assert_array_equal(back.select(Q), sel.select(Q))


def test_missing_edges_only_existing_edges_matter():
    P, X, cost = synthetic(8, n=80, k=5, keep=0.4)
    a = DirectGlobalSelector(max_iter=40).fit(P, X, cost)
    # the value of a missing edge is never read; a point without edges changes nothing
    X2 = np.vstack([X, 50.0 * np.ones(X.shape[1])])
    cost2 = np.vstack([cost, np.full(cost.shape[1], np.nan)])
    b = DirectGlobalSelector(max_iter=40).fit(P, X2, cost2)
    # same loss up to the 1/n factor (n counts every training point)
    np.testing.assert_allclose(
        np.array(b.fit_report_["loss_trace"]) * (len(X) + 1),
        np.array(a.fit_report_["loss_trace"]) * len(X),
        rtol=1e-9,
    )
    np.testing.assert_allclose(b.M_, a.M_, rtol=1e-8, atol=1e-12)
    assert a.fit_report_["n_points_lt2_edges"] >= 1  # keep=0.4 of 5 edges leaves some


def test_degenerate_no_impostors_keeps_identity():
    P, X, cost = synthetic(9, n=20, k=3)
    cost[:, 1:] = np.nan  # one edge per point: nothing to compare
    sel = DirectGlobalSelector().fit(P, X, cost)
    assert sel.fit_report_["n_no_impostors"] == 1
    assert sel.fit_report_["n_points_lt2_edges"] == 20
    np.testing.assert_allclose(sel.M_, np.eye(P.shape[1]))


def test_degenerate_all_ties_keeps_identity():
    P, X, cost = synthetic(9, n=20, k=3)
    cost[:] = 1.0  # every primitive is as good as the best: no positive gap
    sel = DirectGlobalSelector().fit(P, X, cost)
    assert sel.fit_report_["n_no_impostors"] == 1
    np.testing.assert_allclose(sel.M_, np.eye(P.shape[1]))


def test_zero_gradient_at_start_is_recorded():
    # every margin already satisfied at M = I: zero subgradient, the identity is kept
    P = np.array([[0.0, 0.0], [10.0, 0.0]])
    X = np.array([[0.0, 0.0], [10.0, 0.0]])
    cost = np.array([[0.0, 5.0], [5.0, 0.0]])
    sel = DirectGlobalSelector().fit(P, X, cost)
    assert sel.fit_report_["n_zero_gradient_at_start"] == 1
    np.testing.assert_allclose(sel.M_, np.eye(2))


def test_invalid_params():
    P, X, cost = synthetic(0, n=20, k=3)
    with pytest.raises(ValueError, match="margin"):
        DirectGlobalSelector(margin=0.0).fit(P, X, cost)
    with pytest.raises(ValueError, match="reg"):
        DirectGlobalSelector(reg=-1.0).fit(P, X, cost)
