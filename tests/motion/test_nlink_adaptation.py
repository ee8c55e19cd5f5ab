"""Adaptation on the n-link arm.

The trial loop on an n-link arm (:class:`~primsel.motion.adaptation.arm_robot.PlanarArmKernel`)
against the plain numpy reference, trial by trial; its batch collision check against the
exact per-configuration check (:func:`primsel.motion.collision.config_collides_q`),
including near-grazing discs and coiled arms; on the paper's 4-link arm the n-link batch
check against the 4-link one, through the same loop; the draw rule of the n normals; the
domain and the collision-count selectors for n links.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from primsel.motion.adaptation import AdaptParams, adapt_once, adaptation_diagnostics, failure_rates
from primsel.motion.adaptation.arm_robot import arm_robot
from primsel.motion.adaptation.batch import (
    CHUNK,
    CONTACT_BAND,
    batch_collide,
    batch_collide_n,
    batch_workspace,
    batch_workspace_n,
)
from primsel.motion.adaptation.driver import pack_pairs
from primsel.motion.adaptation.loop import adapt_trial, pairs_initially_free, run_trials
from primsel.motion.adaptation.packing import ObstacleTables, TrialOutcomes, Trials, TrialSettings
from primsel.motion.adaptation.reference import failure_rates_reference, perturbation_np
from primsel.motion.arm import DEFAULT_ARM, Arm
from primsel.motion.collision import (
    configs_collide,
    densify,
    obstacle_tables,
    path_collision_mask,
    path_is_free,
)
from primsel.motion.geometry import joint_positions
from primsel.motion.planar_arm import PlanarArmDomain, ProblemSampler, arm_of
from primsel.motion.problems import Problem
from primsel.motion.rng import normal_pair_np, seed_key, trial_key
from primsel.selection.collision_count import (
    FullScanSelector,
    LightningSelector,
    count_invalid_states,
    count_invalid_states_q,
)

SIZES = (2, 7, 10)
PARAMS = AdaptParams(max_rounds=20)
N_TRIALS = 8
FIELDS = ("success", "rounds", "checks", "cap_hit", "max_length_ratio")


def _paths(arm: Arm, n_paths: int, seed: int) -> list[np.ndarray]:
    """The straight start-goal path and random 5-waypoint paths from start to goal."""
    g = np.random.default_rng(seed)
    s, e = arm.start_q, arm.goal_q
    paths = [np.stack([s, e])]
    t = np.linspace(0.0, 1.0, 5)[1:-1, None]
    for _ in range(n_paths - 1):
        mid = s + t * (e - s) + g.normal(0.0, 0.4, (3, arm.n_links))
        paths.append(np.vstack([s, np.clip(mid, -math.pi, math.pi), e]))
    return paths


def _all_pairs(n_problems, n_paths):
    pi, pj = np.meshgrid(np.arange(n_problems), np.arange(n_paths), indexing="ij")
    return pi.ravel(), pj.ravel()


#: Single discs beside the straight start-goal sweep: (s, u) of the sweep point
#: (:meth:`Arm.sweep_point`), a radial offset outward and the radius. Small deformations
#: clear some of them in some trials, so their failure rates are graded.
DISCS = (
    (0.5, 1.0, 0.03, 0.05),
    (0.3, 0.9, 0.0, 0.04),
    (0.7, 0.95, 0.02, 0.06),
    (0.5, 0.8, 0.0, 0.03),
    (0.4, 1.0, 0.05, 0.08),
    (0.6, 0.6, 0.0, 0.03),
)


def _case(n: int):
    """(arm, paths, problems, prob, prim): 4 hand-made paths x (6 single discs beside the
    sweep and 2 sampled cluttered problems), every pair."""
    arm = Arm.with_links(n)
    problems = []
    for s, u, out, r in DISCS:
        c = arm.sweep_point(s, u)
        problems.append(Problem((c * (1 + out / np.linalg.norm(c)))[None, :], np.array([r])))
    sampler = ProblemSampler(arm=arm, clutter=0.5, max_obstacles=4, max_radius=0.1)
    problems += sampler.sample_many(5, f"adapt-nlink-{n}", range(2))
    prob, prim = _all_pairs(len(problems), 4)
    return arm, _paths(arm, 4, n), problems, prob, prim


@pytest.fixture(scope="module", params=SIZES, ids=lambda n: f"{n}links")
def case(request):
    return _case(request.param)


@pytest.fixture(scope="module")
def case7():
    return _case(7)


# ---------------------------------------------------------------- loop vs reference


def test_loop_equals_the_numpy_reference_trial_by_trial(case):
    arm, paths, problems, prob, prim = case
    kw = {"n_trials": N_TRIALS, "seed": 3, "params": PARAMS, "robot": arm_robot(arm)}
    r1, s1 = failure_rates(paths, problems, prob, prim, return_trials=True, **kw)
    r2, s2 = failure_rates_reference(paths, problems, prob, prim, **kw)
    graded = s1["colliding"] & (r1 > 0) & (r1 < 1)
    assert graded.sum() >= 2, r1  # the random trials decide some rates
    np.testing.assert_array_equal(r1, r2)
    np.testing.assert_array_equal(s1["colliding"], s2["colliding"])
    np.testing.assert_array_equal(s1["endpoint_collisions"], s2["endpoint_collisions"])
    np.testing.assert_array_equal(s1["mean_checks"], s2["mean_checks"])
    for key in ("pair", "trial", *FIELDS):
        np.testing.assert_array_equal(
            s1["trials_detail"][key], s2["trials_detail"][key], err_msg=key
        )


def test_rates_do_not_depend_on_threads_or_sharding(case):
    arm, paths, problems, prob, prim = case
    kw = {"n_trials": N_TRIALS, "params": PARAMS, "robot": arm_robot(arm)}
    full, st = failure_rates(paths, problems, prob, prim, return_trials=True, **kw)
    assert np.any(st["colliding"] & (full > 0) & (full < 1))
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        single, s1 = failure_rates(paths, problems, prob, prim, return_trials=True, **kw)
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(full, single)
    for key in (*FIELDS, "certified"):
        np.testing.assert_array_equal(st["trials_detail"][key], s1["trials_detail"][key])
    order = np.random.default_rng(1).permutation(prob.size)
    merged = np.empty_like(full)
    for idx in np.array_split(order, 3):
        merged[idx], _ = failure_rates(paths, problems, prob[idx], prim[idx], **kw)
    np.testing.assert_array_equal(full, merged)


def test_adapt_once_matches_failure_rates_and_returns_a_free_path(case7):
    arm, paths, problems, prob, prim = case7
    rates, st = failure_rates(
        paths, problems, prob, prim, n_trials=N_TRIALS, stream="online", params=PARAMS,
        robot=arm_robot(arm), return_trials=True,
    )  # fmt: skip
    d = st["trials_detail"]
    p = int(np.flatnonzero(st["colliding"] & (rates > 0) & (rates < 1))[0])
    domain = PlanarArmDomain(arm)
    for it in np.flatnonzero(d["pair"] == p):
        t = int(d["trial"][it])
        ids = {"problem_id": int(prob[p]), "primitive_id": int(prim[p]), "trial": t}
        ok, path, rounds, checks = adapt_once(
            paths[prim[p]],
            problems[prob[p]],
            stream="online",
            params=PARAMS,
            robot=arm_robot(arm),
            **ids,
        )
        assert (ok, rounds, checks) == (d["success"][it], d["rounds"][it], d["checks"][it])
        via = domain.adapt_once(
            paths[prim[p]], problems[prob[p]], seed=0, stream="online", params=PARAMS, **ids
        )
        assert via[0] == ok and via[2:] == (rounds, checks)
        np.testing.assert_array_equal(via[1], path)
        assert path.shape[1] == 7
        if ok:
            pr = problems[prob[p]]
            assert path_is_free(path, PARAMS.resolution, arm.lengths, pr.centres, pr.radii)
            np.testing.assert_array_equal(path[0], arm.start_q)
            np.testing.assert_array_equal(path[-1], arm.goal_q)
    r_dom, _ = domain.failure_rates(
        paths, problems, prob, prim, n_trials=N_TRIALS, seed=0, stream="online", params=PARAMS
    )
    np.testing.assert_array_equal(r_dom, rates)


def test_paths_must_have_the_arms_joints(case7, straight_path):
    arm, paths, problems, _, _ = case7
    robot = arm_robot(arm)
    with pytest.raises(ValueError, match=r"shape \(m, 7\)"):
        failure_rates([straight_path], problems[:1], [0], [0], n_trials=2, robot=robot)
    with pytest.raises(ValueError, match=r"shape \(m, 7\)"):
        adapt_once(straight_path, problems[0], robot=robot)
    with pytest.raises(ValueError, match=r"shape \(m, 4\)"):
        failure_rates(paths[:1], problems[:1], [0], [0], n_trials=2)
    with pytest.raises(ValueError, match=r"shape \(m, 7\)"):
        failure_rates_reference([straight_path], problems[:1], [0], [0], n_trials=2, robot=robot)


def test_diagnostics_run_on_a_seven_link_arm(case7):
    arm, paths, problems, prob, prim = case7
    d = adaptation_diagnostics(
        paths, problems, prob, prim, n_trials=4, params=AdaptParams(max_rounds=10),
        budgets=(5, 10), reference_pairs=1, reference_trials=1, robot=arm_robot(arm),
    )  # fmt: skip
    assert d["n_colliding"] > 0
    assert sum(d["histogram"]["counts"]) == d["n_colliding"]
    assert arm_of(PlanarArmDomain(arm), "the adaptation report") is arm


# ---------------------------------------------------------------- the draw rule


@pytest.mark.parametrize("n", (1, 2, 3, 4, 7, 10))
def test_the_n_normals_of_a_displacement_follow_the_draw_rule(n):
    key = np.uint64(0x1234_5678_9ABC_DEF0)
    counter = 6
    zs = []
    for p in range(math.ceil(n / 2)):  # Box-Muller pairs at counter, counter + 2, ...
        z0, z1 = normal_pair_np(key, counter + 2 * p)
        zs += [float(z0), float(z1)]
    delta, after = perturbation_np(key, counter, n, 0.1)
    np.testing.assert_array_equal(delta, 0.1 * np.array(zs[:n]))
    assert after == counter + 2 * math.ceil(n / 2)
    if n == 4:  # the paper's arm: the pairs at counter and counter + 2, advanced by 4
        a, b = normal_pair_np(key, counter), normal_pair_np(key, counter + 2)
        np.testing.assert_array_equal(delta, 0.1 * np.array([a[0], a[1], b[0], b[1]]))
        assert after == counter + 4


# ---------------------------------------------------------------- the batch check


def _batch_n(q, problem, lengths):
    tables = ObstacleTables.stack([problem], lengths).of(0)
    m = q.shape[0]
    Q = np.ascontiguousarray(q.T)
    P, acc, gap = batch_workspace_n(lengths.shape[0], m)
    hit = np.empty(m, dtype=np.bool_)
    batch_collide_n(Q, m, lengths, tables, P, acc, gap, hit)
    return hit


def _configs(g, m, n):
    """Uniform configurations and coiled ones (every joint near +-pi, the same sign), whose
    absolute link angles reach n pi."""
    uniform = g.uniform(-np.pi, np.pi, (m, n))
    sign = g.choice([-1.0, 1.0], (m, 1))
    coiled = sign * g.uniform(2.6, np.pi, (m, n))
    return np.vstack([uniform, coiled])


@pytest.mark.parametrize("n", (2, 4, 7, 10))
def test_random_configurations_match_the_exact_check(n):
    arm = Arm.with_links(n)
    g = np.random.default_rng(n)
    fractions = []
    for _ in range(12):
        k = int(g.integers(1, 9))
        problem = Problem(g.uniform(-1.2, 1.2, (k, 2)), g.uniform(0.05, 0.25, k))
        q = _configs(g, 500, n)
        expect = configs_collide(q, arm.lengths, problem.centres, problem.radii)
        np.testing.assert_array_equal(_batch_n(q, problem, arm.lengths), expect)
        fractions.append(expect.mean())
    assert sum(0.05 < f < 0.95 for f in fractions) >= 4  # many mixed outcomes


@pytest.mark.parametrize("n", (2, 4, 7, 10))
def test_grazing_contacts_match_the_exact_check(n):
    """Discs at distances from a link within and around the band's width from contact."""
    arm = Arm.with_links(n)
    g = np.random.default_rng(10 + n)
    q = _configs(g, 2 * CHUNK + 3, n)
    joints = joint_positions(q, arm.lengths)  # (m, n + 1, 2)
    n_inside = 0
    for off in (-1e-5, -1e-8, 0.0, 1e-8, 1e-5, 1e-3):
        for i in range(q.shape[0]):
            link = int(g.integers(0, n))
            a, b = joints[i, link], joints[i, link + 1]
            foot = a + g.uniform(0.2, 0.8) * (b - a)
            normal = np.array([-(b - a)[1], (b - a)[0]]) / np.linalg.norm(b - a)
            r = float(g.uniform(0.02, 0.15))
            problem = Problem((foot + (r + off) * normal)[None, :], np.array([r]))
            one = q[i : i + 1]
            expect = configs_collide(one, arm.lengths, problem.centres, problem.radii)
            assert _batch_n(one, problem, arm.lengths)[0] == expect[0], (off, i)
            n_inside += abs(2 * r * off) < CONTACT_BAND
    assert n_inside > 0  # the exact fallback was exercised


def test_the_n_link_batch_equals_the_four_link_batch():
    g = np.random.default_rng(4)
    lengths = DEFAULT_ARM.lengths
    for _ in range(8):
        k = int(g.integers(1, 9))
        problem = Problem(g.uniform(-1.2, 1.2, (k, 2)), g.uniform(0.05, 0.25, k))
        q = _configs(g, 300, 4)
        tables = ObstacleTables.stack([problem], lengths).of(0)
        Q = np.ascontiguousarray(q.T)
        P, gap = batch_workspace(q.shape[0])
        hit = np.empty(q.shape[0], dtype=np.bool_)
        batch_collide(Q, q.shape[0], lengths, tables, P, gap, hit)
        np.testing.assert_array_equal(_batch_n(q, problem, lengths), hit)


# ---------------------------------------------------------------- 4 links: both batches


def test_both_batch_checks_give_the_same_trials_on_four_links(tiny_library):
    """The loop with the n-link batch check and with the 4-link one: the same first checks,
    trials, rounds, checks and final control points."""
    paths, problems = tiny_library
    params = AdaptParams(max_rounds=15)
    prob, prim = _all_pairs(len(problems), len(paths))
    four, generic = arm_robot(DEFAULT_ARM), arm_robot(DEFAULT_ARM, four_link_batch=False)
    assert type(four.kernel) is not type(generic.kernel)
    tables, packed, pairs = pack_pairs(paths, problems, prob, prim, four, params.resolution)
    firsts = []
    for robot in (four, generic):
        free, bad, chk = (
            np.zeros(prob.size, bool),
            np.zeros(prob.size, bool),
            np.zeros(prob.size, np.int64),
        )
        pairs_initially_free(robot.kernel, pairs, packed, tables, params.resolution, free, bad, chk)
        firsts.append((free, bad, chk))
    for a, b in zip(*firsts, strict=True):
        np.testing.assert_array_equal(a, b)
    cp = np.flatnonzero(~firsts[0][0] & ~firsts[0][1])
    assert cp.size >= 5
    items = Trials(
        np.repeat(cp, 6).astype(np.int64), np.tile(np.arange(6, dtype=np.int64), cp.size)
    )
    settings = TrialSettings.build(params, four.lower, four.upper)
    skey = seed_key(2, "fast-vs-generic")
    outs = []
    for robot in (four, generic):
        out = TrialOutcomes.empty(items.pair.size)
        run_trials(robot.kernel, items, pairs, packed, tables, skey, settings, out)
        outs.append(out)
    for name, a, b in zip(TrialOutcomes._fields, *outs, strict=True):
        np.testing.assert_array_equal(a, b, err_msg=name)
    assert outs[0].success.any() and not outs[0].success.all()
    # one trial on its own: the same trial, rounds, checks and final control points
    p = int(cp[0])
    one = ObstacleTables.stack([problems[prob[p]]], DEFAULT_ARM.lengths).of(0)
    key = np.uint64(trial_key(skey, np.uint64(prob[p]), np.uint64(prim[p]), np.uint64(1)))
    dense = densify(paths[prim[p]], params.resolution)
    C4, Cn = dense.copy(), dense.copy()
    assert adapt_trial(four.kernel, one, C4, key, settings) == adapt_trial(
        generic.kernel, one, Cn, key, settings
    )
    np.testing.assert_array_equal(C4, Cn)


# ---------------------------------------------------------------- collision counting


def test_the_n_link_count_equals_the_four_link_count(tiny_library):
    paths, problems = tiny_library
    lengths = np.ascontiguousarray(DEFAULT_ARM.lengths)
    dense = [densify(p, 0.05) for p in paths]
    Q = np.ascontiguousarray(np.concatenate(dense))
    offsets = np.concatenate([[0], np.cumsum([d.shape[0] for d in dense])]).astype(np.int64)
    cand = np.arange(len(paths), dtype=np.int64)
    for problem in problems:
        tables = obstacle_tables(lengths, problem.centres, problem.radii)
        a, b = np.zeros(cand.size, np.int64), np.zeros(cand.size, np.int64)
        count_invalid_states(Q, offsets, cand, lengths, *tables, a)
        count_invalid_states_q(Q, offsets, cand, lengths, *tables, b)
        np.testing.assert_array_equal(a, b)


def test_collision_count_selectors_on_a_seven_link_arm(case7):
    arm, paths, problems, _, _ = case7
    res = 0.05
    domain = PlanarArmDomain(arm)
    idx, invalid, seconds = FullScanSelector(resolution=res).select_problems(
        paths, problems, domain
    )
    counts = np.array(
        [
            [int(path_collision_mask(q, res, arm.lengths, p.centres, p.radii).sum()) for q in paths]
            for p in problems
        ]
    )
    assert counts.max() > 0  # the scan counts real collisions
    np.testing.assert_array_equal(idx, counts.argmin(axis=1))  # ties: the lowest index
    np.testing.assert_array_equal(invalid, counts.min(axis=1))
    assert seconds.shape == (len(problems),)
    light = LightningSelector(n_candidates=len(paths), random_state=3).select_problems(
        paths, problems, arm
    )
    np.testing.assert_array_equal(light[0], idx)
    np.testing.assert_array_equal(light[1], invalid)
    few = LightningSelector(n_candidates=2).select_problems(paths, problems, arm)
    assert np.all(few[1] >= invalid)
    with pytest.raises(ValueError, match=r"shape \(m, 7\)"):
        FullScanSelector().select_problems([np.zeros((3, 4))], problems, arm)
