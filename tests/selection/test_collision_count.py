"""Lightning-style retrieval and the full collision scan (not from the paper)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from primsel.motion.arm import Arm
from primsel.motion.collision import path_collision_mask
from primsel.motion.planar_arm import ProblemSampler
from primsel.motion.problems import Problem
from primsel.selection import LEARNERS
from primsel.selection.collision_count import (
    CollisionCountSelector,
    FullScanSelector,
    LightningSelector,
)
from primsel.selection.registry import SELECTORS, make_selector

RES = 0.05


@pytest.fixture(scope="module")
def arm():
    return Arm()


@pytest.fixture(scope="module")
def two_paths(arm):
    """The straight start-goal sweep over the top, and a path that folds the arm to pass."""
    s, g = arm.start_q, arm.goal_q
    f = 2.9
    folded = np.stack(
        [
            s,
            [math.pi / 4, -f, f, -f],
            [3 * math.pi / 4, -f, f, -f],
            [3 * math.pi / 4, math.pi / 4, f, -f],
            g,
        ]
    )
    return [np.stack([s, g]), folded]


def _n_invalid(path, problem, arm):
    return int(path_collision_mask(path, RES, arm.lengths, problem.centres, problem.radii).sum())


def test_full_scan_picks_a_free_path_when_one_exists(two_paths, arm):
    blocks_straight = Problem(np.array([[0.0, 0.8]]), np.array([0.15]))
    far_away = Problem(np.array([[0.0, -1.1]]), np.array([0.05]))
    # preconditions of the hand-built scene
    assert _n_invalid(two_paths[0], blocks_straight, arm) > 0
    assert _n_invalid(two_paths[1], blocks_straight, arm) == 0
    assert _n_invalid(two_paths[0], far_away, arm) == _n_invalid(two_paths[1], far_away, arm) == 0

    idx, invalid, seconds = FullScanSelector(resolution=RES).select_problems(
        two_paths, [blocks_straight, far_away], arm
    )
    assert idx.tolist() == [1, 0]  # the free one; on a tie the lowest index
    assert invalid.tolist() == [0, 0]
    assert seconds.shape == (2,) and np.all(seconds > 0)


def test_full_scan_counts_match_the_readable_check(two_paths, arm):
    sampler = ProblemSampler()
    problems = sampler.sample_many(11, "baselines-test", range(12))
    problems.append(Problem(np.array([[0.0, 0.12]]), np.array([0.05])))  # blocks both
    idx, invalid, _ = CollisionCountSelector(None, resolution=RES).select_problems(
        two_paths, problems, arm
    )
    for i, p in enumerate(problems):
        counts = [_n_invalid(path, p, arm) for path in two_paths]
        assert idx[i] == int(np.argmin(counts))
        assert invalid[i] == min(counts)
    assert invalid[-1] > 0  # nothing free: still the fewest invalid states


@pytest.fixture(scope="module")
def small_library(two_paths, arm):
    """12 paths: the two above and 10 random waypoint paths from start to goal."""
    r = np.random.default_rng(2)
    paths = list(two_paths)
    s, g = arm.start_q, arm.goal_q
    for _ in range(10):
        t = np.linspace(0.0, 1.0, 5)[1:-1, None]
        mid = s + t * (g - s) + r.normal(0.0, 0.8, (3, 4))
        paths.append(np.vstack([s, np.clip(mid, -math.pi, math.pi), g]))
    problems = ProblemSampler().sample_many(4, "baselines-lightning", range(15))
    return paths, problems


@pytest.mark.parametrize("extra", [0, 5])
def test_lightning_with_the_whole_library_is_the_full_scan(small_library, arm, extra):
    paths, problems = small_library
    full = FullScanSelector(resolution=RES).select_problems(paths, problems, arm)
    light = LightningSelector(n_candidates=len(paths) + extra, random_state=9).select_problems(
        paths, problems, arm
    )
    assert np.array_equal(full[0], light[0])
    assert np.array_equal(full[1], light[1])


def test_lightning_is_deterministic_and_seeded(small_library, arm):
    paths, problems = small_library
    m = len(paths)
    a, b, c = (LightningSelector(n_candidates=4, random_state=s) for s in (0, 0, 1))
    cand_a = [a.candidates(m, q).tolist() for q in range(20)]
    assert cand_a == [b.candidates(m, q).tolist() for q in range(20)]
    assert cand_a != [c.candidates(m, q).tolist() for q in range(20)]
    assert all(len(set(x)) == 4 and x == sorted(x) for x in cand_a)
    assert len({tuple(x) for x in cand_a}) > 1  # keyed by the query id too

    res_a = a.select_problems(paths, problems, arm)
    res_b = b.select_problems(paths, problems, arm)
    assert np.array_equal(res_a[0], res_b[0]) and np.array_equal(res_a[1], res_b[1])
    # the chosen path is among the query's candidates and the best of them
    for i, p in enumerate(problems):
        cand = a.candidates(m, i)
        assert res_a[0][i] in cand
        assert res_a[1][i] == min(_n_invalid(paths[j], p, arm) for j in cand)
    # a query keeps its candidates in another batch (stable ids)
    sub = a.select_problems(paths, problems[5:8], arm, query_ids=[5, 6, 7])
    assert np.array_equal(sub[0], res_a[0][5:8])


def test_lightning_never_beats_the_full_scan(small_library, arm):
    paths, problems = small_library
    full = FullScanSelector().select_problems(paths, problems, arm)
    light = LightningSelector(n_candidates=3).select_problems(paths, problems, arm)
    assert np.all(light[1] >= full[1])


def test_collision_count_validates_inputs(two_paths, arm):
    p = Problem(np.array([[0.0, 0.8]]), np.array([0.15]))
    sel = FullScanSelector()
    with pytest.raises(ValueError, match="n_candidates"):
        CollisionCountSelector(n_candidates=0)
    with pytest.raises(ValueError, match="integer n_candidates"):
        LightningSelector(n_candidates=None)
    with pytest.raises(ValueError, match="resolution"):
        FullScanSelector(resolution=0.0)
    with pytest.raises(ValueError, match="random_state"):
        LightningSelector(random_state=-1)
    with pytest.raises(ValueError, match="non-empty"):
        sel.select_problems([], [p], arm)
    with pytest.raises(ValueError, match="None"):
        sel.select_problems([two_paths[0], None], [p], arm)
    with pytest.raises(ValueError, match="shape"):
        sel.select_problems([np.zeros((3, 2))], [p], arm)
    with pytest.raises(TypeError, match="Problem"):
        sel.select_problems(two_paths, [np.zeros((1, 2))], arm)
    with pytest.raises(TypeError, match="Arm"):
        sel.select_problems(two_paths, [p], None)
    with pytest.raises(ValueError, match="query ids"):
        sel.select_problems(two_paths, [p], arm, query_ids=[0, 1])
    with pytest.raises(ValueError, match="query ids"):
        sel.select_problems(two_paths, [p], arm, query_ids=[-1])


def test_registry_names():
    extra = {n for n, e in SELECTORS.items() if not e.in_paper}
    predictors = {"constant", "cost_ridge", "cost_boosted", "cost_pairwise"}
    assert extra == {"nca_global", *predictors, "lightning", "fullscan"}
    assert not extra & set(LEARNERS)
    assert make_selector("lightning").n_candidates == 10
    assert make_selector("fullscan").n_candidates is None
