import numpy as np
import pytest

from primsel.selection.nearfar import NearFarSplit, best_costs, near_far_split


def test_split_by_hand():
    nan = np.nan
    cost = np.array(
        [
            [1.0, 1.05, 1.2],  # best 1.0: near <= 1.1 -> primitives 0, 1
            [0.0, 0.0, 0.5],  # best 0: only the zero costs are near
            [nan, 2.0, 2.3],  # missing edge is neither
            [nan, nan, nan],  # no edges: nothing
        ]
    )
    s = near_far_split(cost, eps=0.1)
    np.testing.assert_array_equal(s.near, [[1, 1, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]])
    np.testing.assert_array_equal(s.far, [[0, 0, 1], [0, 0, 1], [0, 0, 1], [0, 0, 0]])
    summary = s.summary()
    assert summary["n_edges"] == 8
    assert summary["n_points_without_edges"] == 1
    assert summary["near_per_primitive"] == [2, 3, 0]
    assert summary["n_primitives_without_near"] == 1
    np.testing.assert_array_equal(best_costs(cost)[:3], [1.0, 0.0, 2.0])
    assert np.isnan(best_costs(cost)[3])


def test_eps_zero_keeps_only_the_best_and_larger_eps_grows_near():
    cost = np.random.default_rng(0).random((200, 6)) + 0.1
    s0, s1, s2 = (near_far_split(cost, e) for e in (0.0, 0.1, 1.0))
    assert s0.near.sum() == 200  # continuous costs: exactly one best per point
    assert s0.near.sum() <= s1.near.sum() <= s2.near.sum()
    assert np.all(s1.near[s0.near]) and np.all(s2.near[s1.near])


def test_save_load_round_trip(tmp_path):
    cost = np.random.default_rng(1).random((30, 4))
    s = near_far_split(cost, 0.2)
    s.save(tmp_path / "split.npz")
    t = NearFarSplit.load(tmp_path / "split.npz")
    np.testing.assert_array_equal(s.near, t.near)
    np.testing.assert_array_equal(s.far, t.far)
    assert t.eps == 0.2


def test_bad_inputs():
    with pytest.raises(ValueError, match="eps"):
        near_far_split(np.ones((3, 2)), eps=-0.1)
    with pytest.raises(ValueError, match="non-negative"):
        near_far_split(-np.ones((3, 2)))
    with pytest.raises(ValueError, match="matrix"):
        near_far_split(np.ones(3))
