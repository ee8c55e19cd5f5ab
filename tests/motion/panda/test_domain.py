"""The Panda on MotionBenchMaker as a motion domain: splits, features, packing, checks,
retargeted adaptation."""

import numpy as np
import pytest

from primsel.motion.adaptation import AdaptParams, failure_rates
from primsel.motion.adaptation.reference import failure_rates_reference
from primsel.motion.domain import MotionDomain, domain_config, make_domain
from primsel.motion.panda.checks import config_collides
from primsel.motion.panda.oracle import collisions_np
from primsel.motion.panda.robot import panda_model
from primsel.motion.panda.scenes import INVALID_PROBLEMS, PandaScene
from primsel.motion.panda.splits import split, valid_indices

PARAMS = AdaptParams(resolution=1 / 32, max_rounds=12)


@pytest.fixture(scope="module")
def domain():
    return make_domain({"domain": "panda_mbm", "panda": {"scenario": "bookshelf_tall"}})


def test_the_registry_builds_the_domain_without_the_disc_settings(domain):
    assert isinstance(domain, MotionDomain) and domain.name == "panda_mbm"
    cfg = {"domain": "panda_mbm", "panda": {"scenario": "box"}, "problems": {"grid": 10}}
    assert "problems" not in domain_config(cfg)
    assert make_domain(domain_config(cfg)).scenario == "box"
    with pytest.raises(ValueError, match="leave test problems"):
        make_domain({"domain": "panda_mbm", "panda": {"scenario": "box", "split": {"train": 60}}})
    with pytest.raises(ValueError, match="unknown scenario"):
        make_domain({"domain": "panda_mbm", "panda": {"scenario": "kitchen"}})


def test_splits_are_disjoint_keyed_by_seed_and_leave_out_the_invalid_problems():
    parts = split("table_pick", 0, 40, 30)
    assert [p.size for p in parts.values()] == [40, 30, 29]
    union = np.concatenate(list(parts.values()))
    assert sorted(union) == sorted(valid_indices("table_pick"))
    assert not set(INVALID_PROBLEMS["table_pick"]) & set(union)
    again, other = split("table_pick", 0, 40, 30), split("table_pick", 1, 40, 30)
    assert all(np.array_equal(parts[k], again[k]) for k in parts)
    assert not np.array_equal(parts["library"], other["library"])
    # a smaller first part moves the cut, not the order
    np.testing.assert_array_equal(split("table_pick", 0, 10, 30)["library"], parts["library"][:10])


def test_pools_draw_their_part_in_order(domain):
    parts = domain.split(3)
    for stream in ("library", "train", "test"):
        got = [p.index for p in domain.sample_many(3, stream, range(3))]
        assert got == list(parts[stream][:3])
        assert all(p.scenario == "bookshelf_tall" for p in domain.sample_many(3, stream, [0]))
    with pytest.raises(ValueError, match="the test part has 30 problems"):
        domain.sample(3, "test", 30)
    with pytest.raises(ValueError, match="stream"):
        domain.sample(3, "online", 0)


def _sampled_surface_distance(problem, x, per_axis=60):
    """Oracle: the least distance from x to points sampled on every obstacle, 0 inside."""
    best = np.inf
    for c, axes, h in zip(problem.box_centre, problem.box_axes, problem.box_half, strict=True):
        local = axes @ (x - c)
        if np.all(np.abs(local) <= h):
            return 0.0
        u = np.linspace(-1.0, 1.0, per_axis)
        for k in range(3):  # the two faces normal to local axis k
            i, j = [a for a in range(3) if a != k]
            gi, gj = np.meshgrid(u * h[i], u * h[j])
            for sign in (-1.0, 1.0):
                pts = np.zeros((gi.size, 3))
                pts[:, i], pts[:, j], pts[:, k] = gi.ravel(), gj.ravel(), sign * h[k]
                best = min(best, np.min(np.linalg.norm(pts - local, axis=1)))
    for a, b, r in zip(problem.capsule_a, problem.capsule_b, problem.capsule_radius, strict=True):
        seg = a + np.linspace(0.0, 1.0, 2000)[:, None] * (b - a)
        best = min(best, max(np.min(np.linalg.norm(seg - x, axis=1)) - r, 0.0))
    return best


def test_grid_features_are_the_distances_to_the_nearest_obstacle_then_the_goal(domain):
    problem = domain.sample(0, "train", 0)
    X = domain.features([problem])[0]
    grid = domain.feature_grid()
    assert grid.shape == (100, 3) and X.shape == (107,)
    np.testing.assert_array_equal(X[100:], problem.goal)
    g = np.random.default_rng(1)
    for v in g.choice(100, size=12, replace=False):
        # the sampled surface is at most a sample spacing (< 3 cm / 59) off
        assert X[v] == pytest.approx(_sampled_surface_distance(problem, grid[v]), abs=2e-3)
    varying = make_domain({"domain": "panda_mbm", "panda": {"scenario": "table_under_pick"}})
    p = varying.sample(0, "test", 0)
    Xs = varying.features([p])[0]
    assert Xs.shape == (114,)
    np.testing.assert_array_equal(Xs[107:], p.start)


def test_packed_problems_unpack_to_the_same_scenes(domain):
    problems = domain.sample_many(0, "test", range(4))
    packed = domain.pack_problems(problems)
    assert all(a.shape[0] == 4 for a in packed.values())  # the study slices pools by row
    # the leading rows are the leading problems (how the study cuts a library to size)
    head = domain.unpack_problems({k: a[:2] for k, a in packed.items()})
    assert [p.index for p in head] == [p.index for p in problems[:2]]
    back = domain.unpack_problems(packed)
    kernel = panda_model().kernel()
    g = np.random.default_rng(2)
    Q = g.uniform(panda_model().lower, panda_model().upper, size=(40, 7))
    for a, b in zip(problems, back, strict=True):
        assert (a.index, a.scenario) == (b.index, b.scenario)
        for key in ("start", "goal", "box_centre", "box_axes", "box_half", "capsule_radius"):
            np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
        sa, sb = PandaScene.of(a), PandaScene.of(b)
        assert [config_collides(kernel, sa, q) for q in Q] == [
            config_collides(kernel, sb, q) for q in Q
        ]


def test_planning_checkers_decide_as_the_numpy_oracle(domain):
    problem = domain.sample(0, "library", 0)
    state_free, motion_free = domain.checkers(problem, 1 / 32)
    model = panda_model()
    g = np.random.default_rng(3)
    Q = np.clip(problem.start + g.normal(0, 0.6, (60, 7)), model.lower, model.upper)
    hits = collisions_np(model, problem, Q)
    assert 0 < hits.sum() < len(Q)
    assert [state_free(q) for q in Q] == list(~hits)
    start, goal = domain.endpoints(problem)
    assert state_free(start) and state_free(goal)
    assert motion_free(start, goal) == motion_free(goal, start)
    assert not domain.path_is_valid(np.stack([start, model.upper + 0.1]), problem, 1 / 32)


def test_failure_rates_retarget_each_pair_and_equal_the_numpy_reference(domain):
    """Grouped by problem in the domain, pair by pair in the reference: the same trials."""
    library = domain.sample_many(0, "library", range(3))
    problems = domain.sample_many(0, "test", range(2))
    paths = [np.stack([p.start, p.goal]) for p in library]  # straight stored paths
    prob = np.array([0, 1, 0, 1, 0])
    prim = np.array([0, 0, 1, 2, 2])
    kw = {"n_trials": 4, "seed": 5, "stream": "test", "params": PARAMS}
    rates, stats = domain.failure_rates(paths, problems, prob, prim, **kw)
    for p in range(prob.size):
        i, j = prob[p], prim[p]
        own = [None] * len(paths)
        own[j] = domain.retarget(paths[j], problems[i])
        np.testing.assert_array_equal(own[j][[0, -1]], [problems[i].start, problems[i].goal])
        ref, ref_stats = failure_rates_reference(
            own, problems, [i], [j], robot=domain.robot(), **kw
        )
        assert rates[p] == ref[0]
        for key in ("colliding", "mean_checks", "mean_rounds"):
            assert stats[key][p] == ref_stats[key][0], key
    assert stats["colliding"].any() and stats["trials"] == 4 * stats["colliding"].sum()
    assert stats["n_pairs"] == 5
    # the grouping changes no number: one pair alone gives its rate in the group
    alone, _ = failure_rates(
        [None, None, domain.retarget(paths[2], problems[1])],
        problems,
        [1],
        [2],
        robot=domain.robot(),
        **kw,
    )
    assert alone[0] == rates[3]


def test_adapt_once_is_a_trial_of_the_retargeted_path(domain):
    library = domain.sample(0, "library", 1)
    problem = domain.sample(0, "test", 1)
    path = np.stack([library.start, library.goal])
    ok, dense, rounds, checks = domain.adapt_once(
        path, problem, seed=5, stream="test", problem_id=1, primitive_id=1, trial=0,
        params=PARAMS,
    )  # fmt: skip
    np.testing.assert_array_equal(dense[[0, -1]], [problem.start, problem.goal])
    assert rounds <= PARAMS.max_rounds and checks > 0
    if ok:
        assert not collisions_np(panda_model(), problem, dense).any()


def test_the_full_scan_counts_invalid_states_of_retargeted_paths_as_the_oracle(domain):
    from primsel.motion.collision import densify
    from primsel.selection.registry import make_selector

    library = domain.sample_many(0, "library", range(4))
    problems = domain.sample_many(0, "test", range(3))
    paths = [np.stack([p.start, p.goal]) for p in library]
    scan = make_selector("fullscan", resolution=0.05)
    idx, invalid, _ = scan.select_problems(paths, problems, domain)
    model = panda_model()
    for i, problem in enumerate(problems):
        counts = [
            int(collisions_np(model, problem, densify(domain.retarget(p, problem), 0.05)).sum())
            for p in paths
        ]
        assert invalid[i] == min(counts) and idx[i] == int(np.argmin(counts))
    assert max(invalid) > 0  # graded: some chosen path still collides
    lightning = make_selector("lightning", n_candidates=2, random_state=0)
    li, _, _ = lightning.select_problems(paths, problems, domain)
    assert all(0 <= j < len(paths) for j in li)
