import numpy as np
import pytest

from primsel.motion.certify import path_is_certified
from primsel.motion.collision import path_is_free
from primsel.motion.planning import DEFAULT_RESOLUTION, plan


def test_plan_easy_problem_time_mode(arm, blocking_problem):
    r = plan(blocking_problem, arm, seed=1, termination="time", time_limit_s=0.3)
    assert r.solved and r.verified and r.vertices > 10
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
