"""Behaviour shared by all eight learners, and the closed-form ones checked by hand."""

import numpy as np
import pytest

from primsel.selection import (
    LEARNERS,
    GlobalMetricSelector,
    LocalMetricSelector,
    load_learner,
    make_learner,
    psd_factor,
    psd_project,
)
from primsel.selection.evaluation import adaptation_loss
from primsel.selection.nearfar import near_far_split


def _fast_params(name):
    # Few iterations keep the API tests fast; convergence is tested per learner elsewhere.
    return {"max_iter": 30} if name.startswith(("lmnn", "direct")) else {}


@pytest.mark.parametrize("name", sorted(LEARNERS))
def test_api_shapes_save_load_and_select_is_argmin(name, noisy_small, tmp_path):
    d = noisy_small
    sel = make_learner(name, **_fast_params(name)).fit(
        d["primitives"], d["train_X"], d["train_cost"]
    )
    D = sel.distances(d["test_X"])
    assert D.shape == (200, 5) and np.all(D >= 0)
    picked = sel.select(d["test_X"])
    assert picked.shape == (200,) and picked.dtype.kind == "i"
    np.testing.assert_array_equal(D[np.arange(200), picked], D.min(axis=1))
    top = sel.select_topk(d["test_X"], 3)
    assert top.shape == (200, 3)
    np.testing.assert_array_equal(top[:, 0], np.argmin(D, axis=1))
    sel.save(tmp_path / "m.npz")
    back = load_learner(tmp_path / "m.npz")
    assert type(back) is type(sel) and back.get_params() == sel.get_params()
    np.testing.assert_array_equal(back.distances(d["test_X"]), D)
    if isinstance(sel, GlobalMetricSelector):
        M = sel.M_
        assert np.linalg.eigvalsh(M).min() > -1e-9
        np.testing.assert_allclose(sel.L_.T @ sel.L_, M, atol=1e-9 * max(1, np.abs(M).max()))
    if isinstance(sel, LocalMetricSelector):
        assert sel.Ms_.shape == (5, 6, 6)
        assert min(np.linalg.eigvalsh(M).min() for M in sel.Ms_) > -1e-9


@pytest.mark.parametrize("name", sorted(LEARNERS))
def test_input_validation(name, noisy_small):
    d = noisy_small
    sel = make_learner(name, **_fast_params(name))
    with pytest.raises(RuntimeError, match="not fitted"):
        sel.select(d["test_X"])
    with pytest.raises(ValueError, match="cost must have shape"):
        sel.fit(d["primitives"], d["train_X"], d["train_cost"][:, :3])
    with pytest.raises(ValueError, match="features"):
        sel.fit(d["primitives"], d["train_X"][:, :2], d["train_cost"])
    sel.fit(d["primitives"], d["train_X"], d["train_cost"])
    with pytest.raises(ValueError, match="fitted on 6"):
        sel.select(d["test_X"][:, :4])
    X = d["test_X"].copy()
    X[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        sel.select(X)


def test_make_learner_unknown_name():
    with pytest.raises(ValueError, match="unknown learner 'lmnn'.*allowed"):
        make_learner("lmnn")


def test_psd_projection_is_psd_and_closest(rng):
    for _ in range(20):
        A = rng.normal(size=(5, 5))
        A = A + A.T
        P = psd_project(A)
        assert np.linalg.eigvalsh(P).min() >= -1e-12
        # Closest: no random PSD matrix is nearer in Frobenius norm.
        best = np.linalg.norm(A - P)
        for _ in range(50):
            B = rng.normal(size=(5, 3))
            Q = B @ B.T * rng.random()
            assert np.linalg.norm(A - Q) >= best - 1e-12
        # Small PSD perturbations of P are no nearer either (local optimality).
        for _ in range(50):
            v = rng.normal(size=5)
            Q = P + 1e-3 * np.outer(v, v)
            assert np.linalg.norm(A - Q) >= best - 1e-12
    psd = rng.normal(size=(4, 4))
    psd = psd @ psd.T
    np.testing.assert_allclose(psd_project(psd), psd, atol=1e-10)


def test_psd_factor_rank_and_zero():
    v = np.array([1.0, 2.0, 0.0])
    M = np.outer(v, v)
    L = psd_factor(M)
    assert L.shape == (1, 3)
    np.testing.assert_allclose(L.T @ L, M, atol=1e-12)
    assert psd_factor(np.zeros((3, 3))).shape == (1, 3)


def test_euclidean_selects_nearest_primitive(noisy_small):
    d = noisy_small
    sel = make_learner("euclidean").fit(d["primitives"], d["train_X"], d["train_cost"])
    np.testing.assert_array_equal(sel.M_, np.eye(6))
    brute = np.argmin(((d["test_X"][:, None] - d["primitives"][None]) ** 2).sum(-1), axis=1)
    np.testing.assert_array_equal(sel.select(d["test_X"]), brute)


def test_random_is_seeded_and_uniform(noisy_small):
    d = noisy_small
    a = make_learner("random", random_state=1).fit(d["primitives"], d["train_X"], d["train_cost"])
    b = make_learner("random", random_state=1).fit(d["primitives"], d["train_X"], d["train_cost"])
    c = make_learner("random", random_state=2).fit(d["primitives"], d["train_X"], d["train_cost"])
    np.testing.assert_array_equal(a.select(d["test_X"]), b.select(d["test_X"]))
    assert not np.array_equal(a.select(d["test_X"]), c.select(d["test_X"]))
    counts = np.bincount(a.select(np.zeros((5000, 6))), minlength=5)
    assert counts.min() > 900 and counts.max() < 1100


def test_covariance_metric_equals_regularised_inverse_by_hand(noisy_small):
    d = noisy_small
    P, X, C = d["primitives"], d["train_X"], d["train_cost"]
    sel = make_learner("covariance_local", reg=0.1).fit(P, X, C, eps=0.1)
    split = near_far_split(C, 0.1)
    for j in range(P.shape[0]):
        A = np.zeros((6, 6))
        pts = [X[i] for i in range(X.shape[0]) if split.near[i, j]]
        for x in pts:
            A += np.outer(x - P[j], x - P[j])
        A /= len(pts)
        np.testing.assert_allclose(sel.Ms_[j], np.linalg.inv(A + 0.1 * np.eye(6)), rtol=1e-9)


def test_kissme_is_difference_of_regularised_precisions(noisy_small):
    d = noisy_small
    P, X, C = d["primitives"], d["train_X"], d["train_cost"]
    split = near_far_split(C, 0.1)
    I6 = np.eye(6)
    A_all, B_all = np.zeros((6, 6)), np.zeros((6, 6))
    loc = make_learner("kissme_local").fit(P, X, C)
    for j in range(P.shape[0]):
        Vn = X[split.near[:, j]] - P[j]
        Vf = X[split.far[:, j]] - P[j]
        A_all += Vn.T @ Vn
        B_all += Vf.T @ Vf
        expect = psd_project(
            np.linalg.inv(Vn.T @ Vn / len(Vn) + 0.1 * I6)
            - np.linalg.inv(Vf.T @ Vf / len(Vf) + 0.1 * I6)
        )
        np.testing.assert_allclose(loc.Ms_[j], expect, atol=1e-9)
    glob = make_learner("kissme_global").fit(P, X, C)
    expect = psd_project(
        np.linalg.inv(A_all / split.near.sum() + 0.1 * I6)
        - np.linalg.inv(B_all / split.far.sum() + 0.1 * I6)
    )
    np.testing.assert_allclose(glob.M_, expect, atol=1e-9)


def test_kissme_and_covariance_ignore_a_noise_dimension(rng):
    # Cost depends on dimension 0 only; dimension 1 is wide noise.
    P = np.column_stack([np.linspace(0, 1, 6), rng.random(6) * 5])
    X = np.column_stack([rng.random(2000), rng.random(2000) * 5])
    C = np.abs(X[:, :1] - P[:, 0][None, :])
    Xt = np.column_stack([rng.random(500), rng.random(500) * 5])
    Ct = np.abs(Xt[:, :1] - P[:, 0][None, :])
    eucl = adaptation_loss(Ct, make_learner("euclidean").fit(P, X, C).select(Xt))["loss"]
    for name in ("kissme_global", "kissme_local", "covariance_local"):
        sel = make_learner(name).fit(P, X, C)
        Ms = [sel.M_] if hasattr(sel, "M_") else list(sel.Ms_)
        for M in Ms:
            assert M[1, 1] < 0.2 * M[0, 0], name
        assert adaptation_loss(Ct, sel.select(Xt))["loss"] < 0.5 * eucl, name


def test_degenerate_primitive_without_near_points_falls_back(noisy_small):
    d = noisy_small
    C = d["train_cost"].copy()
    C[:, 0] = C.max() + 1.0  # primitive 0 is never near any point
    for name in ("covariance_local", "kissme_local"):
        sel = make_learner(name).fit(d["primitives"], d["train_X"], C)
        assert sel.fit_report_["n_primitives_without_near"] == 1
        assert sel.fit_report_["n_primitives_fallback_identity"] >= 1
        assert sel.fit_report_["warnings"]
        assert np.isfinite(sel.distances(d["test_X"])).all()
    sel = make_learner("kissme_global").fit(d["primitives"], d["train_X"], np.full_like(C, 1.0))
    assert sel.fit_report_["n_fallback_identity"] >= 1  # no far edges at all
    assert np.isfinite(sel.distances(d["test_X"])).all()


def test_missing_edges_are_tolerated(noisy_small):
    d = noisy_small
    C = d["train_cost"].copy()
    C[np.random.default_rng(0).random(C.shape) < 0.8] = np.nan
    C[:5] = np.nan  # points without any edge
    for name in sorted(LEARNERS):
        sel = make_learner(name, **_fast_params(name)).fit(d["primitives"], d["train_X"], C)
        assert np.isfinite(sel.distances(d["test_X"])).all(), name


def test_every_public_name_of_the_package_resolves_to_its_modules_object():
    """The package's names are imported on first use: each one in ``__all__`` resolves,
    and each lazily imported one is the object of its own module."""
    import importlib

    import primsel.selection as package

    for name in package.__all__:
        value = getattr(package, name)
        module = package._LAZY.get(name)
        if module is not None:
            assert value is getattr(importlib.import_module(module), name), name
    assert set(package._LAZY) <= set(package.__all__)
    assert package.LEARNERS == {n: package.selector_class(n) for n in package.PAPER_LEARNERS}
