"""Top-k retrieval with fallback, library subsets and selection timing (issue 4, parts 2-3)."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.learners import EuclideanSelector
from primsel.retrieval import (
    library_subset,
    selection_flops,
    selection_time_per_query,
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


def _fake_data(rng, K=5, n=7, d=3):
    lens = rng.integers(2, 5, size=K)
    offsets = np.concatenate([[0], np.cumsum(lens)])
    return {
        "primitives": rng.random((K, d)),
        "primitive_candidate_ids": np.arange(K) * 10,
        "primitive_path_points": rng.random((offsets[-1], 4)),
        "primitive_path_offsets": offsets,
        "primitive_centres": rng.random((K, 2, 2)),
        "primitive_radii": rng.random((K, 2)),
        "primitive_counts": np.full(K, 2),
        "grid": rng.random((d, 2)),
        "train_X": rng.random((n, d)),
        "train_cost": rng.random((n, K)),
        "train_mean_checks": rng.random((n, K)),
        "train_colliding": rng.random((n, K)) > 0.5,
        "test_X": rng.random((n, d)),
        "test_cost": rng.random((n, K)),
        "test_centres": rng.random((n, 2, 2)),
        "test_radii": rng.random((n, 2)),
        "test_counts": np.full(n, 2),
    }


def test_library_subset_keeps_the_first_primitives(rng):
    from primsel.motion.problems import unpack_paths

    data = _fake_data(rng)
    sub = library_subset(data, 3)
    assert set(sub) == set(data)
    np.testing.assert_array_equal(sub["primitives"], data["primitives"][:3])
    np.testing.assert_array_equal(sub["primitive_candidate_ids"], [0, 10, 20])
    np.testing.assert_array_equal(sub["primitive_centres"], data["primitive_centres"][:3])
    for key in ("train_cost", "train_mean_checks", "train_colliding", "test_cost"):
        np.testing.assert_array_equal(sub[key], data[key][:, :3])
    for key in ("train_X", "test_X", "grid", "test_centres", "test_counts"):
        np.testing.assert_array_equal(sub[key], data[key])
    full = unpack_paths(data["primitive_path_points"], data["primitive_path_offsets"])
    part = unpack_paths(sub["primitive_path_points"], sub["primitive_path_offsets"])
    assert len(part) == 3
    for a, b in zip(part, full[:3], strict=True):
        np.testing.assert_array_equal(a, b)
    # the full size is the identity, and nested sizes are nested
    same = library_subset(data, 5)
    for key in data:
        np.testing.assert_array_equal(same[key], data[key])
    np.testing.assert_array_equal(
        library_subset(sub, 2)["test_cost"], library_subset(data, 2)["test_cost"]
    )


def test_library_subset_old_path_key_names_and_errors(rng):
    data = _fake_data(rng)
    data["path_points"] = data.pop("primitive_path_points")
    data["path_offsets"] = data.pop("primitive_path_offsets")
    sub = library_subset(data, 2)
    assert sub["path_offsets"].shape == (3,)
    assert sub["path_points"].shape[0] == sub["path_offsets"][-1]
    with pytest.raises(ValueError, match="exceeds"):
        library_subset(data, 6)
    with pytest.raises(ValueError, match="positive"):
        library_subset(data, 0)
    bad = dict(data, test_cost=data["test_cost"][:, :4])
    with pytest.raises(ValueError, match="columns"):
        library_subset(bad, 2)
    with pytest.raises(KeyError, match="primitives"):
        library_subset({"test_cost": np.zeros((2, 2))}, 1)


def test_selection_time_per_query(rng):
    P, X = rng.random((8, 4)), rng.random((30, 4))
    sel = EuclideanSelector().fit(P, X, rng.random((30, 8)))
    t = selection_time_per_query(sel, X[:10], repeats=2)
    assert t["n_queries"] == 10
    assert 0 < t["batch_s"] <= t["single_median_s"] * 10
    assert 0 < t["single_median_s"] <= t["single_max_s"]
    with pytest.raises(ValueError, match="repeats"):
        selection_time_per_query(sel, X, repeats=0)
    with pytest.raises(TypeError, match="select"):
        selection_time_per_query(object(), X)


def test_selection_flops_model():
    loc = selection_flops("local", 100, 100)
    assert loc["low"] == loc["high"] == 100 * (100 * 100 + 200)
    glob = selection_flops("global", 100, 100)
    assert glob["low"] < glob["high"] < loc["low"]
    assert selection_flops("none", 1, 5)["low"] == 5.0
    with pytest.raises(ValueError, match="kind"):
        selection_flops("tree", 3, 3)
    with pytest.raises(ValueError, match="rank"):
        selection_flops("global", 3, 3, rank=4)


def test_linear_time_model_and_crossovers():
    from primsel.retrieval import crossover_size, linear_time_model, size_reaching

    sizes = np.array([25, 50, 100, 200])
    local = linear_time_model(sizes, 20e-6 + 8e-6 * sizes)
    assert local["intercept_s"] == pytest.approx(20e-6)
    assert local["per_primitive_s"] == pytest.approx(8e-6)
    flat = {"intercept_s": 100e-6, "per_primitive_s": 0.0}
    # 20 + 8 k > 100  <=>  k > 10
    assert crossover_size(local, flat) == pytest.approx(10.0)
    assert crossover_size(flat, local) == np.inf
    assert crossover_size({"intercept_s": 1.0, "per_primitive_s": 0.0}, flat) == 0.0
    assert size_reaching(local, 0.1) == pytest.approx((0.1 - 20e-6) / 8e-6)
    assert size_reaching(flat, 1.0) == np.inf
    with pytest.raises(ValueError, match="distinct"):
        linear_time_model([5, 5], [1.0, 2.0])
