import math

import numpy as np
import pytest

from primsel.motion.arm import Arm
from primsel.motion.collision import (
    configs_collide,
    densify,
    motion_collides,
    obstacle_tables,
    path_is_free,
)
from primsel.motion.geometry import (
    joint_positions,
    link_collisions,
    segment_point_distance,
    sincos_np,
)


def test_forward_kinematics_hand_computed(arm):
    pts = arm.joint_positions(np.zeros(4))
    np.testing.assert_allclose(pts, [[0, 0], [0.25, 0], [0.5, 0], [0.75, 0], [1.0, 0]], atol=1e-12)
    # elbow: link 1 up, then each further link turned by +90 degrees relative
    pts = joint_positions(
        np.array([math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2]), arm.lengths
    )
    np.testing.assert_allclose(
        pts, [[0, 0], [0, 0.25], [0.25, 0.25], [0.25, 0.5], [0, 0.5]], atol=1e-12
    )


def test_fk_batch_matches_single(arm):
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, (50, 4))
    batch = joint_positions(q, arm.lengths)
    assert batch.shape == (50, 5, 2)
    for i in (0, 17, 49):
        np.testing.assert_array_equal(batch[i], joint_positions(q[i], arm.lengths))
    # link lengths are preserved
    np.testing.assert_allclose(np.linalg.norm(np.diff(batch, axis=1), axis=2), 0.25, atol=1e-10)


def test_sincos_accuracy():
    x = np.linspace(-20, 20, 100_001)
    s, c = sincos_np(x)
    assert np.max(np.abs(s - np.sin(x))) < 1e-10
    assert np.max(np.abs(c - np.cos(x))) < 1e-10


def test_segment_point_distance_hand_computed():
    a, b = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    assert segment_point_distance(a, b, np.array([0.5, 0.3])) == pytest.approx(0.3)
    assert segment_point_distance(a, b, np.array([-0.3, 0.4])) == pytest.approx(0.5)
    assert segment_point_distance(a, b, np.array([1.3, -0.4])) == pytest.approx(0.5)


def test_segment_circle_collision_is_strict(arm):
    q = np.zeros((1, 4))  # arm along the x axis from 0 to 1
    # circle centred 0.2 above the middle of link 2: collides iff radius > 0.2
    assert link_collisions(q, arm.lengths, [[0.6, 0.2]], [0.21]).tolist() == [
        [False, False, True, False]
    ]
    assert not link_collisions(q, arm.lengths, [[0.6, 0.2]], [0.19]).any()
    # beyond the tip: distance to the end point (1, 0) is 0.5
    assert configs_collide(q, arm.lengths, np.array([[1.3, 0.4]]), np.array([0.51]))[0]
    assert not configs_collide(q, arm.lengths, np.array([[1.3, 0.4]]), np.array([0.49]))[0]


def test_compiled_checker_matches_readable_version(arm):
    g = np.random.default_rng(3)
    q = g.uniform(-np.pi, np.pi, (5000, 4))
    centres = g.uniform(-1.2, 1.2, (6, 2))
    radii = g.uniform(0.05, 0.25, 6)
    np.testing.assert_array_equal(
        configs_collide(q, arm.lengths, centres, radii),
        link_collisions(q, arm.lengths, centres, radii).any(axis=1),
    )


def test_reach_pruning_is_exact(arm):
    cx, cy, r2, link_obs, link_cnt = obstacle_tables(
        arm.lengths, np.array([[0.0, 0.3], [1.5, 0.0], [0.0, -0.8]]), np.array([0.1, 0.2, 0.1])
    )
    # obstacle 0 (gap 0.2) is reachable from link 0 on; 1 (gap 1.3) never; 2 (gap 0.7) from link 2
    assert link_cnt.tolist() == [1, 1, 2, 2]
    assert link_obs[2, :2].tolist() == [0, 2]


def test_densify_resolution_and_waypoints():
    path = np.array([[0.0, 0, 0, 0], [0.33, -0.1, 0, 0], [0.33, -0.1, 0.2, 0.0]])
    dense = densify(path, 0.05)
    assert np.max(np.abs(np.diff(dense, axis=0))) <= 0.05 + 1e-15
    assert dense.shape[0] == 1 + 7 + 4
    for w in path:
        assert np.any(np.all(dense == w, axis=1))


def test_motion_check_agrees_with_densified_path(arm, blocking_problem):
    tables = obstacle_tables(arm.lengths, blocking_problem.centres, blocking_problem.radii)
    a, b = arm.start_q, arm.goal_q
    assert motion_collides(*a, *b, 0.05, arm.lengths, *tables)
    assert not path_is_free(
        np.stack([a, b]), 0.05, arm.lengths, blocking_problem.centres, blocking_problem.radii
    )


def test_arm_validation():
    with pytest.raises(ValueError, match="2 or more links"):
        Arm(link_lengths=(0.5,), start=(0.0,), goal=(0.0,))
    with pytest.raises(ValueError, match="start must have 2 joint angles"):
        Arm(link_lengths=(0.5, 0.5))  # the default start and goal have 4
    with pytest.raises(ValueError, match="joint limits"):
        Arm(start=(4.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="shape"):
        configs_collide(np.zeros((3, 3)), Arm().lengths, np.zeros((1, 2)), np.ones(1))
