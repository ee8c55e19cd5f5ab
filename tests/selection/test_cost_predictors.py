"""The cost-predicting selectors (not from the paper): constant choice, ridge and boosted
trees per primitive, and one boosted-tree model over (problem, primitive) pairs."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from sklearn.ensemble import HistGradientBoostingRegressor
from sklearn.linear_model import RidgeCV
from threadpoolctl import threadpool_limits

from primsel.selection import load_learner
from primsel.selection.cost_predictors import (
    BoostedCostSelector,
    ConstantSelector,
    PairwiseCostSelector,
    RidgeCostSelector,
)
from primsel.selection.registry import SELECTORS, make_selector

NAN = np.nan


def test_constant_picks_the_lowest_mean_over_the_edges_only():
    P = np.zeros((3, 2))
    X = np.zeros((4, 2))
    # means over the known edges: p0 (0.5 + 0.7) / 2 = 0.6, p1 0.4 (one edge), p2 no edge
    cost = np.array([[0.5, NAN, NAN], [0.7, 0.4, NAN], [NAN, NAN, NAN], [NAN, NAN, NAN]])
    sel = ConstantSelector().fit(P, X, cost)
    np.testing.assert_array_equal(sel.select(np.ones((5, 2))), [1] * 5)
    assert sel.mean_cost_[0] == pytest.approx(0.6)
    assert sel.mean_cost_[2] == np.inf
    assert sel.fit_report_["n_primitives_without_edges"] == 1


def test_constant_without_any_edge_falls_back_to_the_first_primitive():
    sel = ConstantSelector().fit(np.zeros((3, 1)), np.zeros((2, 1)), np.full((2, 3), NAN))
    np.testing.assert_array_equal(sel.select(np.zeros((2, 1))), [0, 0])
    assert sel.fit_report_["n_no_edges_at_all"] == 1


def test_constant_is_the_argmin_of_the_nan_aware_column_means(rng):
    cost = rng.random((30, 6))
    cost[rng.random(cost.shape) < 0.6] = NAN
    cost[:, 4] = NAN  # one primitive without edges
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the empty column's mean is NaN
        means = np.nanmean(cost, axis=0)
    sel = ConstantSelector().fit(np.zeros((6, 2)), np.zeros((30, 2)), cost)
    best = np.argmin(np.where(np.isnan(means), np.inf, means))
    np.testing.assert_array_equal(sel.select(rng.normal(size=(7, 2))), [best] * 7)
    known = ~np.isnan(means)
    np.testing.assert_allclose(sel.mean_cost_[known], means[known])


def _linear_costs(rng, n, k=4, d=3):
    """Costs exactly linear in the features, so the true best primitive is known."""
    A, b = rng.normal(size=(k, d)), rng.normal(size=k)
    X = rng.normal(size=(n, d))
    return X, X @ A.T + b + 50.0  # costs must be >= 0; a shared offset keeps the argmin


def test_ridge_finds_the_best_primitive_of_linear_costs(rng):
    X, cost = _linear_costs(rng, 400)
    keep = rng.random(cost.shape) < 0.5  # half of the edges
    sel = RidgeCostSelector().fit(np.zeros((4, 3)), X, np.where(keep, cost, NAN))
    X_test, cost_test = _linear_costs(np.random.default_rng(12345), 300)
    truth = np.argmin(cost_test, axis=1)
    assert np.mean(sel.select(X_test) == truth) > 0.95
    assert "n_constant_fallback" not in sel.fit_report_


def test_ridge_equals_ridgecv_fitted_per_column(rng):
    X, cost = _linear_costs(rng, 80)
    cost += rng.normal(scale=0.5, size=cost.shape)  # noise, so the penalty matters
    cost[rng.random(cost.shape) < 0.4] = NAN
    alphas = (0.01, 1.0, 100.0)
    sel = RidgeCostSelector(alphas=alphas).fit(np.zeros((4, 3)), X, cost)
    X_test = rng.normal(size=(25, 3))
    D = sel.distances(X_test)
    for j in range(4):
        rows = ~np.isnan(cost[:, j])
        model = RidgeCV(alphas=alphas).fit(X[rows], cost[rows, j])
        np.testing.assert_allclose(D[:, j], model.predict(X_test), rtol=1e-10, atol=1e-10)
        assert sel.alpha_[j] == model.alpha_


def test_ridge_with_few_edges_predicts_the_constant_and_counts_it(rng):
    X, cost = _linear_costs(rng, 50)
    cost[3:, 2] = NAN  # primitive 2 keeps 3 edges
    cost[:, 3] = NAN  # primitive 3 has none
    sel = RidgeCostSelector(min_edges=5).fit(np.zeros((4, 3)), X, cost)
    assert sel.fit_report_["n_constant_fallback"] == 2
    D = sel.distances(rng.normal(size=(6, 3)))
    np.testing.assert_allclose(D[:, 2], np.mean(cost[:3, 2]))
    np.testing.assert_allclose(D[:, 3], np.nanmean(cost))


def test_save_load_round_trip_and_registry(rng, tmp_path):
    X, cost = _linear_costs(rng, 60)
    for name in ("constant", "cost_ridge", "cost_boosted", "cost_pairwise"):
        assert not SELECTORS[name].in_paper
        sel = make_selector(name).fit(np.zeros((4, 3)), X, cost)
        sel.save(tmp_path / f"{name}.npz")
        again = load_learner(tmp_path / f"{name}.npz")
        np.testing.assert_array_equal(again.distances(X), sel.distances(X))


@pytest.mark.parametrize("params", [{"alphas": ()}, {"alphas": (-1.0,)}, {"min_edges": 0}])
def test_ridge_rejects_bad_parameters(rng, params):
    X, cost = _linear_costs(rng, 20)
    with pytest.raises(ValueError):
        RidgeCostSelector(**params).fit(np.zeros((4, 3)), X, cost)


# --------------------------------------------------------------------------- boosted trees

HGB = dict(
    max_iter=100,
    learning_rate=0.1,
    max_leaf_nodes=31,
    min_samples_leaf=20,
    l2_regularization=0.0,
    early_stopping=False,
    random_state=0,
)


def _reference_predict(X, y, X_test):
    """A directly fitted regressor's predictions (one OpenMP thread: fast on a busy machine)."""
    with threadpool_limits(limits=1, user_api="openmp"):
        return HistGradientBoostingRegressor(**HGB).fit(X, y).predict(X_test)


def _step_costs(rng, n):
    """Each primitive's cost is a step in one feature (trees fit it closely); feature 2 is noise.

    Best primitive: 2 where x1 < 0.5, else 0 where x0 < 0.5, else 1 (margins of 0.1).
    """
    X = rng.random((n, 3))
    a, b = X[:, 0] >= 0.5, X[:, 1] >= 0.5
    cost = np.column_stack([0.3 + 1.0 * a, 0.4 + 1.0 * ~a, 0.2 + 1.0 * b, 0.5 + 1.0 * ~b])
    return X, cost


def _boosted_fit(rng, **params):
    X, cost = _step_costs(rng, 400)
    cost[rng.random(cost.shape) < 0.5] = NAN  # half of the edges
    return X, cost, BoostedCostSelector(**params).fit(np.zeros((4, 3)), X, cost)


def test_boosted_picks_the_best_primitive_of_step_costs(rng):
    _, _, sel = _boosted_fit(rng)
    X_test, cost_test = _step_costs(np.random.default_rng(777), 300)
    assert np.mean(sel.select(X_test) == np.argmin(cost_test, axis=1)) > 0.95
    assert "n_constant_fallback" not in sel.fit_report_


def test_boosted_equals_a_regressor_fitted_per_column(rng):
    X, cost, sel = _boosted_fit(rng)
    X_test = rng.random((50, 3))
    D = sel.distances(X_test)
    for j in range(4):
        rows = ~np.isnan(cost[:, j])
        expect = _reference_predict(X[rows], cost[rows, j], X_test)
        np.testing.assert_allclose(D[:, j], expect, rtol=1e-12, atol=1e-12)


def test_boosted_with_few_edges_predicts_the_constant_and_counts_it(rng):
    X, cost = _step_costs(rng, 60)
    cost[3:, 2] = NAN  # primitive 2 keeps 3 edges
    cost[:, 3] = NAN  # primitive 3 has none
    sel = BoostedCostSelector(min_edges=5).fit(np.zeros((4, 3)), X, cost)
    assert sel.fit_report_["n_constant_fallback"] == 2
    D = sel.distances(rng.random((6, 3)))
    np.testing.assert_allclose(D[:, 2], np.mean(cost[:3, 2]))
    np.testing.assert_allclose(D[:, 3], np.nanmean(cost))


def test_boosted_is_deterministic_and_survives_save_load(rng, tmp_path):
    X, cost = _step_costs(rng, 200)
    X_test = rng.random((40, 3))
    one = BoostedCostSelector().fit(np.zeros((4, 3)), X, cost)
    two = BoostedCostSelector().fit(np.zeros((4, 3)), X, cost)
    np.testing.assert_array_equal(one.distances(X_test), two.distances(X_test))
    one.save(tmp_path / "m.npz")
    back = load_learner(tmp_path / "m.npz")
    assert isinstance(back, BoostedCostSelector) and back.get_params() == one.get_params()
    np.testing.assert_array_equal(back.distances(X_test), one.distances(X_test))


@pytest.mark.parametrize("cls", [BoostedCostSelector, PairwiseCostSelector])
def test_boosted_model_file_does_not_depend_on_the_thread_count(cls, rng, tmp_path):
    X, cost = _step_costs(rng, 200)
    for n_threads in (1, 2):
        with threadpool_limits(limits=n_threads, user_api="openmp"):
            cls(max_iter=20).fit(np.zeros((4, 3)), X, cost).save(tmp_path / f"{n_threads}.npz")
    assert (tmp_path / "1.npz").read_bytes() == (tmp_path / "2.npz").read_bytes()


def _shared_costs(rng, n, P):
    """cost(x, p) = |x0 - p0|: one function of problem and primitive for every primitive."""
    X = rng.random((n, P.shape[1]))
    return X, np.abs(X[:, None, 0] - P[None, :, 0])


def test_pairwise_predicts_a_primitive_with_two_edges_from_the_others(rng):
    P = np.column_stack([np.linspace(0.05, 0.95, 5), rng.random(5)])
    X, cost = _shared_costs(rng, 300, P)
    cost[rng.random(cost.shape) < 0.5] = NAN
    cost[:, 2] = NAN
    cost[:2, 2] = np.abs(X[:2, 0] - P[2, 0])  # primitive 2 (p0 = 0.5) keeps two edges
    X_test, cost_test = _shared_costs(np.random.default_rng(99), 400, P)
    truth = np.argmin(cost_test, axis=1)
    pairwise = PairwiseCostSelector().fit(P, X, cost)
    boosted = BoostedCostSelector().fit(P, X, cost)
    assert boosted.fit_report_["n_constant_fallback"] == 1
    assert "n_no_edges_at_all" not in pairwise.fit_report_
    hit_pairwise = pairwise.select(X_test) == truth
    hit_boosted = boosted.select(X_test) == truth
    assert hit_pairwise.mean() > 0.9
    assert hit_pairwise[truth == 2].mean() > 0.8 > hit_boosted[truth == 2].mean()


def test_pairwise_equals_a_regressor_on_the_stacked_pairs(rng, tmp_path):
    P = rng.random((4, 2))
    X, cost = _shared_costs(rng, 120, P)
    cost[rng.random(cost.shape) < 0.3] = NAN
    sel = PairwiseCostSelector().fit(P, X, cost)
    i, j = np.nonzero(~np.isnan(cost))
    rows = np.hstack([X[i], P[j], np.abs(X[i] - P[j])])
    X_test = rng.random((30, 2))
    pairs = np.array([np.hstack([x, p, np.abs(x - p)]) for x in X_test for p in P])
    expect = _reference_predict(rows, cost[i, j], pairs).reshape(30, 4)
    np.testing.assert_allclose(sel.distances(X_test), expect, rtol=1e-12, atol=1e-12)
    sel.save(tmp_path / "m.npz")
    back = load_learner(tmp_path / "m.npz")
    assert isinstance(back, PairwiseCostSelector)
    np.testing.assert_array_equal(back.distances(X_test), sel.distances(X_test))
    again = PairwiseCostSelector().fit(P, X, cost)
    np.testing.assert_array_equal(again.distances(X_test), sel.distances(X_test))


def test_pairwise_without_any_edge_falls_back_to_the_first_primitive(tmp_path):
    sel = PairwiseCostSelector().fit(np.eye(3), np.zeros((4, 3)), np.full((4, 3), NAN))
    np.testing.assert_array_equal(sel.select(np.ones((2, 3))), [0, 0])
    assert sel.fit_report_["n_no_edges_at_all"] == 1
    sel.save(tmp_path / "m.npz")
    np.testing.assert_array_equal(load_learner(tmp_path / "m.npz").select(np.ones((2, 3))), [0, 0])


BAD_BOOSTING = [
    ("max_iter", 0),
    ("learning_rate", 0.0),
    ("learning_rate", np.inf),
    ("max_leaf_nodes", 1),
    ("min_samples_leaf", 0),
    ("l2_regularization", -1.0),
    ("random_state", None),
    ("random_state", -1),
]


@pytest.mark.parametrize(
    "cls, param, value",
    [(BoostedCostSelector, p, v) for p, v in [*BAD_BOOSTING, ("min_edges", 0)]]
    + [(PairwiseCostSelector, p, v) for p, v in BAD_BOOSTING],
)
def test_boosted_selectors_reject_bad_parameters(rng, cls, param, value):
    X, cost = _step_costs(rng, 20)
    with pytest.raises(ValueError, match=param):
        cls(**{param: value}).fit(np.zeros((4, 3)), X, cost)
