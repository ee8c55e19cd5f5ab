"""The measured online pipeline and the from-scratch baselines (issue 4, part 4)."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.baselines import FullScanSelector, LightningSelector
from primsel.learners import EuclideanSelector
from primsel.motion.adaptation import AdaptParams
from primsel.motion.arm import path_is_free
from primsel.motion.online import (
    make_select_fn,
    plan_rrtconnect,
    run_online,
    run_planner_baseline,
    summarize,
)
from primsel.motion.problems import Problem, features


@pytest.fixture(scope="module")
def hand_case(arm):
    """Two hand-made library paths and three problems.

    Library: the straight start-goal sweep and a sweep with the elbow raised midway.
    Problems: 0 far below the arm (both paths are free: adapts in round 0); 1 a large
    obstacle on the upper sweep that both paths cross and that a local deformation cannot
    clear (failure rate 1 over 50 trials, checked below), but PRM* solves; 2 the base
    blocker (unsolvable: joint 1 must pass pi/2 through it).
    """
    straight = np.stack([arm.start_q, arm.goal_q])
    mid = 0.5 * (arm.start_q + arm.goal_q) + np.array([0.0, 0.3, -0.3, 0.0])
    bent = np.stack([arm.start_q, mid, arm.goal_q])
    problems = [
        Problem(np.array([[0.0, -0.9]]), np.array([0.1])),
        Problem(np.array([[0.0, 0.75]]), np.array([0.2])),
        Problem(np.array([[0.0, 0.2]]), np.array([0.1])),
    ]
    return [straight, bent], problems


def _check_paths(out, problems, arm):
    for i, p in enumerate(out["paths"]):
        if out["success"][i]:
            assert path_is_free(p, 0.05, arm.lengths, problems[i].centres, problems[i].radii)
        else:
            assert p is None and np.isnan(out["path_length"][i])


def test_online_pipeline_exercises_the_fallback(hand_case, arm):
    from primsel.motion.adaptation import failure_rates

    paths, problems = hand_case
    rates, _ = failure_rates(paths, problems, [1, 1], [0, 1], n_trials=50)
    assert np.all(rates == 1.0)  # problem 1: no primitive adapts
    out = run_online(
        lambda i: 0,
        problems,
        [10, 11, 12],
        None,
        paths,
        arm,
        plan_time_s=0.2,
        seed=3,
        return_paths=True,
    )
    np.testing.assert_array_equal(out["problem_id"], [10, 11, 12])
    np.testing.assert_array_equal(out["adapt_success"], [True, False, False])
    np.testing.assert_array_equal(out["fallback_ran"], [False, True, True])
    np.testing.assert_array_equal(out["fallback_success"], [False, True, False])
    np.testing.assert_array_equal(out["success"], [True, True, False])
    assert out["adapt_rounds"][0] == 0 and out["fallback_s"][0] == 0.0
    assert out["fallback_s"][1] >= 0.15  # PRM* runs for its time limit
    np.testing.assert_allclose(out["total_s"], out["select_s"] + out["adapt_s"] + out["fallback_s"])
    assert np.isclose(out["path_length"][0], np.linalg.norm(arm.goal_q - arm.start_q))
    _check_paths(out, problems, arm)


def test_online_without_fallback_and_with_rrtconnect(hand_case, arm):
    paths, problems = hand_case
    none = run_online(lambda i: 1, problems, None, None, paths, arm, fallback=None)
    np.testing.assert_array_equal(none["success"], [True, False, False])
    assert not none["fallback_ran"].any()
    rrt = run_online(
        lambda i: 1,
        problems,
        None,
        None,
        paths,
        arm,
        fallback="rrtconnect",
        plan_time_s=0.2,
        return_paths=True,
    )
    np.testing.assert_array_equal(rrt["success"], [True, True, False])
    _check_paths(rrt, problems, arm)


def test_online_with_feature_and_collision_count_selectors(hand_case, arm):
    paths, problems = hand_case
    X = features(problems)
    P = features([Problem(np.array([[0.0, -0.9]]), np.array([0.1]))] * 2) + np.array([[0], [1]])
    sel = EuclideanSelector().fit(P, X, np.zeros((3, 2)))
    feat = run_online(sel, problems, None, X, paths, arm, plan_time_s=0.1)
    np.testing.assert_array_equal(feat["selected"], sel.select(X))
    assert np.all(feat["select_s"] > 0)
    scan = run_online(FullScanSelector(), problems, None, None, paths, arm, plan_time_s=0.1)
    np.testing.assert_array_equal(scan["selected"], [0, 0, 0])  # ties -> lowest index
    np.testing.assert_array_equal(scan["success"], [True, True, False])


def test_collision_count_adapter_matches_select_problems(tiny_library, arm):
    paths, problems = tiny_library
    ids = np.arange(100, 100 + len(problems))
    for selector in (FullScanSelector(), LightningSelector(n_candidates=2, random_state=4)):
        want, _, _ = selector.select_problems(paths, problems, arm, query_ids=ids)
        fn = make_select_fn(selector, paths=paths, problems=problems, arm=arm, query_ids=ids)
        np.testing.assert_array_equal([fn(i) for i in range(len(problems))], want)


def test_online_on_the_tiny_library(tiny_library, arm):
    paths, problems = tiny_library
    fast = AdaptParams(max_rounds=5)
    out = run_online(
        FullScanSelector(),
        problems[:4],
        None,
        None,
        paths,
        arm,
        adapt_params=fast,
        plan_time_s=0.1,
        return_paths=True,
    )
    assert out["success"].shape == (4,)
    assert np.all(out["fallback_ran"] == ~out["adapt_success"])
    _check_paths(out, problems[:4], arm)


def test_rrtconnect_returns_a_collision_free_path(arm):
    easy = Problem(np.array([[0.0, 0.8]]), np.array([0.15]))
    r = plan_rrtconnect(easy, arm, seed=1, time_limit_s=1.0)
    assert r.solved and r.verified
    assert path_is_free(r.path, 0.05, arm.lengths, easy.centres, easy.radii)
    np.testing.assert_array_equal(r.path[0], arm.start_q)
    np.testing.assert_array_equal(r.path[-1], arm.goal_q)
    assert r.seconds < 0.5  # first solution, not the cap


def test_planner_baselines_and_summary(hand_case, arm):
    _, problems = hand_case
    prm = run_planner_baseline(problems, arm, "prmstar", time_limit_s=0.1, seed=2)
    rrt = run_planner_baseline(problems, arm, "rrtconnect", time_limit_s=0.2, seed=2)
    np.testing.assert_array_equal(prm["success"], [True, True, False])
    np.testing.assert_array_equal(rrt["success"], [True, True, False])
    assert np.all(prm["total_s"] >= 0.09)
    assert np.all(rrt["total_s"][:2] < 0.1)
    rows = {r["method"]: r for r in summarize({"prmstar": prm, "rrtconnect": rrt})}
    assert rows["prmstar"]["path_ratio_median"] == 1.0
    assert rows["rrtconnect"]["speedup_vs_prmstar"] > 1.0
    assert rows["rrtconnect"]["success_rate"] == pytest.approx(2 / 3)


def test_bad_inputs(hand_case, arm):
    paths, problems = hand_case
    with pytest.raises(ValueError, match="planner"):
        run_planner_baseline(problems, arm, "rrtstar")
    with pytest.raises(ValueError, match="planner"):
        run_online(lambda i: 0, problems, None, None, paths, arm, fallback="bitstar")
    with pytest.raises(ValueError, match="problem_ids"):
        run_online(lambda i: 0, problems, [1, 2], None, paths, arm)
    with pytest.raises(ValueError, match="not a library path"):
        run_online(lambda i: 5, problems, None, None, paths, arm, warmup=False)
    with pytest.raises(ValueError, match="features X"):
        run_online(EuclideanSelector(), problems, None, None, paths, arm)
    with pytest.raises(TypeError, match="selector"):
        run_online(3, problems, None, None, paths, arm)
    with pytest.raises(TypeError, match="Problem"):
        run_online(lambda i: 0, [np.zeros(3)], None, None, paths, arm)
    with pytest.raises(ValueError, match="plan_time_s"):
        run_online(lambda i: 0, problems, None, None, paths, arm, plan_time_s=0)
