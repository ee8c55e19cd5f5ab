"""Fair speedups: the fallback choice, simplified lengths, cost-threshold timing and the
ratio-of-means statistics with paired bootstrap intervals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from primsel.motion.adaptation import AdaptParams
from primsel.motion.certify import path_is_certified
from primsel.motion.planning import path_length
from primsel.motion.problems import Problem
from primsel.online import run_online
from primsel.online.fair_speedup import (
    COLUMNS,
    equal_length_rows,
    first_solution_rows,
    formula_rows,
    geomean_ratio,
    paired_bootstrap,
    race_rows,
    ratio_of_means,
    ratio_of_medians,
)
from primsel.online.planners import run_cost_threshold

# --------------------------------------------------------------------------- the pipeline


@pytest.fixture(scope="module")
def case(arm):
    """Library: the straight sweep and a sweep with the elbow raised midway. Problems: 0 a
    disc far below (both paths free; the bent one shortcuts to the straight one); 1 a large
    disc on the upper sweep that the straight path does not adapt around within 25 rounds
    (the hand case of tests/online/test_online.py) but a planner solves."""
    straight = np.stack([arm.start_q, arm.goal_q])
    mid = 0.5 * (arm.start_q + arm.goal_q) + np.array([0.0, 0.3, -0.3, 0.0])
    bent = np.stack([arm.start_q, mid, arm.goal_q])
    problems = [
        Problem(np.array([[0.0, -0.9]]), np.array([0.1])),
        Problem(np.array([[0.0, 0.75]]), np.array([0.2])),
    ]
    return [straight, bent], problems


def test_rrtconnect_fallback_solves_the_blocked_problem_and_lengths_are_simplified(
    case, arm, arm_domain
):
    paths, problems = case
    out = run_online(
        lambda i: [1, 0][i],  # bent on problem 0; on problem 1 the straight sweep, with the
        problems,  # ids, seed and budget of test_online.py's hand case, where it fails
        [10, 11],
        None,
        paths,
        arm_domain,
        seed=3,
        adapt_params=AdaptParams(max_rounds=25),
        fallback="rrtconnect",
        plan_time_s=20.0,  # a cap: RRTConnect stops at its first solution
        simplify=True,
        return_paths=True,
    )
    np.testing.assert_array_equal(out["adapt_certified"], [True, False])
    np.testing.assert_array_equal(out["fallback_ran"], [False, True])
    np.testing.assert_array_equal(out["success"], [True, True])
    assert out["fallback_s"][1] < 10.0
    # problem 0: the adapted bent path shortcuts to the straight motion
    straight = float(np.linalg.norm(arm.goal_q - arm.start_q))
    assert out["path_length"][0] > straight + 1e-3
    assert out["path_length_simplified"][0] == pytest.approx(straight)
    assert out["simplify_s"][0] > 0
    # problem 1: the planned path is already shortcut, its lengths agree
    assert out["path_length_simplified"][1] == out["path_length"][1]
    assert out["simplify_s"][1] == 0.0
    for i, p in enumerate(out["paths_simplified"]):
        assert path_is_certified(p, arm.lengths, problems[i].centres, problems[i].radii)
        assert path_length(p) == pytest.approx(out["path_length_simplified"][i])
        assert path_length(p) <= out["path_length"][i] + 1e-12


def test_default_pipeline_records_no_simplified_lengths(case, arm_domain):
    paths, problems = case
    out = run_online(lambda i: 0, problems[:1], None, None, paths, arm_domain, fallback=None)
    assert "path_length_simplified" not in out and "simplify_s" not in out


def test_run_cost_threshold_times_the_planner_to_the_pipeline_length(case, arm, arm_domain):
    _, problems = case
    straight = float(np.linalg.norm(arm.goal_q - arm.start_q))
    out = run_cost_threshold(
        problems, [1.02 * straight, math.nan], arm_domain, "prmstar", cap_s=10.0
    )
    np.testing.assert_array_equal(out["ran"], [True, False])
    assert out["reached"][0] and out["success"][0]
    assert out["raw_length"][0] <= 1.02 * straight and out["solve_s"][0] < 2.0
    assert np.isnan(out["total_s"][1]) and not out["reached"][1]
    short = run_cost_threshold(problems[:1], [0.9 * straight], arm_domain, cap_s=0.2)
    assert not short["reached"][0] and short["solve_s"][0] >= 0.18
    with pytest.raises(ValueError, match="planner"):
        run_cost_threshold(problems, [1.0, 1.0], arm_domain, "rrtconnect")
    with pytest.raises(ValueError, match="thresholds"):
        run_cost_threshold(problems, [1.0], arm_domain)
    with pytest.raises(ValueError, match="positive"):
        run_cost_threshold(problems, [1.0, -1.0], arm_domain)


# --------------------------------------------------------------------------- statistics


def test_ratio_of_means_by_hand():
    assert ratio_of_means([1.0, 2.0, 3.0], [1.0, 1.0, 2.0]) == pytest.approx(1.5)
    assert math.isnan(ratio_of_means([], []))
    assert math.isnan(ratio_of_means([1.0], [0.0]))


def test_paired_bootstrap_matches_a_brute_force_percentile_bootstrap():
    rng = np.random.default_rng(7)
    num = rng.exponential(1.0, 30)
    den = num * rng.uniform(0.1, 0.5, 30)  # paired: den depends on num
    lo, hi = paired_bootstrap([num, den], ratio_of_means, n_resamples=500, seed=11, level=0.8)
    draws = np.random.default_rng(11).integers(0, 30, size=(500, 30))
    ratios = []
    for row in draws:  # brute force: one resample at a time
        s_num = sum(num[k] for k in row)
        s_den = sum(den[k] for k in row)
        ratios.append(s_num / s_den)
    assert lo == pytest.approx(np.percentile(ratios, 10), rel=1e-12)
    assert hi == pytest.approx(np.percentile(ratios, 90), rel=1e-12)
    point = num.sum() / den.sum()
    assert lo < point < hi
    # a constant per-problem ratio has a degenerate interval at that ratio
    lo, hi = paired_bootstrap([4 * den, den], ratio_of_means)
    assert lo == pytest.approx(4.0) and hi == pytest.approx(4.0)
    assert all(math.isnan(v) for v in paired_bootstrap([[], []], ratio_of_means))
    with pytest.raises(ValueError, match="one length"):
        paired_bootstrap([num, den[:3]], ratio_of_means)


def _pipe(total, *, fallback, success, adapt=None, simplified=None, simplify_s=None):
    n = len(total)
    out = {
        "problem_id": np.arange(n) + 100,
        "select_s": np.full(n, 1e-4),
        "adapt_s": np.full(n, 1e-3) if adapt is None else np.asarray(adapt, float),
        "total_s": np.asarray(total, float),
        "fallback_ran": np.asarray(fallback, bool),
        "adapt_certified": ~np.asarray(fallback, bool),
        "success": np.asarray(success, bool),
    }
    if simplified is not None:
        out["path_length_simplified"] = np.asarray(simplified, float)
        out["simplify_s"] = np.asarray(simplify_s, float)
    return out


def _planner(total, success):
    n = len(total)
    return {
        "problem_id": np.arange(n) + 100,
        "total_s": np.asarray(total, float),
        "success": np.asarray(success, bool),
    }


def test_first_solution_rows():
    pipe = _pipe([0.01, 0.01, 0.3, 2.0], fallback=[0, 0, 1, 1], success=[1, 1, 1, 0])
    rrt = _planner([0.2, 0.1, 0.3, 2.0], [1, 1, 1, 0])
    rows = first_solution_rows(pipe, rrt, n_resamples=300)
    assert [r["problems"] for r in rows] == ["any_solved", "both_solved"]
    assert all(tuple(r) == COLUMNS for r in rows)
    every, both = rows
    assert every["speedup"] == pytest.approx(2.6 / 2.32)
    assert both["speedup"] == pytest.approx(0.6 / 0.32)
    assert both["n_problems"] == 3 and both["fallback_rate"] == pytest.approx(1 / 3)
    for r in rows:
        assert r["speedup_lo"] <= r["speedup"] <= r["speedup_hi"]
    # all failures: both pay their caps; no problem solved by both gives NaN
    fail = first_solution_rows(
        _pipe([1.0, 1.0], fallback=[1, 1], success=[0, 0]), _planner([1.0, 1.0], [0, 0])
    )
    assert fail[0]["speedup"] == 1.0
    assert fail[1]["n_problems"] == 0 and math.isnan(fail[1]["speedup"])
    assert math.isnan(fail[1]["speedup_lo"])


def test_problems_no_method_solved_are_left_out_of_every_ratio():
    pipe = _pipe([0.01, 0.01, 0.3, 2.0], fallback=[0, 0, 1, 1], success=[1, 1, 1, 0])
    rrt = _planner([0.2, 0.1, 0.3, 2.0], [1, 1, 1, 0])
    solved = np.array([1, 1, 1, 0], bool)  # the last: nobody solved it
    some, both = first_solution_rows(pipe, rrt, solved=solved, n_resamples=300)
    assert some["n_problems"] == 3 and some["n_left_out"] == 1
    assert some["speedup"] == pytest.approx(0.6 / 0.32)
    # medians: 0.2 / 0.01; geometric mean of 20, 10, 1
    assert some["median_speedup"] == pytest.approx(0.2 / 0.01)
    assert some["geomean_speedup"] == pytest.approx(200.0 ** (1 / 3))
    for key in ("speedup", "median_speedup", "geomean_speedup"):
        assert some[f"{key}_lo"] <= some[key] <= some[f"{key}_hi"]


def test_ratios_of_medians_and_geometric_means():
    assert ratio_of_medians([1.0, 3.0, 10.0], [1.0, 1.0, 2.0]) == 3.0
    assert math.isnan(ratio_of_medians([1.0], [0.0]))
    assert geomean_ratio([1.0, 4.0], [1.0, 1.0]) == pytest.approx(2.0)
    assert geomean_ratio([2.0, 8.0], [1.0, 4.0]) == pytest.approx(2.0)
    assert math.isnan(geomean_ratio([0.0, 1.0], [1.0, 1.0]))
    assert math.isnan(geomean_ratio([], []))


def _race(total, success, won):
    n = len(total)
    return {
        "problem_id": np.arange(n) + 100,
        "total_s": np.asarray(total, float),
        "success": np.asarray(success, bool),
        "library_won": np.asarray(won, bool),
    }


def test_race_rows_report_the_library_share_and_the_margin():
    rrt = _planner([0.2, 0.2, 0.2, 0.2, 9.0], [1, 1, 1, 1, 0])
    solved = np.array([1, 1, 1, 1, 0], bool)
    fast = _race([0.1, 0.1, 0.1, 0.1, 9.0], [1, 1, 1, 1, 0], [1, 1, 0, 1, 0])
    some, both = race_rows(fast, rrt, method="m+race", solved=solved, n_resamples=300)
    assert some["comparison"] == both["comparison"] == "race"
    assert some["n_problems"] == 4 and some["n_left_out"] == 1
    assert some["speedup"] == pytest.approx(2.0) and some["speedup_lo"] == pytest.approx(2.0)
    assert some["library_win_share"] == pytest.approx(0.75)
    assert some["beats_at_margin"] is True
    # where the library lost (problem 2 of the four both solved): 0.1 s against 0.2 s
    assert some["n_library_lost"] == 1
    assert some["overhead"] == pytest.approx(0.5) and some["overhead_median"] == pytest.approx(0.5)
    # 3 % faster on every problem: above 1, but not by the margin
    close = _race([0.194] * 4 + [9.0], [1, 1, 1, 1, 0], [0, 0, 0, 0, 0])
    some, _ = race_rows(close, rrt, solved=solved, n_resamples=300)
    assert some["speedup_lo"] > 1.0 and some["beats_at_margin"] is False
    assert some["library_win_share"] == 0.0
    assert some["n_library_lost"] == 4 and some["overhead"] == pytest.approx(0.97)
    assert some["overhead_lo"] == pytest.approx(0.97) and some["overhead_hi"] == pytest.approx(0.97)


def test_equal_length_rows_count_unreached_problems_by_the_rule():
    simplified = [2.0, 2.5, 3.0, np.nan]
    pipe = _pipe(
        [0.01, 0.02, 1.0, 1.0],
        fallback=[0, 0, 1, 1],
        success=[1, 1, 1, 0],
        simplified=simplified,
        simplify_s=[0.01, 0.01, 0.0, 0.0],
    )
    prm = {
        "problem_id": pipe["problem_id"],
        "threshold": np.array(simplified),
        "ran": np.array([1, 1, 1, 0], bool),
        "reached": np.array([1, 0, 0, 0], bool),
        "total_s": np.array([0.5, 5.0, 5.0, np.nan]),
        "solve_s": np.array([0.4, 5.0, 5.0, np.nan]),
    }
    cap = {r["problems"]: r for r in equal_length_rows(pipe, {"prmstar": prm}, n_resamples=300)}
    target, adapted = cap["with_target"], cap["adapted"]
    assert target["n_problems"] == 3 and target["n_no_target"] == 1
    assert target["n_not_reached"] == 2 and target["lower_bound"]
    assert target["speedup"] == pytest.approx((0.5 + 5.0 + 5.0) / (0.02 + 0.03 + 1.0))
    assert adapted["n_problems"] == 2 and adapted["n_not_reached"] == 1
    assert adapted["speedup"] == pytest.approx(5.5 / 0.05)
    assert adapted["reference_success_rate"] == 0.5
    for r in cap.values():
        assert r["speedup_lo"] <= r["speedup"] <= r["speedup_hi"]
    excl = equal_length_rows(pipe, {"prmstar": prm}, unreached="exclude", n_resamples=300)
    assert excl[0]["n_problems"] == 1 and not excl[0]["lower_bound"]
    assert excl[0]["speedup"] == pytest.approx(0.5 / 0.02)
    solve = equal_length_rows(pipe, {"prmstar": prm}, time_key="solve_s", n_resamples=50)
    assert solve[1]["speedup"] == pytest.approx(5.4 / 0.05)
    # the thresholds must be the pipeline's simplified lengths
    with pytest.raises(ValueError, match="simplified lengths"):
        equal_length_rows(pipe, {"prmstar": {**prm, "threshold": prm["threshold"] + 1}})
    with pytest.raises(ValueError, match="unreached"):
        equal_length_rows(pipe, {"prmstar": prm}, unreached="ignore")
    with pytest.raises(ValueError, match="simplify=True"):
        equal_length_rows(_pipe([1.0], fallback=[1], success=[0]), {})


def test_equal_length_rows_without_any_pipeline_path_are_nan():
    pipe = _pipe(
        [1.0, 1.0],
        fallback=[1, 1],
        success=[0, 0],
        simplified=[np.nan, np.nan],
        simplify_s=[0.0, 0.0],
    )
    prm = {
        "problem_id": pipe["problem_id"],
        "threshold": np.full(2, np.nan),
        "ran": np.zeros(2, bool),
        "reached": np.zeros(2, bool),
        "total_s": np.full(2, np.nan),
        "solve_s": np.full(2, np.nan),
    }
    for r in equal_length_rows(pipe, {"prmstar": prm}):
        assert r["n_problems"] == 0 and r["n_no_target"] == 2
        assert math.isnan(r["speedup"]) and math.isnan(r["speedup_hi"])


def test_formula_rows_reproduce_the_paper_and_the_measured_times():
    # 100 problems, 11 fallbacks: the paper's 0.89 x 0.1 s + 0.11 x 1 s = 0.199 s
    fb = np.zeros(100, bool)
    fb[:11] = True
    total = np.where(fb, 1.002, 0.002)
    pipe = _pipe(total, fallback=fb, success=np.ones(100), adapt=np.full(100, 0.0019))
    prm = _planner(np.full(100, 1.0), np.ones(100))
    rows = {r["comparison"]: r for r in formula_rows(pipe, prm, n_resamples=400)}
    nominal = rows["formula_nominal"]
    assert nominal["method_mean_s"] == pytest.approx(0.199)
    assert nominal["speedup"] == pytest.approx(1 / 0.199)
    measured = rows["formula_measured"]
    assert measured["method_mean_s"] == pytest.approx(0.002 + 0.11 * 1.0)
    assert measured["speedup"] == pytest.approx(1.0 / 0.112)
    direct = rows["measured"]
    assert direct["speedup"] == pytest.approx(1.0 / total.mean())
    for r in rows.values():
        assert r["fallback_rate"] == pytest.approx(0.11)
        assert r["speedup_lo"] <= r["speedup"] <= r["speedup_hi"]
        assert tuple(r) == COLUMNS


def test_degenerate_records_raise():
    empty = _pipe([], fallback=[], success=[])
    with pytest.raises(ValueError, match="no problems"):
        first_solution_rows(empty, _planner([], []))
    with pytest.raises(ValueError, match="no problems"):
        formula_rows(empty, _planner([], []))
    pipe = _pipe([1.0, 1.0], fallback=[1, 1], success=[0, 0])
    other = {**_planner([1.0, 1.0], [0, 0]), "problem_id": np.array([1, 2])}
    with pytest.raises(ValueError, match="same problems"):
        first_solution_rows(pipe, other)
    with pytest.raises(ValueError, match="finite"):
        first_solution_rows(pipe, _planner([1.0, np.nan], [0, 0]))
