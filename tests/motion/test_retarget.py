"""Retargeting a stored path onto a new start and goal."""

import numpy as np
import pytest

from primsel.motion.retarget import arc_fractions, retarget


def test_a_path_retargeted_to_its_own_ends_is_unchanged():
    g = np.random.default_rng(0)
    path = g.normal(size=(9, 7))
    np.testing.assert_array_equal(retarget(path, path[0], path[-1]), path)


def test_a_straight_path_stays_the_straight_path_between_the_new_ends():
    # independent of the blend: points at fractions t of a -> b land at fractions t of a' -> b'
    a, b = np.zeros(3), np.array([1.0, 2.0, 2.0])
    t = np.array([0.0, 0.1, 0.5, 0.75, 1.0])
    path = a + t[:, None] * (b - a)
    a2, b2 = np.array([0.5, -1.0, 0.0]), np.array([-1.0, 1.0, 3.0])
    out = retarget(path, a2, b2)
    np.testing.assert_allclose(out, a2 + t[:, None] * (b2 - a2), atol=1e-12)
    np.testing.assert_array_equal(out[[0, -1]], [a2, b2])


def test_fractions_follow_arc_length_and_limits_clamp_the_interior():
    path = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0]])
    np.testing.assert_allclose(arc_fractions(path), [0.0, 0.75, 1.0])
    np.testing.assert_allclose(arc_fractions(np.zeros((3, 2))), [0.0, 0.5, 1.0])
    out = retarget(path, [0.0, 0.0], [3.0, 3.0], lower=[-1.0, -1.0], upper=[2.0, 2.0])
    assert out[1, 0] == 2.0  # clamped
    np.testing.assert_array_equal(out[-1], [3.0, 3.0])  # the ends are the problem's


def test_bad_shapes_are_refused():
    with pytest.raises(ValueError, match="m >= 2"):
        retarget(np.zeros((1, 3)), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="start and goal"):
        retarget(np.zeros((2, 3)), np.zeros(2), np.zeros(3))
