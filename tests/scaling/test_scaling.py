"""Selection-time measurement and the linear time model of the library-size scaling."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.scaling.selection_time import (
    crossover_size,
    linear_time_model,
    size_reaching,
)
from primsel.selection import EuclideanSelector
from primsel.selection.evaluation import recorded_selection_time, selection_time_per_query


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


class _CountingSelector:
    def __init__(self):
        self.calls = 0

    def select(self, X):
        self.calls += 1
        return np.zeros(len(X), dtype=int)


def test_a_table_reuses_the_fit_jobs_timing_of_the_same_queries(rng):
    X = rng.random((10, 4))
    sel = _CountingSelector()
    recorded = selection_time_per_query(sel, X, repeats=2)
    assert recorded["repeats"] == 2 and sel.calls == 1 + 2 + 2 * 10
    sel.calls = 0
    assert recorded_selection_time({"selection_timing": recorded}, sel, X, 2) == recorded
    assert sel.calls == 0
    # other queries or repeats, or no record: measured again
    for record, queries, repeats in (
        ({}, X, 2),
        ({"selection_timing": recorded}, X[:5], 2),
        ({"selection_timing": recorded}, X, 3),
    ):
        sel.calls = 0
        t = recorded_selection_time(record, sel, queries, repeats)
        assert sel.calls > 0 and t["n_queries"] == len(queries) and t["repeats"] == repeats


def test_linear_time_model_and_crossovers():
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
