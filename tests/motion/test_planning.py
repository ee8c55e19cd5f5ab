import numpy as np
import pytest

from primsel.motion.certify import path_is_certified
from primsel.motion.collision import path_is_free
from primsel.motion.planning import (
    ALL_PLANNERS,
    COST_PLANNERS,
    DEFAULT_RESOLUTION,
    available_planners,
    path_length,
    plan,
    simplify_path,
)
from primsel.motion.problems import Problem


def test_plan_easy_problem_time_mode(arm, blocking_problem):
    # a generous limit: time mode's roadmap depends on the machine's load, the test must not;
    # the checks are compiled first, so a cold compiled-code cache does not eat the second
    state_free, motion_free = arm.checkers(blocking_problem, DEFAULT_RESOLUTION)
    assert state_free(arm.start_q) and not motion_free(arm.start_q, arm.goal_q)
    r = plan(blocking_problem, arm, seed=1, termination="time", time_limit_s=1.0)
    assert r.solved and r.verified and r.vertices > 2
    assert r.path.shape[1] == 4
    np.testing.assert_array_equal(r.path[0], arm.start_q)
    np.testing.assert_array_equal(r.path[-1], arm.goal_q)
    assert path_is_free(
        r.path, DEFAULT_RESOLUTION, arm.lengths, blocking_problem.centres, blocking_problem.radii
    )
    assert path_is_certified(r.path, arm.lengths, blocking_problem.centres, blocking_problem.radii)
    assert r.cost > np.linalg.norm(arm.goal_q - arm.start_q)  # must detour


def test_plan_vertices_mode_is_repeatable(arm, blocking_problem):
    a = plan(blocking_problem, arm, seed=5, termination="vertices", n_vertices=300)
    b = plan(blocking_problem, arm, seed=5, termination="vertices", n_vertices=300)
    assert a.solved and a.vertices == 300
    np.testing.assert_array_equal(a.path, b.path)
    assert path_is_free(
        a.path, DEFAULT_RESOLUTION, arm.lengths, blocking_problem.centres, blocking_problem.radii
    )
    assert path_is_certified(a.path, arm.lengths, blocking_problem.centres, blocking_problem.radii)


def test_unsolvable_problem_returns_none(arm, base_blocker):
    r = plan(base_blocker, arm, seed=0, termination="vertices", n_vertices=300)
    assert not r.solved and r.path is None and np.isnan(r.cost)
    assert r.status == "unsolved"


def test_unsolvable_problem_is_rejected_in_time_mode(arm, base_blocker):
    """The paper's 1 s mode: the roadmap never reaches the goal, so nothing is returned."""
    r = plan(base_blocker, arm, seed=0, termination="time", time_limit_s=0.2)
    assert not r.solved and not r.verified and r.path is None and np.isnan(r.cost)
    assert r.status == "unsolved" and r.vertices > 10 and r.seconds >= 0.1


def test_plan_validates_arguments(arm, blocking_problem):
    with pytest.raises(ValueError, match="termination"):
        plan(blocking_problem, arm, termination="iterations")


# --------------------------------------------------------------------------- cost threshold

COST_PLANNERS_HERE = [p for p in COST_PLANNERS if p in available_planners()]


@pytest.fixture(scope="module")
def free_problem():
    """A disc far below the arm: the straight start-goal motion is free."""
    return Problem(np.array([[0.0, -0.9]]), np.array([0.1]))


def test_the_wheel_has_prmstar_and_rrtconnect():
    have = available_planners()
    assert {"prmstar", "rrtconnect"} <= set(have) and set(have) <= set(ALL_PLANNERS)


@pytest.mark.parametrize("planner", COST_PLANNERS_HERE)
def test_cost_threshold_stops_at_the_first_short_enough_path(arm, free_problem, planner):
    straight = float(np.linalg.norm(arm.goal_q - arm.start_q))
    assert path_is_certified(
        np.stack([arm.start_q, arm.goal_q]), arm.lengths, free_problem.centres, free_problem.radii
    )
    for c in (1.05 * straight, straight):  # exactly the straight length counts as reached
        r = plan(
            free_problem,
            arm,
            seed=2,
            termination="cost",
            cost_threshold=c,
            time_limit_s=20.0,
            planner=planner,
        )
        assert r.solved and r.verified and r.threshold_reached
        assert r.raw_cost <= c * (1 + 1e-9) and r.cost <= r.raw_cost + 1e-12
        assert r.seconds < 2.0  # stopped at the first solution, long before the 20 s cap


@pytest.mark.parametrize("planner", COST_PLANNERS_HERE)
def test_cost_threshold_on_a_detour(arm, blocking_problem, planner):
    straight = float(np.linalg.norm(arm.goal_q - arm.start_q))
    loose = plan(
        blocking_problem,
        arm,
        seed=1,
        termination="cost",
        cost_threshold=3.0 * straight,
        time_limit_s=20.0,
        planner=planner,
    )
    assert loose.solved and loose.threshold_reached and loose.seconds < 5.0
    assert loose.raw_cost <= 3.0 * straight
    assert path_is_certified(
        loose.path, arm.lengths, blocking_problem.centres, blocking_problem.radii
    )
    cap = 0.3
    # every path detours, so nothing is as short as 0.99 x the straight motion
    hard = plan(
        blocking_problem,
        arm,
        seed=1,
        termination="cost",
        cost_threshold=0.99 * straight,
        time_limit_s=cap,
        planner=planner,
    )
    assert not hard.threshold_reached
    assert hard.seconds >= 0.9 * cap  # ran to the cap
    if hard.solved:  # the best path found is returned, longer than the threshold
        assert hard.raw_cost > 0.99 * straight and hard.verified


def test_cost_mode_validates_arguments(arm, blocking_problem):
    with pytest.raises(ValueError, match="cost_threshold"):
        plan(blocking_problem, arm, termination="cost")
    with pytest.raises(ValueError, match="cost_threshold"):
        plan(blocking_problem, arm, termination="cost", cost_threshold=-1.0)
    with pytest.raises(ValueError, match="termination='time'"):
        plan(blocking_problem, arm, termination="cost", cost_threshold=3.0, planner="rrtconnect")
    with pytest.raises(ValueError, match="planner"):
        plan(blocking_problem, arm, planner="rrtstar")
    missing = [p for p in ALL_PLANNERS if p not in available_planners()]
    for name in missing:
        with pytest.raises(ValueError, match="wheel"):
            plan(blocking_problem, arm, planner=name)
    if "bitstar" in available_planners():
        with pytest.raises(ValueError, match="vertices"):
            plan(blocking_problem, arm, termination="vertices", planner="bitstar")


# --------------------------------------------------------------------------- simplify_path


def test_simplify_path_shortens_a_roadmap_path_and_keeps_it_certified(arm, blocking_problem):
    raw = plan(
        blocking_problem, arm, seed=5, termination="vertices", n_vertices=300, simplify=False
    )
    assert raw.solved and not raw.repaired
    short, length = simplify_path(raw.path, blocking_problem, arm, seed=3)
    assert length <= path_length(raw.path) and np.isclose(length, path_length(short))
    np.testing.assert_array_equal(short[[0, -1]], raw.path[[0, -1]])
    assert path_is_certified(short, arm.lengths, blocking_problem.centres, blocking_problem.radii)
    again, _ = simplify_path(raw.path, blocking_problem, arm, seed=3)
    np.testing.assert_array_equal(again, short)  # seeded: repeatable


def test_simplify_path_drops_a_detour_in_free_space(arm, free_problem):
    mid = 0.5 * (arm.start_q + arm.goal_q) + np.array([0.0, 0.3, -0.3, 0.0])
    bent = np.stack([arm.start_q, mid, arm.goal_q])
    short, length = simplify_path(bent, free_problem, arm)
    np.testing.assert_array_equal(short, np.stack([arm.start_q, arm.goal_q]))
    assert length == pytest.approx(np.linalg.norm(arm.goal_q - arm.start_q))
    assert length < path_length(bent)


def test_simplify_path_never_lengthens_and_refuses_an_invalid_path(arm, blocking_problem):
    straight = np.stack([arm.start_q, arm.goal_q])
    with pytest.raises(ValueError, match="path check"):
        simplify_path(straight, blocking_problem, arm)  # crosses the obstacle
    with pytest.raises(ValueError, match="path must be"):
        simplify_path(straight[:1], blocking_problem, arm)
    for seed in range(3):
        r = plan(blocking_problem, arm, seed=seed, termination="vertices", n_vertices=200)
        short, length = simplify_path(r.path, blocking_problem, arm, seed=seed)
        assert length <= r.cost


def test_rrtconnect_capped_by_motion_checks_is_repeatable_and_the_cap_binds(arm, blocking_problem):
    a = plan(blocking_problem, arm, seed=3, planner="rrtconnect", termination="checks")
    b = plan(blocking_problem, arm, seed=3, planner="rrtconnect", termination="checks")
    assert a.solved and np.array_equal(a.path, b.path)
    # the time-capped run of the same seed finds the same path when the cap is not reached
    c = plan(blocking_problem, arm, seed=3, planner="rrtconnect", termination="time")
    np.testing.assert_array_equal(a.path, c.path)
    capped = plan(
        blocking_problem, arm, seed=3, planner="rrtconnect", termination="checks", n_checks=1
    )
    assert not capped.solved and capped.status == "unsolved"
    with pytest.raises(ValueError, match="caps RRTConnect"):
        plan(blocking_problem, arm, planner="prmstar", termination="checks")
