import numpy as np
import pytest

from primsel.selection.evaluation import (
    adaptation_loss,
    optimal_primitives,
    selection_accuracy,
)


def test_loss_is_mean_regret_and_oracle_has_zero_loss():
    cost = np.array([[0.2, 0.5, 0.9], [0.7, 0.1, 0.4]])
    assert adaptation_loss(cost, np.array([1, 2]))["loss"] == pytest.approx((0.3 + 0.3) / 2)
    oracle = optimal_primitives(cost)
    np.testing.assert_array_equal(oracle, [0, 1])
    assert adaptation_loss(cost, oracle)["loss"] == 0.0
    assert selection_accuracy(cost, oracle) == 1.0
    assert selection_accuracy(cost, np.array([0, 0])) == 0.5


def test_unknown_costs_are_excluded_and_counted():
    cost = np.array([[0.2, np.nan], [0.7, 0.1], [np.nan, 0.3]])
    out = adaptation_loss(cost, np.array([1, 0, 1]))
    assert out["n_covered"] == 2 and out["coverage"] == pytest.approx(2 / 3)
    assert out["loss"] == pytest.approx((0.6 + 0.0) / 2)


def test_ties_count_as_optimal():
    cost = np.array([[1.0, 1.0, 0.0], [0.5, 0.5, 0.9]])
    assert selection_accuracy(cost, np.array([2, 1])) == 1.0


def test_shape_mismatch():
    with pytest.raises(ValueError, match="selected"):
        adaptation_loss(np.ones((3, 2)), np.array([0, 1]))
