"""Choosing a selector by cross-validated adaptation loss (primsel.selection.choose)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from sklearn.model_selection import KFold

from primsel.selection import choose as choose_from_package
from primsel.selection.model_selection import choose, feature_selectors, heldout_regret
from primsel.selection.registry import SELECTORS, make_selector

NAN = np.nan
FAST = ["random", "euclidean", "constant", "cost_ridge"]


def _linear(seed, n=120, k=4, d=3, keep=0.7):
    """Costs exactly linear in the features per primitive, ~30 % of the edges unknown."""
    r = np.random.default_rng(seed)
    A, b = r.normal(size=(k, d)), r.normal(size=k)
    X = r.normal(size=(n, d))
    cost = X @ A.T + b + 50.0  # >= 0; a shared offset keeps each problem's argmin
    cost[r.random(cost.shape) > keep] = NAN
    return r.normal(size=(k, d)), X, cost


def test_package_exports_choose():
    assert choose_from_package is choose


def test_ridge_wins_on_costs_linear_in_the_features():
    P, X, cost = _linear(0)
    selector, report = choose(P, X, cost, candidates=FAST, n_splits=4)
    assert report["chosen"] == "cost_ridge"
    assert report["ranking"][0] == "cost_ridge"
    ridge = report["cv"]["cost_ridge"]["mean_loss"]
    assert ridge < 1e-6  # exact linear costs: ridge with a tiny penalty recovers them
    for other in ("random", "euclidean", "constant"):
        assert report["cv"][other]["mean_loss"] > 0.1
    assert type(selector).__name__ == "RidgeCostSelector"


def test_constant_is_optimal_when_costs_depend_on_the_primitive_only():
    r = np.random.default_rng(1)
    n, k, d = 60, 5, 3
    c = np.array([3.0, 1.0, 4.0, 2.0, 5.0])
    cost = np.tile(c, (n, 1))
    cost[r.random(cost.shape) > 0.6] = NAN
    P, X = r.normal(size=(k, d)), r.normal(size=(n, d))
    names = ["random", "euclidean", "covariance_local", "constant", "cost_ridge"]
    _, report = choose(P, X, cost, candidates=names, n_splits=3)
    assert report["cv"]["constant"]["mean_loss"] == 0.0
    assert report["cv"]["constant"]["fold_losses"] == [0.0, 0.0, 0.0]
    assert report["cv"][report["chosen"]]["mean_loss"] == 0.0
    # the winner is the first selector in registry order with zero loss
    zero = [m for m in SELECTORS if m in names and report["cv"][m]["mean_loss"] == 0.0]
    assert report["chosen"] == zero[0]
    assert report["cv"]["random"]["mean_loss"] > 0


def test_ties_go_to_registry_order_whatever_the_order_given():
    # one primitive: every selector picks it, every loss is 0
    r = np.random.default_rng(2)
    P, X, cost = r.normal(size=(1, 2)), r.normal(size=(12, 2)), r.random((12, 1))
    _, report = choose(P, X, cost, candidates=["constant", "euclidean", "random"], n_splits=3)
    assert report["candidates"] == ["random", "euclidean", "constant"]
    assert report["ranking"] == ["random", "euclidean", "constant"]
    assert report["chosen"] == "random"
    assert report["tie_break"] == "lowest mean CV loss, then registry order"


def test_heldout_regret_on_a_hand_made_example():
    D = np.array(
        [
            [0.1, 0.2, 0.3],  # preferred p0 is unknown -> p1 (the nearest known edge)
            [0.5, NAN, 0.4],  # NaN distance counts as +inf -> p2
            [np.inf, np.inf, 9.0],  # only +inf among the known edges -> lowest index p0
            [0.3, 0.3, 0.1],  # no known edge -> NaN
            [0.2, 0.2, 0.9],  # tie -> lowest index, p0
        ]
    )
    cost = np.array(
        [
            [NAN, 5.0, 2.0],  # p1: 5 - 2 = 3
            [1.0, 0.5, 4.0],  # p2: 4 - 0.5 = 3.5
            [7.0, 6.0, NAN],  # p0: 7 - 6 = 1
            [NAN, NAN, NAN],
            [2.5, 1.0, 3.0],  # p0: 2.5 - 1 = 1.5
        ]
    )
    np.testing.assert_array_equal(heldout_regret(D, cost), [3.0, 3.5, 1.0, NAN, 1.5])
    with pytest.raises(ValueError, match="one shape"):
        heldout_regret(D[:, :2], cost)


def _brute_force_fold_losses(P, X, cost, n_splits, random_state, scores):
    """Fold losses by explicit loops; ``scores(train_rows) -> (n_test, k)`` callable."""
    losses = []
    for train, test in KFold(n_splits, shuffle=True, random_state=random_state).split(X):
        regrets = []
        D = scores(train, test)
        for row, i in enumerate(test):
            known = [j for j in range(cost.shape[1]) if not np.isnan(cost[i, j])]
            if not known:
                continue
            best_j = min(known, key=lambda j: (D[row][j], j))
            regrets.append(cost[i, best_j] - min(cost[i, j] for j in known))
        losses.append(sum(regrets) / len(regrets))
    return losses


def test_cv_scoring_matches_a_brute_force_computation():
    r = np.random.default_rng(3)
    n, k, d = 17, 3, 2
    P, X = r.random((k, d)), r.random((n, d))
    cost = r.random((n, k))
    cost[r.random(cost.shape) > 0.6] = NAN
    cost[5] = NAN  # a problem without any known edge: never scored
    cost[6] = [0.2, NAN, NAN]

    def euclid(train, test):
        return [[float(np.sum((X[i] - P[j]) ** 2)) for j in range(k)] for i in test]

    def constant(train, test):
        means = []
        for j in range(k):
            vals = [cost[i, j] for i in train if not np.isnan(cost[i, j])]
            means.append(sum(vals) / len(vals) if vals else np.inf)
        return [means for _ in test]

    _, report = choose(P, X, cost, candidates=["euclidean", "constant"], n_splits=4)
    for name, scores in (("euclidean", euclid), ("constant", constant)):
        expected = _brute_force_fold_losses(P, X, cost, 4, 0, scores)
        np.testing.assert_allclose(report["cv"][name]["fold_losses"], expected, rtol=1e-12)
        assert report["cv"][name]["mean_loss"] == pytest.approx(np.mean(expected))
        assert report["cv"][name]["std_loss"] == pytest.approx(np.std(expected))
    n_empty = sum(all(np.isnan(cost[i])) for i in range(n))  # row 5 and any the mask emptied
    assert n_empty >= 1 and report["n_skipped_no_edge"] == n_empty
    assert sum(report["fold_n_scored"]) == n - n_empty


def test_report_lists_every_candidate_with_one_loss_per_fold():
    P, X, cost = _linear(4, n=40)
    names = FAST + ["covariance_local"]
    _, report = choose(P, X, cost, candidates=names, n_splits=3)
    assert sorted(report["cv"]) == sorted(names)
    assert report["n_splits"] == 3 and report["n_problems"] == 40
    for name in names:
        entry = report["cv"][name]
        assert len(entry["fold_losses"]) == 3 and np.all(np.isfinite(entry["fold_losses"]))
        assert entry["mean_loss"] == pytest.approx(np.mean(entry["fold_losses"]))
        assert entry["params"] == {}
    json.dumps(report)  # serialisable as it is


def test_default_candidates_are_the_feature_based_selectors_in_registry_order():
    names = feature_selectors()
    assert names == tuple(n for n in SELECTORS if SELECTORS[n].inputs == "features")
    assert "lightning" not in names and "fullscan" not in names
    assert {"random", "euclidean", "constant", "cost_ridge"} <= set(names)


def test_winner_is_refitted_on_all_rows_with_the_given_params():
    P, X, cost = _linear(5, n=50)
    params = {"cost_ridge": {"min_edges": 3, "alphas": (1e-3,)}}
    selector, report = choose(P, X, cost, candidates=FAST, params=params, n_splits=3)
    assert report["chosen"] == "cost_ridge"
    assert report["cv"]["cost_ridge"]["params"] == params["cost_ridge"]
    assert selector.get_params()["min_edges"] == 3
    fresh = make_selector("cost_ridge", **params["cost_ridge"]).fit(P, X, cost)
    np.testing.assert_array_equal(selector.distances(X), fresh.distances(X))


def test_a_fold_that_leaves_a_primitive_without_edges_still_works():
    P, X, cost = _linear(6, n=30, keep=1.0)
    cost[1:, 2] = NAN  # primitive 2 has one edge: the fold holding row 0 has none
    names = ["euclidean", "covariance_local", "constant", "cost_ridge"]
    _, report = choose(P, X, cost, candidates=names, n_splits=3)
    for name in names:
        assert np.all(np.isfinite(report["cv"][name]["fold_losses"]))


def test_two_calls_give_identical_reports():
    P, X, cost = _linear(7, n=40)
    a = choose(P, X, cost, candidates=FAST, n_splits=3, random_state=11).report
    b = choose(P, X, cost, candidates=FAST, n_splits=3, random_state=11).report
    assert json.dumps(a) == json.dumps(b)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"cost": np.ones((10, 3))}, "cost must have shape"),
        ({"X": np.ones((10, 5))}, "X has 5 features"),
        ({"candidates": ["nope"]}, "unknown selector 'nope'; allowed: .*cost_ridge"),
        ({"candidates": ["lightning"]}, "'lightning' needs robot geometry"),
        ({"candidates": []}, "candidates is empty"),
        ({"candidates": "constant"}, "list of names"),
        ({"candidates": ["constant", "constant"]}, "constant more than once"),
        ({"params": {"cost_ridge": {}}}, "not candidates: cost_ridge"),
        ({"params": {"constant": 3}}, r"params\['constant'\] must be a dict"),
        ({"n_splits": 1}, "n_splits must be between 2 and 10"),
        ({"n_splits": 11}, "n_splits must be between 2 and 10"),
        ({"n_splits": 2.0}, "n_splits must be an integer"),
        ({"eps": -0.5}, "eps must be >= 0"),
        ({"cost": np.full((10, 4), NAN)}, "no known entry"),
        ({"cost": -np.ones((10, 4))}, "non-negative"),
    ],
)
def test_bad_inputs_raise_value_errors_naming_the_problem(kwargs, match):
    P, X, cost = _linear(8, n=10)
    args = {"X": X, "cost": cost, "candidates": ["constant"], **kwargs}
    X_, cost_ = args.pop("X"), args.pop("cost")
    with pytest.raises(ValueError, match=match):
        choose(P, X_, cost_, **args)
