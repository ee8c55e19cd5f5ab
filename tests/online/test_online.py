"""The measured online pipeline, the from-scratch baselines and their summaries."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from primsel.io import write_csv
from primsel.motion.adaptation import AdaptParams
from primsel.motion.certify import path_is_certified
from primsel.motion.collision import densify, path_is_free
from primsel.motion.features import features
from primsel.motion.planning import plan
from primsel.motion.point_robot import PointDiscDomain
from primsel.motion.problems import Problem
from primsel.online import (
    make_select_fn,
    online_rows,
    online_summary,
    run_online,
    run_planner_baseline,
    speedup_interval,
    study_inputs,
    summarize,
)
from primsel.report.online import online_markdown, outcomes, plot_online_times
from primsel.selection import EuclideanSelector
from primsel.selection.collision_count import FullScanSelector, LightningSelector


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
            assert path_is_certified(p, arm.lengths, problems[i].centres, problems[i].radii)
        else:
            assert p is None and np.isnan(out["path_length"][i])


def test_online_pipeline_exercises_the_fallback(hand_case, arm, arm_domain):
    from primsel.motion.adaptation import AdaptParams, failure_rates

    paths, problems = hand_case
    budget = AdaptParams(max_rounds=25)  # a fixed budget: the case does not follow the default
    rates, _ = failure_rates(paths, problems, [1, 1], [0, 1], n_trials=50, params=budget)
    assert np.all(rates == 1.0)  # problem 1: no primitive adapts within the budget
    out = run_online(
        lambda i: 0,
        problems,
        [10, 11, 12],
        None,
        paths,
        arm_domain,
        seed=3,
        return_paths=True,
        fallback_vertices=400,  # a fixed roadmap: the outcome does not depend on machine speed
        adapt_params=budget,
    )
    np.testing.assert_array_equal(out["problem_id"], [10, 11, 12])
    np.testing.assert_array_equal(out["adapt_success"], [True, False, False])
    np.testing.assert_array_equal(out["fallback_ran"], [False, True, True])
    np.testing.assert_array_equal(out["fallback_success"], [False, True, False])
    np.testing.assert_array_equal(out["success"], [True, True, False])
    assert out["adapt_rounds"][0] == 0 and out["fallback_s"][0] == 0.0
    assert out["fallback_s"][1] > 0 and out["fallback_solve_s"][1] > 0
    np.testing.assert_allclose(out["total_s"], out["select_s"] + out["adapt_s"] + out["fallback_s"])
    assert np.isclose(out["path_length"][0], np.linalg.norm(arm.goal_q - arm.start_q))
    _check_paths(out, problems, arm)


def test_online_without_fallback_and_with_rrtconnect(hand_case, arm, arm_domain):
    paths, problems = hand_case
    none = run_online(lambda i: 1, problems, None, None, paths, arm_domain, fallback=None)
    np.testing.assert_array_equal(none["success"], [True, False, False])
    assert not none["fallback_ran"].any()
    rrt = run_online(
        lambda i: 1,
        problems,
        None,
        None,
        paths,
        arm_domain,
        fallback="rrtconnect",
        plan_time_s=5.0,  # a cap: RRTConnect stops at its first solution
        return_paths=True,
    )
    np.testing.assert_array_equal(rrt["success"], [True, True, False])
    _check_paths(rrt, problems, arm)


def test_online_with_feature_and_collision_count_selectors(hand_case, arm_domain):
    paths, problems = hand_case
    X = features(problems)
    P = features([Problem(np.array([[0.0, -0.9]]), np.array([0.1]))] * 2) + np.array([[0], [1]])
    sel = EuclideanSelector().fit(P, X, np.zeros((3, 2)))
    feat = run_online(sel, problems, None, X, paths, arm_domain, fallback_vertices=400)
    np.testing.assert_array_equal(feat["selected"], sel.select(X))
    assert np.all(feat["select_s"] > 0)
    scan = run_online(
        FullScanSelector(), problems, None, None, paths, arm_domain, fallback_vertices=400
    )
    np.testing.assert_array_equal(scan["selected"], [0, 0, 0])  # ties -> lowest index
    np.testing.assert_array_equal(scan["success"], [True, True, False])


def test_collision_count_adapter_matches_select_problems(tiny_library, arm, arm_domain):
    paths, problems = tiny_library
    ids = np.arange(100, 100 + len(problems))
    for selector in (FullScanSelector(), LightningSelector(n_candidates=2, random_state=4)):
        want, _, _ = selector.select_problems(paths, problems, arm, query_ids=ids)
        fn = make_select_fn(
            selector, paths=paths, problems=problems, domain=arm_domain, query_ids=ids
        )
        np.testing.assert_array_equal([fn(i) for i in range(len(problems))], want)


def test_online_on_the_tiny_library(tiny_library, arm, arm_domain):
    paths, problems = tiny_library
    fast = AdaptParams(max_rounds=5)
    out = run_online(
        FullScanSelector(),
        problems[:4],
        None,
        None,
        paths,
        arm_domain,
        adapt_params=fast,
        plan_time_s=0.1,
        return_paths=True,
    )
    assert out["success"].shape == (4,)
    assert np.all(out["fallback_ran"] == ~out["adapt_certified"])
    assert not np.any(out["adapt_certified"] & ~out["adapt_success"])
    _check_paths(out, problems[:4], arm)


def _between_samples_disc(arm):
    """A 1 cm disc on the tip mid-way between two configurations of the straight start-goal
    path densified at e = 0.05: free at every sample, hit by the motion between them."""
    dense = densify(np.stack([arm.start_q, arm.goal_q]), 0.05)
    mid = 0.5 * (dense[10] + dense[11])
    centre = arm.joint_positions(mid)[-1]
    return Problem(centre[None, :], np.array([0.01]))


def test_uncertified_adaptation_falls_back_and_is_counted(hand_case, arm, arm_domain):
    paths, _ = hand_case
    problem = _between_samples_disc(arm)
    straight = paths[0]
    assert path_is_free(straight, 0.05, arm.lengths, problem.centres, problem.radii)
    assert not path_is_certified(straight, arm.lengths, problem.centres, problem.radii)
    out = run_online(
        lambda i: 0,
        [problem],
        None,
        None,
        paths,
        arm_domain,
        seed=3,
        return_paths=True,
        fallback_vertices=400,
    )
    # the adaptation succeeds at e in round 0 (the sampled checks miss the disc) ...
    assert out["adapt_success"][0] and out["adapt_rounds"][0] == 0
    # ... but its path is not certified, so the planner runs and its path is the solution
    assert not out["adapt_certified"][0]
    assert out["fallback_ran"][0] and out["fallback_success"][0] and out["success"][0]
    _check_paths(out, [problem], arm)
    assert not np.array_equal(out["paths"][0], densify(straight, 0.05))
    base = run_planner_baseline([problem], arm_domain, time_limit_s=0.2)
    rows = summarize({"prmstar": base, "pipe": out}, "prmstar")
    assert [r["n_uncertified"] for r in rows] == [0, 1]
    assert rows[1]["fallback_rate"] == 1.0
    assert online_rows({"prmstar": base, "pipe": out})[1]["adapt_certified"] is False
    assert outcomes(out)[0] == "fallback"


def test_rrtconnect_returns_a_collision_free_path(arm):
    easy = Problem(np.array([[0.0, 0.8]]), np.array([0.15]))
    r = plan(easy, arm, seed=1, time_limit_s=60.0, planner="rrtconnect")
    assert r.solved and r.verified
    assert path_is_certified(r.path, arm.lengths, easy.centres, easy.radii)
    np.testing.assert_array_equal(r.path[0], arm.start_q)
    np.testing.assert_array_equal(r.path[-1], arm.goal_q)
    assert r.seconds < 30.0  # stopped at its first solution, long before the 60 s cap


def test_planner_baselines_and_summary(hand_case, arm_domain):
    _, problems = hand_case
    prm = run_planner_baseline(problems, arm_domain, "prmstar", time_limit_s=0.1, seed=2)
    rrt = run_planner_baseline(problems, arm_domain, "rrtconnect", time_limit_s=0.2, seed=2)
    np.testing.assert_array_equal(prm["success"], [True, True, False])
    np.testing.assert_array_equal(rrt["success"], [True, True, False])
    assert np.all(prm["total_s"] >= 0.09)
    assert np.all(rrt["total_s"][:2] < 0.1)
    rows = {r["method"]: r for r in summarize({"prmstar": prm, "rrtconnect": rrt})}
    assert rows["prmstar"]["path_ratio_median"] == 1.0
    assert rows["rrtconnect"]["speedup_vs_prmstar"] > 1.0
    assert rows["rrtconnect"]["success_rate"] == pytest.approx(2 / 3)


def test_bad_inputs(hand_case, arm_domain):
    paths, problems = hand_case
    with pytest.raises(ValueError, match="planner"):
        run_planner_baseline(problems, arm_domain, "rrtstar")
    with pytest.raises(ValueError, match="planner"):
        run_online(lambda i: 0, problems, None, None, paths, arm_domain, fallback="bitstar")
    with pytest.raises(ValueError, match="problem_ids"):
        run_online(lambda i: 0, problems, [1, 2], None, paths, arm_domain)
    with pytest.raises(ValueError, match="not a library path"):
        run_online(lambda i: 5, problems, None, None, paths, arm_domain, warmup=False)
    with pytest.raises(ValueError, match="features X"):
        run_online(EuclideanSelector(), problems, None, None, paths, arm_domain)
    with pytest.raises(TypeError, match="selector"):
        run_online(3, problems, None, None, paths, arm_domain)
    with pytest.raises(TypeError, match="Problem"):
        run_online(lambda i: 0, [np.zeros(3)], None, None, paths, arm_domain)
    with pytest.raises(ValueError, match="plan_time_s"):
        run_online(lambda i: 0, problems, None, None, paths, arm_domain, plan_time_s=0)
    with pytest.raises(ValueError, match="fallback_vertices"):
        run_online(lambda i: 0, problems, None, None, paths, arm_domain, fallback_vertices=2)


# --------------------------------------------------------------------------- another domain


@pytest.fixture(scope="module")
def point_case():
    """The point robot with two library paths (straight; bent through (0, 0.6)) and three
    problems: 0 a disc far below (both paths free); 1 a disc of radius 0.5 at the origin,
    which the straight path crosses and the bent one clears (its distance to the centre
    is 0.6 / sqrt(1.36) > 0.5); 2 a disc around the start (nothing solves it)."""
    point = PointDiscDomain()
    straight = np.stack([point.start_q, point.goal_q])
    bent = np.array([[-1.0, 0.0], [0.0, 0.6], [1.0, 0.0]])
    problems = [
        Problem(np.array([[0.0, -0.9]]), np.array([0.1])),
        Problem(np.array([[0.0, 0.0]]), np.array([0.5])),
        Problem(np.array([[-1.0, 0.0]]), np.array([0.1])),
    ]
    return point, [straight, bent], problems


def test_online_pipeline_runs_on_the_point_domain(point_case):
    point, paths, problems = point_case
    out = run_online(
        lambda i: 1, problems, None, None, paths, point, return_paths=True, fallback_vertices=200
    )
    np.testing.assert_array_equal(out["adapt_success"], [True, True, False])
    np.testing.assert_array_equal(out["adapt_rounds"][:2], [0, 0])
    np.testing.assert_array_equal(out["fallback_ran"], [False, False, True])
    np.testing.assert_array_equal(out["success"], [True, True, False])
    assert np.isclose(out["path_length"][0], 2 * np.sqrt(1 + 0.6**2))
    for i in (0, 1):
        path = out["paths"][i]
        np.testing.assert_array_equal(path[[0, -1]], paths[1][[0, -1]])
        d = np.linalg.norm(path[:, None] - problems[i].centres[None], axis=2)
        assert np.all(d >= problems[i].radii)
    # the straight path in problem 1 must be adapted or replanned around the disc
    straight = run_online(
        lambda i: 0, problems[1:2], None, None, paths, point, fallback_vertices=200
    )
    assert straight["success"][0] and straight["path_length"][0] > 2.0
    rrt = run_planner_baseline(problems, point, "rrtconnect", 5.0)
    np.testing.assert_array_equal(rrt["success"], [True, True, False])


def test_collision_count_selectors_need_the_planar_arm(point_case):
    point, paths, problems = point_case
    with pytest.raises(ValueError, match="selector fullscan needs the planar_arm domain"):
        run_online(FullScanSelector(), problems, None, None, paths, point)
    with pytest.raises(ValueError, match="motion.domain: planar_arm"):
        make_select_fn(
            LightningSelector(n_candidates=1), paths=paths, problems=problems, domain=point
        )


def test_study_inputs_unpack_through_the_domain(point_case):
    point, paths, problems = point_case
    packed = point.pack_problems(problems)
    data = {
        "test_X": np.arange(12.0).reshape(3, 4),
        **{f"test_{k}": v for k, v in packed.items() if k != "n_rejected"},
        "test_cost": np.zeros((3, 2)),
        **{f"primitive_{k}": v for k, v in point.pack_paths(paths).items()},
    }
    d = study_inputs(data, 2, point)
    np.testing.assert_array_equal(d["problem_ids"], [0, 1])
    assert len(d["problems"]) == 2
    np.testing.assert_array_equal(d["X"], data["test_X"][:2])
    for p, q in zip(d["problems"], problems, strict=False):
        np.testing.assert_array_equal(p.centres, q.centres)
        np.testing.assert_array_equal(p.radii, q.radii)
    for p, q in zip(d["paths"], paths, strict=True):
        np.testing.assert_array_equal(p, q)


# --------------------------------------------------------------------------- tables, figure


def test_random_learner_draws_per_problem_and_progress_is_reported(hand_case, arm_domain):
    from primsel.selection import RandomSelector

    paths, problems = hand_case
    X = np.random.default_rng(0).random((40, 3))
    sel = RandomSelector(random_state=1).fit(np.eye(3)[:2], X, np.zeros((40, 2)))
    fn = make_select_fn(sel, X=X)
    picks = [fn(i) for i in range(40)]
    np.testing.assert_array_equal(picks, sel.select(X))  # the study's batch draw
    assert len(set(picks)) == 2  # not one primitive for every single query
    seen = []
    out = run_online(
        lambda i: 0,
        problems,
        None,
        None,
        paths,
        arm_domain,
        fallback=None,
        progress=lambda done, o: seen.append((done, int(o["success"][:done].sum()))),
    )
    assert seen == [(1, 1), (2, 1), (3, 1)] and out["success"].sum() == 1
    counts = []
    run_planner_baseline(
        problems[:1], arm_domain, "rrtconnect", 0.5, progress=lambda done, o: counts.append(done)
    )
    assert counts == [1]


def _fake_runs():
    """Hand-made results on 4 problems: PRM* fails problem 3; 'learned' adapts on 0-1 and
    falls back (solved) on 2, fails on 3; RRTConnect solves all but 3 fast."""
    ids = np.array([5, 6, 7, 8])
    prm = {
        "problem_id": ids,
        "total_s": np.array([1.0, 1.0, 1.0, 1.0]),
        "solve_s": np.ones(4),
        "success": np.array([True, True, True, False]),
        "path_length": np.array([2.0, 2.0, 4.0, np.nan]),
        "vertices": np.zeros(4, dtype=np.int64),
    }
    rrt = {
        **prm,
        "total_s": np.array([0.001, 0.001, 0.002, 2.0]),
        "path_length": np.array([3.0, 2.0, 4.0, np.nan]),
    }
    learned = {
        "problem_id": ids,
        "selected": np.array([0, 1, 1, 0]),
        "select_s": np.full(4, 1e-4),
        "adapt_s": np.array([1e-3, 1e-3, 2e-3, 2e-3]),
        "adapt_success": np.array([True, True, False, False]),
        "fallback_ran": np.array([False, False, True, True]),
        "fallback_success": np.array([False, False, True, False]),
        "fallback_s": np.array([0.0, 0.0, 1.0, 1.0]),
        "total_s": np.array([1.1e-3, 1.1e-3, 1.0021, 1.0021]),
        "success": np.array([True, True, True, False]),
        "path_length": np.array([3.0, 2.0, 4.0, np.nan]),
    }
    return {"learned": learned, "prmstar": prm, "rrtconnect": rrt}


def test_online_rows_one_per_problem_and_method():
    rows = online_rows(_fake_runs())
    assert len(rows) == 12
    assert [r["method"] for r in rows[::4]] == ["learned", "prmstar", "rrtconnect"]
    first = rows[0]
    assert first["problem_id"] == 5 and first["selected"] == 0 and first["adapt_success"]
    assert first["path_ratio_vs_prmstar"] == 1.5
    assert np.isnan(rows[3]["path_ratio_vs_prmstar"])  # neither solved problem 8
    planner = rows[4]
    assert planner["selected"] is None and planner["fallback_ran"] is None
    assert planner["path_ratio_vs_prmstar"] == 1.0 and planner["total_s"] == 1.0
    bad = _fake_runs()
    bad["rrtconnect"] = {**bad["rrtconnect"], "problem_id": np.array([5, 6, 7, 9])}
    with pytest.raises(ValueError, match="same problems"):
        online_rows(bad)


def test_speedup_interval_is_paired_and_deterministic():
    t_ref = np.array([1.0, 1.0, 1.0, 1.0])
    lo, hi = speedup_interval(t_ref / 4, t_ref)
    assert lo == pytest.approx(4.0) and hi == pytest.approx(4.0)  # constant ratio
    t = np.array([0.001, 0.001, 1.0, 1.0])
    a = speedup_interval(t, t_ref, seed=3)
    assert a == speedup_interval(t, t_ref, seed=3)
    assert a[0] < t_ref.mean() / t.mean() < a[1]
    with pytest.raises(ValueError, match="equal-length"):
        speedup_interval(t, t_ref[:3])


def test_online_summary_formula_beside_measurement():
    runs = _fake_runs()
    rows = online_summary(runs, nominal_adapt_s=0.1, nominal_plan_s=1.0, n_boot=200)
    assert [(r["problems"], r["method"]) for r in rows] == [
        (s, m) for s in ("all", "prmstar_solved") for m in runs
    ]
    learned, prm, rrt = rows[:3]
    assert learned["n_problems"] == 4 and learned["fallback_rate"] == 0.5
    assert learned["success_rate"] == 0.75
    # the paper's formula with the measured fallback rate and nominal times
    assert learned["formula_nominal_s"] == pytest.approx(0.5 * 0.1 + 0.5 * 1.0)
    assert learned["formula_nominal_speedup"] == pytest.approx(1 / 0.55)
    # ... and with measured times: t_sel+adapt + f t_PRM*
    t_adapt = (1.1e-3 * 2 + 2.1e-3 * 2) / 4
    assert learned["formula_adapt_s"] == pytest.approx(t_adapt)
    assert learned["formula_plan_s"] == pytest.approx(1.0)
    assert learned["formula_measured_s"] == pytest.approx(t_adapt + 0.5)
    assert learned["mean_s"] == pytest.approx(runs["learned"]["total_s"].mean())
    assert learned["speedup_vs_prmstar"] == pytest.approx(1.0 / learned["mean_s"])
    assert learned["speedup_vs_rrtconnect"] == pytest.approx(
        runs["rrtconnect"]["total_s"].mean() / learned["mean_s"]
    )
    assert learned["speedup_vs_prmstar_lo"] <= learned["speedup_vs_prmstar"]
    assert learned["speedup_vs_prmstar_hi"] >= learned["speedup_vs_prmstar"]
    assert np.isnan(prm["formula_nominal_s"]) and prm["fallback_rate"] == 0.0
    assert rrt["speedup_vs_rrtconnect"] == 1.0
    solved = rows[3]
    assert solved["n_problems"] == 3 and solved["success_rate"] == 1.0
    assert solved["fallback_rate"] == pytest.approx(1 / 3)


def test_online_markdown_and_figure(tmp_path):
    runs = _fake_runs()
    rows = online_summary(runs, nominal_adapt_s=0.1, nominal_plan_s=1.0, n_boot=200)
    kw = dict(
        n_primitives=2,
        seed=0,
        plan_time_s=1.0,
        rrtconnect_cap_s=10.0,
        nominal_adapt_s=0.1,
        nominal_plan_s=1.0,
    )
    md = online_markdown(rows, **kw, learners=["learned"])
    assert "### All 4 problems" in md and "### The 3 problems PRM* solved" in md
    assert "Best learner by mean time: learned" in md
    assert "T = (1 - f) 0.1 s + f 1 s" in md
    table = [line for line in md.splitlines() if line.startswith("| learned |")]
    assert len(table) == 3  # all problems, PRM*-solved, formula
    assert "| 0.50 | 0.550 s | 1.82x |" in table[2]
    assert "| PRM* from scratch | 0.75 | - | - | - | - | - | 1.000 s |" in md
    assert "| uncertified |" in md
    # the workflow renders from the rows written to and read back from online_summary.csv
    csv = tmp_path / "online_summary.csv"
    write_csv(csv, pd.DataFrame(rows))
    assert online_markdown(pd.read_csv(csv).to_dict("records"), **kw, learners=["learned"]) == md
    easy = {name: {**r, "success": np.ones(4, dtype=bool)} for name, r in runs.items()}
    md_easy = online_markdown(online_summary(easy, nominal_adapt_s=0.1, nominal_plan_s=1.0), **kw)
    assert "PRM* solved all 4 problems" in md_easy and "problems PRM* solved\n" not in md_easy
    np.testing.assert_array_equal(
        outcomes(runs["learned"]), ["adapted", "adapted", "fallback", "failed"]
    )
    np.testing.assert_array_equal(outcomes(runs["prmstar"])[2:], ["planned", "failed"])
    png, pdf = tmp_path / "online.png", tmp_path / "online.pdf"
    plot_online_times(runs, png, pdf, marks={"nominal 0.1 s": 0.1})
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and pdf.stat().st_size > 0
    assert b"CreationDate" not in pdf.read_bytes()


def test_online_summary_compares_fallback_rates_with_euclidean_and_constant_paired():
    runs = _fake_runs()
    learned = runs["learned"]
    # Euclidean falls back on every problem; the constant choice on the same two as 'learned'
    runs["euclidean"] = learned | {"fallback_ran": np.ones(4, dtype=bool)}
    runs["constant"] = dict(learned)
    rows = online_summary(runs, nominal_adapt_s=0.1, nominal_plan_s=1.0, n_boot=200)
    every = {r["method"]: r for r in rows if r["problems"] == "all"}
    # fallback indicators: learned 0,0,1,1 against Euclidean 1,1,1,1: difference -0.5
    assert every["learned"]["fallback_diff_vs_euclidean"] == -0.5
    assert every["learned"]["fallback_diff_vs_constant"] == 0.0
    assert not every["learned"]["fallback_beats_constant"]
    assert every["learned"]["fallback_diff_vs_euclidean_hi"] <= 0.0
    assert np.isnan(every["prmstar"]["fallback_diff_vs_euclidean"])  # planners: none
