"""Top-k retrieval with fallback (not from the paper)."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.selection import EuclideanSelector
from primsel.selection.topk import (
    topk_expected_time,
    topk_failure,
    topk_rows,
)


@pytest.fixture()
def rates(rng):
    """(n, K) = (40, 6) rates, about a third 0 and a third 1; some rows without a zero."""
    c = rng.choice([0.0, 0.3, 0.7, 1.0], size=(40, 6), p=[0.15, 0.25, 0.25, 0.35])
    c[:5] = np.maximum(c[:5], 0.3)  # five queries where no primitive is certain
    return c


def test_topk_with_k_equal_library_size_never_fails_when_a_primitive_adapts(rates, rng):
    K = rates.shape[1]
    ranking = np.argsort(rng.random(rates.shape), axis=1)  # any order of all K
    mean, per_query = topk_failure(rates, ranking, K)
    has_zero = (rates == 0).any(axis=1)
    assert has_zero.sum() > 10
    assert np.all(per_query[has_zero, K - 1] == 0.0)
    assert np.all(per_query[~has_zero, K - 1] > 0.0)
    assert mean.shape == (K,) and per_query.shape == (rates.shape[0], K)


def test_topk_failure_is_nonincreasing_and_starts_at_top1_loss(rates, rng):
    ranking = np.argsort(rng.random(rates.shape), axis=1)
    mean, per_query = topk_failure(rates, ranking, 5)
    assert np.all(np.diff(per_query, axis=1) <= 0)
    assert np.all(np.diff(mean) <= 0)
    # k = 1 is the paper's loss of the top-ranked primitive
    np.testing.assert_allclose(mean[0], rates[np.arange(len(rates)), ranking[:, 0]].mean())


def test_topk_with_a_selector_ranking(rates, rng):
    P = rng.random((6, 3))
    X = rng.random((40, 3))
    sel = EuclideanSelector().fit(P, X, rates)
    mean, _ = topk_failure(rates, sel.select_topk(X, 4), 4)
    assert mean.shape == (4,)


def test_expected_time_hand_example():
    # one query, ranking (2, 0, 1): rates 0.5, 0.2, 1.0; adapt times 0.1, 0.3, 0.2; plan 1 s
    cost = np.array([[0.2, 1.0, 0.5]])
    t = np.array([[0.3, 0.2, 0.1]])
    ranking = np.array([[2, 0, 1]])
    mean, per_query = topk_expected_time(cost, ranking, t, 1.0, 3)
    expected = [
        0.1 + 0.5 * 1.0,  # k=1: adapt #2, plan with p 0.5
        0.1 + 0.5 * 0.3 + 0.1 * 1.0,  # k=2: #0 tried with p 0.5, all fail p 0.1
        0.1 + 0.5 * 0.3 + 0.1 * 0.2 + 0.1 * 1.0,  # k=3: #1 always fails
    ]
    np.testing.assert_allclose(per_query[0], expected)
    np.testing.assert_allclose(mean, expected)
    # k = 1 is t_a + f t_p: the failed attempt is paid too (the paper's (1 - f) t_a + f t_p
    # drops f t_a)
    f, _ = topk_failure(cost, ranking, 3)
    np.testing.assert_allclose(f, [0.5, 0.1, 0.1])


def test_expected_time_per_query_plan_time_and_rows():
    cost = np.array([[0.0, 1.0], [1.0, 1.0]])
    t = np.full((2, 2), 0.01)
    ranking = np.array([[1, 0], [0, 1]])
    mean, per_query = topk_expected_time(cost, ranking, t, np.array([1.0, 2.0]), 2)
    np.testing.assert_allclose(per_query, [[0.01 + 1.0, 0.02], [0.01 + 2.0, 0.02 + 2.0]])
    rows = topk_rows("x", cost, ranking, t, np.array([1.0, 2.0]), 2)
    assert [r["k"] for r in rows] == [1, 2]
    np.testing.assert_allclose([r["expected_s"] for r in rows], mean)
    np.testing.assert_allclose(rows[1]["failure_rate"], 0.5)
    np.testing.assert_allclose(rows[0]["speedup"], 1.5 / mean[0])


@pytest.mark.parametrize(
    "cost, ranking, k, match",
    [
        (np.array([[np.nan, 0.1]]), np.array([[0, 1]]), 1, "complete"),
        (np.array([[1.5, 0.1]]), np.array([[0, 1]]), 1, r"\[0, 1\]"),
        (np.array([[0.5, 0.1]]), np.array([[0, 1]]), 3, "only 2 columns"),
        (np.array([[0.5, 0.1]]), np.array([[0, 0]]), 2, "repeats"),
        (np.array([[0.5, 0.1]]), np.array([[0, 2]]), 2, r"\[0, 2\)"),
        (np.array([[0.5, 0.1]]), np.array([[0.0, 1.0]]), 2, "integer"),
        (np.array([[0.5, 0.1]]), np.array([[0, 1]]), 0, "positive"),
        (np.array([[0.5, 0.1]]), np.array([[0, 1], [1, 0]]), 1, "shape"),
    ],
)
def test_topk_bad_input(cost, ranking, k, match):
    with pytest.raises(ValueError, match=match):
        topk_failure(cost, ranking, k)


def test_expected_time_bad_times():
    cost = np.array([[0.5, 0.1]])
    r = np.array([[0, 1]])
    with pytest.raises(ValueError, match="adapt_seconds"):
        topk_expected_time(cost, r, np.ones((1, 3)), 1.0, 2)
    with pytest.raises(ValueError, match="plan_seconds"):
        topk_expected_time(cost, r, np.ones((1, 2)), np.ones(2), 2)
    with pytest.raises(ValueError, match="finite"):
        topk_expected_time(cost, r, np.ones((1, 2)), -1.0, 2)
