"""Repairing a stored path: only its invalid stretches are replanned."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.motion.adaptation.reference import collisions_np
from primsel.motion.certify import path_is_certified
from primsel.motion.collision import obstacle_tables
from primsel.motion.problems import Problem
from primsel.online.repair import invalid_stretches, on_endpoints, repair_path


def _segment_hits(path, problem, lengths, per_segment=2000):
    """Which segments collide, by fine sampling with the numpy oracle."""
    tables = obstacle_tables(lengths, problem.centres, problem.radii)
    hits = []
    for a, b in zip(path[:-1], path[1:], strict=True):
        t = np.linspace(0.0, 1.0, per_segment)[:, None]
        hits.append(bool(collisions_np(a + t * (b - a), lengths, tables).any()))
    return np.array(hits)


@pytest.fixture(scope="module")
def one_blocked(arm):
    """A straight path of 8 waypoints and a small disc on the tip's sweep in segment 3 only."""
    path = np.linspace(arm.start_q, arm.goal_q, 8)
    mid = 0.5 * (path[3] + path[4])
    tip = arm.joint_positions(mid)[-1]
    problem = Problem(np.array([tip]), np.array([0.03]))
    return path, problem


def test_the_case_has_exactly_one_blocked_segment(arm, one_blocked):
    path, problem = one_blocked
    hits = _segment_hits(path, problem, arm.lengths)
    assert hits.tolist() == [False, False, False, True, False, False, False]


def test_repair_replans_only_the_blocked_segment(arm, arm_domain, one_blocked):
    path, problem = one_blocked
    r = repair_path(
        path,
        problem,
        arm_domain,
        seed=0,
        problem_id=0,
        resolution=0.05,
        n_checks=20_000,
        shortcut=False,
    )
    assert r.success and r.status == "repaired"
    assert r.stretches == ((3, 4),) and r.n_blocked == 1
    # every waypoint outside the stretch is kept bit for bit, in order
    assert np.array_equal(r.spliced[:4], path[:4])
    assert np.array_equal(r.spliced[-4:], path[-4:])
    assert r.spliced.shape[0] > path.shape[0]
    # the oracle finds no contact on the repaired path, and it is certified
    assert not _segment_hits(r.spliced, problem, arm.lengths).any()
    assert path_is_certified(r.spliced, arm.lengths, problem.centres, problem.radii)


def test_the_shortcut_repair_is_certified_and_keeps_the_ends(arm, arm_domain, one_blocked):
    path, problem = one_blocked
    r = repair_path(
        path, problem, arm_domain, seed=0, problem_id=0, resolution=0.05, n_checks=20_000
    )
    assert r.success
    assert np.array_equal(r.path[0], path[0]) and np.array_equal(r.path[-1], path[-1])
    assert path_is_certified(r.path, arm.lengths, problem.centres, problem.radii)
    assert not _segment_hits(r.path, problem, arm.lengths).any()


def test_a_stretch_spans_an_invalid_waypoint(arm, arm_domain):
    path = np.linspace(arm.start_q, arm.goal_q, 9)
    tip = arm.joint_positions(path[4])[-1]
    problem = Problem(np.array([tip]), np.array([0.03]))
    state_free, motion_free = arm_domain.checkers(problem, 0.05)
    assert not state_free(path[4])  # the premise: waypoint 4 collides
    stretches, n_blocked, ends = invalid_stretches(path, state_free, motion_free)
    assert ends
    # from the last valid waypoint before it to the first valid one after it
    assert stretches == [(3, 5)]
    assert n_blocked == 2


def test_a_free_path_is_left_as_it_is(arm, arm_domain):
    path = np.linspace(arm.start_q, arm.goal_q, 5)
    problem = Problem(np.array([[0.0, -0.9]]), np.array([0.1]))  # far below the arm
    r = repair_path(
        path, problem, arm_domain, seed=0, problem_id=0, resolution=0.05, shortcut=False
    )
    assert r.success and r.status == "valid" and r.stretches == ()
    assert np.array_equal(r.path, path)


def test_an_unsolvable_stretch_fails_within_its_budget(arm, arm_domain, base_blocker):
    path = np.stack([arm.start_q, arm.goal_q])
    r = repair_path(
        path, base_blocker, arm_domain, seed=0, problem_id=0, resolution=0.05, n_checks=3000
    )
    assert not r.success and r.path is None and r.status == "unsolved stretch"


def test_an_invalid_start_cannot_be_repaired(arm, arm_domain):
    path = np.stack([arm.start_q, arm.goal_q])
    tip = arm.joint_positions(arm.start_q)[-1]
    r = repair_path(
        path,
        Problem(np.array([tip]), np.array([0.05])),
        arm_domain,
        seed=0,
        problem_id=0,
        resolution=0.05,
    )
    assert not r.success and r.status == "invalid end point"


def test_a_stop_request_ends_the_repair(arm, arm_domain, base_blocker):
    path = np.stack([arm.start_q, arm.goal_q])
    r = repair_path(
        path,
        base_blocker,
        arm_domain,
        seed=0,
        problem_id=0,
        resolution=0.05,
        time_limit_s=60.0,
        stop=lambda: True,
    )
    assert not r.success and r.status == "stopped"


class _Line:
    """A 2-d planning space whose problems carry their own start and goal."""

    def endpoints(self, problem):
        return problem

    def state_bounds(self):
        return np.full(2, -10.0), np.full(2, 10.0)


def test_a_path_is_moved_onto_the_problems_end_points():
    path = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    same = on_endpoints(path, (path[0], path[-1]), _Line())
    assert same is path or np.array_equal(same, path)
    moved = on_endpoints(path, (np.array([0.0, 1.0]), np.array([2.0, 1.0])), _Line())
    assert np.array_equal(moved[0], [0.0, 1.0]) and np.array_equal(moved[-1], [2.0, 1.0])
    # the middle waypoint (half the arc length) moves by the mean of the two displacements
    np.testing.assert_allclose(moved[1], [1.0, 2.0])
