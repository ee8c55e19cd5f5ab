"""The cost-predicting selectors (not from the paper): constant choice and ridge per primitive."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.selection import load_learner
from primsel.selection.cost_predictors import ConstantSelector, RidgeCostSelector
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
    for name in ("constant", "cost_ridge"):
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
