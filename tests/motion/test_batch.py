"""The arm's batch collision check decides exactly as the per-configuration check, and
the trial loop (workspace reuse, the first check shared by a pair's trials) reproduces the
numpy reference trial by trial."""

import numpy as np

from primsel.motion.adaptation import AdaptParams, failure_rates
from primsel.motion.adaptation.arm_robot import DEFAULT_ROBOT
from primsel.motion.adaptation.batch import CHUNK, CONTACT_BAND, batch_collide, batch_workspace
from primsel.motion.adaptation.driver import pack_pairs
from primsel.motion.adaptation.loop import TRIAL_BLOCK, run_trials
from primsel.motion.adaptation.packing import ObstacleTables, TrialOutcomes, Trials, TrialSettings
from primsel.motion.adaptation.reference import adapt_trial_np, collisions_np, densify_np
from primsel.motion.arm import DEFAULT_ARM
from primsel.motion.certify import path_certified
from primsel.motion.collision import configs_collide, obstacle_tables
from primsel.motion.geometry import joint_positions
from primsel.motion.problems import Problem
from primsel.motion.rng import seed_key, trial_key_np


def _batch(q, problem):
    one = ObstacleTables.stack([problem], DEFAULT_ARM.lengths).of(0)
    m = q.shape[0]
    Q = np.ascontiguousarray(q.T)
    P, gap = batch_workspace(m)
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
    """One obstacle touched only by configurations at the ends of two chunks."""
    q = np.tile(DEFAULT_ARM.start_q, (3 * CHUNK, 1))
    q[CHUNK - 1, 0] += 0.5
    q[CHUNK, 0] -= 0.5
    tip = joint_positions(q[CHUNK - 1 : CHUNK + 1], DEFAULT_ARM.lengths)[:, -1]
    problem = Problem(tip, np.array([0.02, 0.02]))
    expect = configs_collide(q, DEFAULT_ARM.lengths, problem.centres, problem.radii)
    assert expect[CHUNK - 1] and expect[CHUNK] and expect.sum() == 2
    np.testing.assert_array_equal(_batch(q, problem), expect)


def test_trials_match_the_reference_in_any_order_and_across_blocks(tiny_library):
    """A pair's trials straddle a block border and are interleaved with other pairs' trials,
    so the shared first check is computed, reused and recomputed; every trial must still be
    the numpy reference's (outcome, rounds, checks, cap hit, ratio, certification)."""
    paths, problems = tiny_library
    params = AdaptParams(max_rounds=12)
    pi, pj = np.meshgrid(np.arange(len(problems)), np.arange(len(paths)), indexing="ij")
    _, st = failure_rates(paths, problems, pi.ravel(), pj.ravel(), n_trials=1, params=params)
    cp = np.flatnonzero(st["colliding"])[:3]
    assert cp.size == 3
    prob, prim = pi.ravel()[cp], pj.ravel()[cp]
    lengths = DEFAULT_ARM.lengths
    robot = DEFAULT_ROBOT
    tables, packed, pairs = pack_pairs(paths, problems, prob, prim, robot, params.resolution)
    n_trials = TRIAL_BLOCK + 5
    pair = np.repeat(np.arange(3), n_trials)
    trial = np.tile(np.arange(n_trials), 3)
    skey = seed_key(1, "blocks")
    settings = TrialSettings.build(params, robot.lower, robot.upper)
    outs = []
    for order in (np.arange(pair.size), np.random.default_rng(0).permutation(pair.size)):
        out = TrialOutcomes.empty(pair.size)
        items = Trials(pair[order].astype(np.int64), trial[order].astype(np.int64))
        run_trials(robot.kernel, items, pairs, packed, tables, skey, settings, out)
        back = np.empty_like(order)
        back[order] = np.arange(order.size)
        outs.append(TrialOutcomes(*(a[back] for a in out)))
    for a, b in zip(*outs, strict=True):
        np.testing.assert_array_equal(a, b)
    out = outs[0]
    robot_limits = (robot.lower, robot.upper)
    for it in range(0, pair.size, 7):
        p, t = pair[it], trial[it]
        problem = problems[prob[p]]
        tabs = obstacle_tables(lengths, problem.centres, problem.radii)
        key = trial_key_np(skey, prob[p], prim[p], t)
        dense = densify_np(paths[prim[p]], params.resolution)
        ok, rounds, checks, cap, ratio, C = adapt_trial_np(
            dense, key, lambda q, t=tabs: collisions_np(q, lengths, t), params, *robot_limits
        )
        got = (out.success[it], out.rounds[it], out.checks[it], out.cap_hit[it])
        assert got == (ok, rounds, checks, cap), (it, got)
        assert out.max_length_ratio[it] == ratio
        if ok:
            assert out.certified[it] == path_certified(C, lengths, *tabs)
    assert out.success.any() and not out.success.all()
