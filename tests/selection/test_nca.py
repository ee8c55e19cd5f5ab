"""scikit-learn's NCA as a selector (not from the paper)."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.selection import LEARNERS, EuclideanSelector, PrimitiveSelector, load_learner
from primsel.selection.evaluation import adaptation_loss
from primsel.selection.nca import NCASelector
from primsel.selection.registry import SELECTORS, make_selector


def _dim0_points(r, P, n: int, noise: float = 5.0):
    """Points and costs: the cost depends on feature 0 only (|x_0 - p_0|)."""
    X = np.column_stack([r.uniform(0.0, 1.0, n), r.uniform(-noise, noise, n)])
    return X, np.abs(X[:, :1] - P[None, :, 0])


@pytest.fixture(scope="module")
def dim0():
    """5 primitives spread along feature 0; feature 1 is wide noise that misleads Euclidean."""
    r = np.random.default_rng(0)
    P = np.column_stack([np.linspace(0.0, 1.0, 5), r.uniform(-5.0, 5.0, 5)])
    X, cost = _dim0_points(r, P, 400)
    T, T_cost = _dim0_points(r, P, 400)
    return P, X, cost, T, T_cost


def test_nca_beats_euclidean_and_drops_the_noise_dimension(dim0):
    P, X, cost, T, T_cost = dim0
    nca = NCASelector().fit(P, X, cost)
    euc = EuclideanSelector().fit(P, X, cost)
    loss_nca = adaptation_loss(T_cost, nca.select(T))["loss"]
    loss_euc = adaptation_loss(T_cost, euc.select(T))["loss"]
    assert loss_nca < 0.5 * loss_euc
    assert loss_nca < 0.02
    M = nca.M_
    assert M[1, 1] < 0.01 * M[0, 0]  # the noise dimension is down-weighted
    assert nca.fit_report_["n_classes"] == 5
    assert nca.fit_report_["n_iter"] >= 1


def test_nca_metric_is_psd_and_factored(dim0):
    P, X, cost, T, _ = dim0
    nca = NCASelector(n_components=1).fit(P, X, cost)
    M = nca.M_
    assert np.allclose(M, M.T)
    assert np.linalg.eigvalsh(M).min() >= -1e-12
    L = nca.L_
    assert np.allclose(L.T @ L, M)
    assert L.shape[0] == 1  # rank of A^T A with one component
    # selection is the nearest primitive in the mapped space (k-d tree == brute force)
    assert np.array_equal(nca.select(T), np.argmin(nca.distances(T), axis=1))


def test_nca_save_load_round_trip(dim0, tmp_path):
    P, X, cost, T, _ = dim0
    nca = NCASelector(max_iter=20, random_state=3).fit(P, X, cost)
    nca.save(tmp_path / "nca.npz")
    for loader in (load_learner, NCASelector.load, PrimitiveSelector.load):
        back = loader(tmp_path / "nca.npz")
        assert isinstance(back, NCASelector)
        assert back.get_params() == nca.get_params()
        assert np.array_equal(back.M_, nca.M_)
        assert np.array_equal(back.select(T), nca.select(T))
        assert back.fit_report_ == nca.fit_report_
    with pytest.raises(TypeError, match="not a EuclideanSelector"):
        EuclideanSelector.load(tmp_path / "nca.npz")


def test_nca_is_not_a_paper_learner():
    assert "nca_global" not in LEARNERS
    assert not SELECTORS["nca_global"].in_paper
    assert isinstance(make_selector("nca_global", max_iter=5), NCASelector)
    with pytest.raises(ValueError, match="unknown selector"):
        make_selector("lmnn_globl")


def test_nca_degenerate_inputs_do_not_crash():
    r = np.random.default_rng(5)
    P = r.random((4, 3))
    X = r.random((30, 3))
    cost = np.full((30, 4), np.nan)
    cost[:, 0] = 1.0
    cost[:, 1] = 2.0
    cost[0, 1] = 0.5  # primitive 1 is optimal for point 0 only: a one-member class
    cost[1, :] = np.nan  # a point without edges
    # primitives 2 and 3 have no edge at all: never optimal
    nca = NCASelector(max_iter=10).fit(P, X, cost)
    rep = nca.fit_report_
    assert rep["n_primitives_never_optimal"] == 2
    assert rep["n_singleton_classes"] == 1
    assert rep["n_unlabelled_points"] == rep["n_points_without_edges"] == 1
    assert rep["n_labelled_points"] == 29
    assert rep["n_classes"] == 2
    assert len(rep["warnings"]) == 3
    assert nca.select(X).shape == (30,)
    assert np.all(np.isfinite(nca.M_))


@pytest.mark.parametrize("n_points", [1, 30])
def test_nca_single_class_falls_back_to_identity(n_points):
    r = np.random.default_rng(6)
    P = r.random((3, 2))
    X = r.random((n_points, 2))
    cost = np.ones((n_points, 3))
    cost[:, 2] = 0.0  # every point prefers primitive 2
    nca = NCASelector().fit(P, X, cost)
    assert nca.fit_report_["n_identity_fallback"] == 1
    assert np.allclose(nca.M_, np.eye(2))


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"n_components": 3}, "exceeds the feature dimension"),
        ({"n_components": 0}, "n_components"),
        ({"max_iter": 0}, "max_iter"),
        ({"tol": -1.0}, "tol"),
        ({"init": "nope"}, "init"),
    ],
)
def test_nca_validates_parameters(dim0, params, match):
    P, X, cost, _, _ = dim0
    with pytest.raises(ValueError, match=match):
        NCASelector(**params).fit(P, X, cost)
