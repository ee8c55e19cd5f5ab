import numba
import numpy as np
import pytest

from primsel.codebase import closure
from primsel.motion.adaptation import (
    AdaptParams,
    adapt_once,
    adaptation_diagnostics,
    failure_rates,
)
from primsel.motion.adaptation.arm_robot import DEFAULT_ROBOT
from primsel.motion.adaptation.reference import densify_np, failure_rates_reference
from primsel.motion.collision import densify, path_is_free
from primsel.motion.problems import Problem

FAST = AdaptParams(max_rounds=15)


def _all_pairs(n_problems, n_paths):
    pi, pj = np.meshgrid(np.arange(n_problems), np.arange(n_paths), indexing="ij")
    return pi.ravel(), pj.ravel()


def test_free_path_costs_zero_without_trials(straight_path):
    far = Problem(np.array([[0.0, -0.9]]), np.array([0.1]))
    rates, st = failure_rates([straight_path], [far], [0], [0], n_trials=100)
    assert rates.tolist() == [0.0]
    assert st["trials"] == 0 and not st["colliding"][0]
    ok, adapted, rounds, checks = adapt_once(straight_path, far)
    assert ok and rounds == 0 and checks == adapted.shape[0] - 1


def test_path_through_unclearable_obstacle_costs_one(straight_path, base_blocker):
    rates, st = failure_rates([straight_path], [base_blocker], [0], [0], n_trials=20, params=FAST)
    assert rates.tolist() == [1.0]
    assert st["colliding"][0] and st["failures"][0] == 20
    assert st["mean_rounds"][0] == FAST.max_rounds  # the budget is what ends the trials


def test_blocked_sweep_is_adaptable_sometimes(straight_path, blocking_problem):
    rates, st = failure_rates(
        [straight_path],
        [blocking_problem],
        [0],
        [0],
        n_trials=40,
        params=AdaptParams(max_rounds=60),
    )
    assert st["colliding"][0]
    assert 0.0 < rates[0] < 1.0


def test_adapt_once_returns_a_free_path_and_matches_failure_rates(straight_path, blocking_problem):
    params = AdaptParams(max_rounds=60)
    _, st = failure_rates(
        [straight_path],
        [blocking_problem],
        [0],
        [0],
        n_trials=10,
        stream="online",
        params=params,
        return_trials=True,
    )
    d = st["trials_detail"]
    for t in range(10):
        ok, path, rounds, checks = adapt_once(
            straight_path, blocking_problem, stream="online", trial=t, params=params
        )
        assert ok == d["success"][t] and rounds == d["rounds"][t] and checks == d["checks"][t]
        if ok:
            assert path_is_free(
                path,
                params.resolution,
                np.array([0.25] * 4),
                blocking_problem.centres,
                blocking_problem.radii,
            )
            np.testing.assert_array_equal(path[0], straight_path[0])
            np.testing.assert_array_equal(path[-1], straight_path[-1])


def test_loop_equals_numpy_reference_exactly(tiny_library):
    paths, problems = tiny_library
    prob, prim = _all_pairs(len(problems), len(paths))
    params = AdaptParams(max_rounds=20)
    r1, s1 = failure_rates(
        paths, problems, prob, prim, n_trials=6, seed=3, params=params, return_trials=True
    )
    r2, s2 = failure_rates_reference(
        paths, problems, prob, prim, robot=DEFAULT_ROBOT, n_trials=6, seed=3, params=params
    )
    assert s1["n_colliding"] >= 5  # the comparison covers real adaptation work
    np.testing.assert_array_equal(r1, r2)
    np.testing.assert_array_equal(s1["colliding"], s2["colliding"])
    for key in ("success", "rounds", "checks", "cap_hit", "max_length_ratio"):
        np.testing.assert_array_equal(
            s1["trials_detail"][key], s2["trials_detail"][key], err_msg=key
        )
    assert len(set(r1[s1["colliding"]].tolist())) > 1


def test_reference_densify_matches(tiny_library):
    for p in tiny_library[0]:
        np.testing.assert_array_equal(densify(p, 0.05), densify_np(p, 0.05))


def test_reference_does_not_import_the_loop():
    deps = closure("primsel.motion.adaptation.reference")
    assert "primsel.motion.adaptation.params" in deps
    for compiled in ("loop", "batch", "arm_robot", "driver"):
        assert f"primsel.motion.adaptation.{compiled}" not in deps


def test_rates_do_not_depend_on_sharding_or_threads(tiny_library):
    paths, problems = tiny_library
    prob, prim = _all_pairs(len(problems), len(paths))
    full, st = failure_rates(paths, problems, prob, prim, n_trials=8, params=FAST)
    # the comparison covers pairs whose rate the random trials decide (0 < rate < 1)
    graded = st["colliding"] & (full > 0) & (full < 1)
    assert graded.sum() >= 3, full
    order = np.random.default_rng(0).permutation(prob.size)
    shards = np.array_split(order, 3)
    merged = np.empty_like(full)
    for idx in shards:
        merged[idx], _ = failure_rates(
            paths, problems, prob[idx], prim[idx], n_trials=8, params=FAST
        )
    np.testing.assert_array_equal(full, merged)
    k = np.flatnonzero(graded)[0]  # a graded pair in a shard of its own
    alone, _ = failure_rates(paths, problems, prob[[k]], prim[[k]], n_trials=8, params=FAST)
    assert alone[0] == full[k]
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        single, _ = failure_rates(paths, problems, prob, prim, n_trials=8, params=FAST)
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(full, single)


def test_length_cap_and_time_limit(straight_path, blocking_problem):
    _, st = failure_rates(
        [straight_path],
        [blocking_problem],
        [0],
        [0],
        n_trials=10,
        params=AdaptParams(max_rounds=30, length_cap=1.0),
    )
    assert st["cap_hits"][0] > 0
    _, st = failure_rates(
        [straight_path],
        [blocking_problem],
        [0],
        [0],
        n_trials=5,
        params=AdaptParams(max_rounds=30, time_limit_s=1e-9),
    )
    assert st["mean_rounds"][0] <= 1.0


def test_diagnostics_shape(tiny_library):
    paths, problems = tiny_library
    prob, prim = _all_pairs(len(problems), len(paths))
    d = adaptation_diagnostics(
        paths,
        problems,
        prob,
        prim,
        n_trials=5,
        params=AdaptParams(max_rounds=10),
        budgets=(5, 10, 20),
        reference_pairs=1,
        reference_trials=1,
    )
    assert [b["budget"] for b in d["budget"]["per_budget"]] == [5, 10, 20]
    assert sum(d["histogram"]["counts"]) == d["n_colliding"]
    assert d["budget"]["reference_seconds_per_round"] > 0


def test_validation(straight_path, blocking_problem):
    with pytest.raises(ValueError, match="same length"):
        failure_rates([straight_path], [blocking_problem], [0, 0], [0])
    with pytest.raises(ValueError, match="index"):
        failure_rates([straight_path], [blocking_problem], [1], [0])
    with pytest.raises(ValueError, match="no path"):
        failure_rates([None], [blocking_problem], [0], [0])
    with pytest.raises(ValueError, match="shape"):
        adapt_once(np.zeros((3, 2)), blocking_problem)
    with pytest.raises(ValueError, match="length_cap"):
        AdaptParams(length_cap=0.5)


def test_no_pairs_give_empty_rates(tiny_library):
    """An empty shard (no pairs) is a valid input: empty arrays, no trials."""
    paths, problems = tiny_library
    rates, stats = failure_rates(paths, problems, [], [], n_trials=5)
    assert rates.shape == (0,)
    assert stats["n_pairs"] == 0 and stats["trials"] == 0 and stats["checks"] == 0
    assert stats["mean_checks"].shape == (0,)
