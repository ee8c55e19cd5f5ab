"""The kernel's batch collision check decides exactly as the per-configuration check."""

import numpy as np

from primsel.motion.adaptation.batch import CHUNK, CONTACT_BAND, batch_collide
from primsel.motion.adaptation.packing import ObstacleTables
from primsel.motion.arm import DEFAULT_ARM
from primsel.motion.collision import configs_collide
from primsel.motion.geometry import joint_positions
from primsel.motion.problems import Problem


def _batch(q, problem):
    one = ObstacleTables.stack([problem], DEFAULT_ARM.lengths).of(0)
    m = q.shape[0]
    Q = np.ascontiguousarray(q.T)
    P = np.zeros((10, m), dtype=np.float32)
    gap = np.empty(m, dtype=np.float32)
    hit = np.empty(m, dtype=np.bool_)
    batch_collide(Q, m, DEFAULT_ARM.lengths, one, P, gap, hit)
    return hit


def test_random_configurations_match_the_exact_check():
    g = np.random.default_rng(0)
    fractions = []
    for _ in range(20):
        k = int(g.integers(1, 9))
        problem = Problem(g.uniform(-1.2, 1.2, (k, 2)), g.uniform(0.05, 0.25, k))
        q = g.uniform(-np.pi, np.pi, (1000, 4))
        expect = configs_collide(q, DEFAULT_ARM.lengths, problem.centres, problem.radii)
        np.testing.assert_array_equal(_batch(q, problem), expect)
        fractions.append(expect.mean())
    assert sum(0.05 < f < 0.95 for f in fractions) >= 10  # mostly mixed outcomes


def test_grazing_contacts_inside_the_band_match_the_exact_check():
    """Discs at distances from a link within and around the band's width from contact."""
    g = np.random.default_rng(1)
    q = g.uniform(-np.pi, np.pi, (4 * CHUNK + 3, 4))  # several chunks and a partial one
    joints = joint_positions(q, DEFAULT_ARM.lengths)  # (n, 5, 2): base and joint positions
    offsets = [-1e-5, -1e-8, -1e-12, 0.0, 1e-12, 1e-8, 1e-5, 1e-3]
    n_inside = 0
    for off in offsets:
        for i in range(q.shape[0]):
            link = int(g.integers(0, 4))
            a, b = joints[i, link], joints[i, link + 1]
            t = g.uniform(0.2, 0.8)
            foot = a + t * (b - a)
            normal = np.array([-(b - a)[1], (b - a)[0]]) / np.linalg.norm(b - a)
            r = 0.1
            problem = Problem((foot + (r + off) * normal)[None, :], np.array([r]))
            one = q[i : i + 1]
            expect = configs_collide(one, DEFAULT_ARM.lengths, problem.centres, problem.radii)
            assert _batch(one, problem)[0] == expect[0]
            n_inside += abs(2 * r * off) < CONTACT_BAND
    assert n_inside > 0  # the exact fallback was exercised


def test_a_chunk_beside_an_obstacle_is_checked_across_chunk_borders():
    """One obstacle touched only by configurations at the ends of chunks."""
    q = np.tile(DEFAULT_ARM.start_q, (3 * CHUNK, 1))
    q[CHUNK - 1, 0] += 0.5
    q[CHUNK, 0] -= 0.5
    tip = joint_positions(q[CHUNK - 1 : CHUNK + 1], DEFAULT_ARM.lengths)[:, -1]
    problem = Problem(tip, np.array([0.02, 0.02]))
    expect = configs_collide(q, DEFAULT_ARM.lengths, problem.centres, problem.radii)
    assert expect[CHUNK - 1] and expect[CHUNK] and expect.sum() == 2
    np.testing.assert_array_equal(_batch(q, problem), expect)
