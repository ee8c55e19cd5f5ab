"""Certified motion checks against an independent sampled oracle.

The oracle places 200 points on each link, interpolates each motion in 2,000 joint steps,
and tests every point against every disc with plain numpy (no tables, no reach pruning, no
segment geometry). Its sampled clearance is an upper bound of the true one, so a certified
motion must be oracle-free, and a collision it finds is real.
"""

from __future__ import annotations

import numpy as np
import pytest

from primsel.motion.certify import (
    MIN_CLEARANCE,
    NO_OBSTACLE,
    certify_path_report,
    config_clearance,
    motion_certified,
    path_certified,
    path_is_certified,
)
from primsel.motion.collision import motion_collides, obstacle_tables, path_is_free
from primsel.motion.planar_arm import ProblemSampler
from primsel.motion.planning import plan
from primsel.motion.problems import Problem

POINTS_PER_LINK = 200
ORACLE_STEPS = 2000


def _link_points(q, lengths, n_points=POINTS_PER_LINK):
    """(n, n_links * n_points, 2) points on the links of configurations q (n, n_links)."""
    q = np.atleast_2d(q)
    theta = np.cumsum(q, axis=1)
    joint = np.zeros((q.shape[0], 2))
    f = np.linspace(0.0, 1.0, n_points)
    pts = []
    for k in range(q.shape[1]):
        u = np.stack([np.cos(theta[:, k]), np.sin(theta[:, k])], axis=1) * lengths[k]
        pts.append(joint[:, None, :] + f[None, :, None] * u[:, None, :])
        joint = joint + u
    return np.concatenate(pts, axis=1)


def oracle_clearance(q, lengths, centres, radii, n_points=POINTS_PER_LINK):
    """Sampled clearance (n,) of configurations: min over points and discs of |p - c| - r."""
    pts = _link_points(q, lengths, n_points)
    out = np.full(pts.shape[0], np.inf)
    for c, r in zip(centres, radii, strict=True):
        d2 = (pts[..., 0] - c[0]) ** 2 + (pts[..., 1] - c[1]) ** 2
        out = np.minimum(out, np.sqrt(d2.min(axis=1)) - r)
    return out


def oracle_motion_clearance(a, b, lengths, centres, radii, steps=ORACLE_STEPS):
    """Sampled minimum clearance of the straight motion a->b (2,001 configurations)."""
    s = np.linspace(0.0, 1.0, steps + 1)[:, None]
    q = a[None, :] + s * (b - a)[None, :]
    return float(
        min(
            oracle_clearance(q[i : i + 500], lengths, centres, radii).min()
            for i in range(0, len(q), 500)
        )
    )


def _tables(arm, problem):
    return (arm.lengths, *obstacle_tables(arm.lengths, problem.centres, problem.radii))


def _random_motions(rng, arm, problem, n, max_step):
    """n motions between random configurations free at their end points."""
    tables = _tables(arm, problem)
    out = []
    while len(out) < n:
        a = rng.uniform(-np.pi, np.pi, 4)
        b = a + rng.uniform(-max_step, max_step, 4)
        if config_clearance(a, *tables) > 0 and config_clearance(b, *tables) > 0:
            out.append((a, b))
    return out


@pytest.fixture(scope="module")
def problems():
    return ProblemSampler().sample_many(3, "test-certify", range(8))


@pytest.fixture(scope="module")
def judged_motions(arm, problems):
    """(certified, oracle clearance) of 30 random motions (up to 1.2 rad per joint) in each
    of the 4 problems with the most obstacles."""
    rng = np.random.default_rng(0)
    certified, clearance = [], []
    for problem in sorted(problems, key=lambda p: -p.n_obstacles)[:4]:
        tables = _tables(arm, problem)
        for a, b in _random_motions(rng, arm, problem, 30, 1.2):
            certified.append(motion_certified(a, b, *tables))
            clearance.append(
                oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii)
            )
    return np.array(certified), np.array(clearance)


def test_config_clearance_matches_the_sampled_oracle(arm, problems, rng):
    for problem in problems:
        tables = _tables(arm, problem)
        # the oracle restricted to the discs each link can reach, from its own reach rule
        reach = np.cumsum(arm.lengths)
        gap = np.hypot(*problem.centres.T) - problem.radii
        q = rng.uniform(-np.pi, np.pi, (30, 4))
        pts = _link_points(q, arm.lengths, 2000).reshape(30, 4, 2000, 2)
        for i in range(30):
            want = np.inf
            for k in range(4):
                for o in np.flatnonzero(gap < reach[k]):
                    d = np.hypot(*(pts[i, k] - problem.centres[o]).T).min() - problem.radii[o]
                    want = min(want, d)
            got = config_clearance(q[i], *tables)
            if not np.isfinite(want):
                assert got == NO_OBSTACLE
                continue
            # samples 0.125 mm apart along a link: the sampled value is at most that above
            assert got <= want + 1e-9
            assert want - got <= 0.25 / 1999
    # no reachable disc at all
    far = Problem(np.array([[5.0, 5.0]]), np.array([0.1]))
    assert config_clearance(arm.start_q, *_tables(arm, far)) == NO_OBSTACLE
    # touching and colliding: zero and negative (hand-computed, link 0 along the x axis)
    touch = Problem(np.array([[0.1, 0.05]]), np.array([0.05]))
    q = np.zeros(4)
    assert config_clearance(q, *_tables(arm, touch)) == pytest.approx(0.0, abs=1e-12)
    inside = Problem(np.array([[0.1, 0.02]]), np.array([0.05]))
    assert config_clearance(q, *_tables(arm, inside)) == pytest.approx(-0.03, abs=1e-12)


def test_certified_motions_are_free_under_the_oracle(judged_motions):
    certified, clearance = judged_motions
    assert certified.sum() > 40
    assert np.all(clearance[certified] > 0)
    assert np.any(clearance[certified] < 0.01)  # some pass within 1 cm of a disc
    assert np.any(clearance < 0)  # and the sample has colliding motions too
    assert not np.any(certified[clearance < 0])


def test_certificate_is_not_vacuous(judged_motions):
    certified, clearance = judged_motions
    # the oracle's sampled clearance is within ~2 mm of the true one here
    clear = clearance > 0.01
    assert clear.sum() > 40
    assert certified[clear].mean() > 0.95


def _beside_the_tip_sweep(rho):
    """A 5 cm disc at distance rho from joint 3, mid-way along the last link's sweep."""
    c = np.array([0.75 + rho * np.cos(0.6), rho * np.sin(0.6)])
    return Problem(c[None, :], np.array([0.05]))


def test_near_grazing_motions(arm):
    """The last joint turns 1.2 rad; a disc beside the tip's circle at a gap from 0.3 mm
    to 2 cm: certified and oracle-free. Inside the circle by 1 mm: caught by both."""
    a = np.zeros(4)
    b = np.array([0.0, 0.0, 0.0, 1.2])
    for gap in (3e-4, 1e-3, 5e-3, 2e-2):
        problem = _beside_the_tip_sweep(0.25 + gap + 0.05)
        tables = _tables(arm, problem)
        assert tables[-1][3] == 1  # the last link can reach it
        assert motion_certified(a, b, *tables)
        clearance = oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii)
        assert 0 < clearance < gap + 1e-3
    problem = _beside_the_tip_sweep(0.25 - 1e-3 + 0.05)
    assert not motion_certified(a, b, *_tables(arm, problem))
    assert oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii) < 0


def test_sampled_check_misses_a_small_disc_the_certificate_catches(arm):
    """One step at e = 0.05 rad sweeps the tip 5 cm; a 3 cm disc between the two samples."""
    a = np.zeros(4)
    b = np.array([0.05, 0.0, 0.0, 0.0])
    mid = 0.9 * np.array([np.cos(0.025), np.sin(0.025)])  # on link 3 mid-motion
    problem = Problem(mid[None, :], np.array([0.015]))
    tables = _tables(arm, problem)
    assert not motion_collides(*a, *b, 0.05, *tables)  # both samples are free
    assert path_is_free(np.stack([a, b]), 0.05, arm.lengths, problem.centres, problem.radii)
    assert oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii) < 0
    assert not motion_certified(a, b, *tables)
    assert not motion_certified(b, a, *tables)
    assert not arm.path_is_valid(np.stack([a, b]), problem, 0.05)
    report = certify_path_report(np.stack([a, b]), arm.lengths, problem.centres, problem.radii)
    assert not report["certified"] and report["segment_steps"][0] == -1
    assert report["min_waypoint_clearance"] > 0


def test_degenerate_and_symmetric_cases(arm, problems):
    tables = _tables(arm, problems[0])
    q = arm.start_q
    assert motion_certified(q, q.copy(), *tables)  # W = 0: the clearance at a decides
    close = Problem(np.array([[0.1, 0.05 + MIN_CLEARANCE / 2]]), np.array([0.05]))
    z = np.zeros(4)
    assert config_clearance(z, *_tables(arm, close)) > 0
    assert not motion_certified(z, z, *_tables(arm, close))  # free but closer than d_min
    rng = np.random.default_rng(2)
    for a, b in _random_motions(rng, arm, problems[1], 40, 1.0):
        assert motion_certified(a, b, *tables) == motion_certified(b, a, *tables)
    # rows of a 2-D array (views) work
    path = np.stack([arm.start_q, arm.goal_q])
    assert motion_certified(path[0], path[1], *tables) == path_is_certified(
        path, arm.lengths, problems[0].centres, problems[0].radii
    )
    with pytest.raises(ValueError):
        path_is_certified(path[:1], arm.lengths, problems[0].centres, problems[0].radii)
    with pytest.raises(ValueError):
        path_is_certified(path, arm.lengths[:3], problems[0].centres, problems[0].radii)


def test_path_certificate_is_the_segments_certificates(arm, problems):
    """The path check (each waypoint evaluated once) answers what the segment checks answer
    one by one, on random walks of which some are certified and some are not; a certified
    walk is free under the sampled oracle."""
    rng = np.random.default_rng(4)
    verdicts = []
    for problem in sorted(problems, key=lambda p: -p.n_obstacles)[:3]:
        tables = _tables(arm, problem)
        for _ in range(15):
            path = np.cumsum(rng.uniform(-0.25, 0.25, (6, 4)), axis=0) + rng.uniform(
                -np.pi, np.pi, 4
            )
            by_segment = all(
                motion_certified(a, b, *tables) for a, b in zip(path[:-1], path[1:], strict=True)
            )
            assert path_certified(path, *tables) == by_segment
            if by_segment:
                assert all(
                    oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii) > 0
                    for a, b in zip(path[:-1], path[1:], strict=True)
                )
            verdicts.append(by_segment)
        one = path[:1]
        assert path_certified(one, *tables) == motion_certified(one[0], one[0], *tables)
    assert 10 <= sum(verdicts) <= len(verdicts) - 10  # both answers occur


def test_planned_paths_are_certified_and_oracle_free(arm):
    sampler = ProblemSampler()
    n_solved = 0
    for pid in range(4):
        problem = sampler.sample(5, "test-certify-plan", pid)
        r = plan(problem, arm, seed=pid, termination="vertices", n_vertices=150)
        if not r.solved:
            continue
        n_solved += 1
        assert path_is_certified(r.path, arm.lengths, problem.centres, problem.radii)
        for a, b in zip(r.path[:-1], r.path[1:], strict=True):
            assert oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii) > 0
    assert n_solved >= 2
