"""Selection-time measurement and the linear time model of the library-size scaling."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.extensions.scaling import (
    crossover_size,
    linear_time_model,
    size_reaching,
)
from primsel.selection import EuclideanSelector
from primsel.selection.evaluation import selection_time_per_query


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
