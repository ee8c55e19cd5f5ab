import numpy as np
import pytest

from primsel.motion.features import feature_grid, features
from primsel.motion.geometry import link_collisions
from primsel.motion.planar_arm import ProblemSampler
from primsel.motion.problem_files import pack_paths, pack_problems, unpack_paths, unpack_problems
from primsel.motion.problems import Problem


def test_features_of_known_layout():
    grid = feature_grid(1.2, 10)
    assert grid.shape == (100, 2)
    np.testing.assert_allclose(grid[0], [-1.2, -1.2])
    np.testing.assert_allclose(grid[9], [1.2, -1.2])
    np.testing.assert_allclose(grid[99], [1.2, 1.2])
    p = Problem(np.array([[-1.2, -1.2], [1.2, 1.2]]), np.array([0.5, 0.1]))
    f = features(p)
    assert f.shape == (100,)
    assert f[0] == 0.0  # vertex at the centre of obstacle 0
    assert f[99] == 0.0
    # vertex (x_1, y_0) = (-1.2 + 2.4/9, -1.2) is 0.2667 from centre 0: inside radius 0.5
    assert f[1] == 0.0
    # vertex (0, ...) closest: grid has no 0; vertex 4 = (-0.1333, -1.2): 1.0667 - 0.5
    np.testing.assert_allclose(f[4], 2.4 * 4 / 9 - 0.5)
    # a vertex far from both: nearest boundary distance
    v = grid[45]
    expect = min(np.hypot(*(v - [-1.2, -1.2])) - 0.5, np.hypot(*(v - [1.2, 1.2])) - 0.1)
    np.testing.assert_allclose(f[45], expect)
    assert np.all(f >= 0)
    assert features([p, p]).shape == (2, 100)


def test_sampler_is_keyed_and_rejects_start_goal_contacts(arm):
    s = ProblemSampler(arm=arm)
    a = s.sample(3, "train", 11)
    b = s.sample(3, "train", 11)
    np.testing.assert_array_equal(a.centres, b.centres)
    assert (
        not np.array_equal(a.centres, s.sample(3, "test", 11).centres)
        or a.n_obstacles != s.sample(3, "test", 11).n_obstacles
    )
    probs = s.sample_many(0, "train", range(200))
    counts = [p.n_obstacles for p in probs]
    assert min(counts) >= 1 and max(counts) <= 8
    q = np.stack([arm.start_q, arm.goal_q])
    for p in probs:
        assert not link_collisions(q, arm.lengths, p.centres, p.radii).any()
        assert np.all((p.radii >= 0.05) & (p.radii <= 0.25))
        assert np.all(np.abs(p.centres) <= 1.2)
    assert sum(p.n_rejected for p in probs) > 0  # the rule does fire


def test_rejection_redraws_a_touching_obstacle(arm):
    # a box so small that every obstacle touches the start/goal arm: sampling must fail loudly
    s = ProblemSampler(arm=arm, box=0.05, max_redraws=20)
    with pytest.raises(RuntimeError, match="clear of start and goal"):
        s.sample(0, "train", 0)


def test_pack_unpack_roundtrip():
    probs = ProblemSampler().sample_many(1, "x", range(7))
    packed = pack_problems(probs)
    assert packed["centres"].shape[0] == 7
    back = unpack_problems(**packed)
    for p, q in zip(probs, back, strict=True):
        np.testing.assert_array_equal(p.centres, q.centres)
        np.testing.assert_array_equal(p.radii, q.radii)
        assert p.n_rejected == q.n_rejected
    paths = [np.zeros((3, 4)), None, np.ones((2, 4))]
    back_paths = unpack_paths(**pack_paths(paths))
    assert back_paths[1] is None
    np.testing.assert_array_equal(back_paths[2], paths[2])


def test_problem_validation():
    with pytest.raises(ValueError, match="radii"):
        Problem(np.zeros((2, 2)), np.ones(3))
    with pytest.raises(ValueError, match="positive"):
        Problem(np.zeros((1, 2)), np.array([-0.1]))
