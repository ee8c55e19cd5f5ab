"""The point robot among discs: the second motion domain behind primsel.motion.domain."""

import numpy as np
import pytest

from primsel.motion.adaptation.reference import failure_rates_reference
from primsel.motion.domain import MotionDomain, make_domain
from primsel.motion.planning import plan
from primsel.motion.point_robot import (
    DiscSettings,
    PointAdaptParams,
    PointDiscDomain,
    densify,
    segments_hit,
)
from primsel.motion.problems import Problem

PROBLEMS = {
    "min_obstacles": 1,
    "max_obstacles": 6,
    "box": 1.2,
    "min_radius": 0.05,
    "max_radius": 0.25,
    "grid": 10,
}


@pytest.fixture(scope="module")
def point():
    return PointDiscDomain(problems=DiscSettings(**PROBLEMS))


@pytest.fixture(scope="module")
def wall():
    """A disc on the straight start-goal segment, clear of both end points."""
    return Problem(np.array([[0.0, 0.05]]), np.array([0.3]))


def sampled_clearance(path, problem, n=2000):
    """Smallest (distance to a centre - radius) over points every path_length / n."""
    pts = np.concatenate(
        [
            a + np.linspace(0, 1, n)[:, None] * (b - a)
            for a, b in zip(path[:-1], path[1:], strict=True)
        ]
    )
    d = np.linalg.norm(pts[:, None, :] - problem.centres[None], axis=2) - problem.radii[None]
    return d.min()


def test_segment_test_is_exact_and_strict():
    c, r = np.array([[0.0, 0.0]]), np.array([0.5])
    a = np.array([[-1.0, 0.5], [-1.0, 0.49], [0.1, 0.1], [0.6, 0.0], [-1.0, -1.0]])
    b = np.array([[1.0, 0.5], [1.0, 0.49], [0.1, 0.1], [2.0, 0.0], [1.0, 1.0]])
    # tangent (distance exactly r) is free; 0.49 hits; a point inside; beyond; a diagonal
    assert segments_hit(a, b, c, r).tolist() == [False, True, True, False, True]
    assert not segments_hit(a, b, np.zeros((0, 2)), np.zeros(0)).any()


def test_segment_test_agrees_with_fine_sampling_and_the_planner_checkers(point):
    g = np.random.default_rng(4)
    a, b = g.uniform(-1.2, 1.2, (300, 2)), g.uniform(-1.2, 1.2, (300, 2))
    prob = Problem(g.uniform(-1, 1, (3, 2)), g.uniform(0.1, 0.3, 3))
    hit = segments_hit(a, b, prob.centres, prob.radii)
    clear = np.array(
        [sampled_clearance(np.stack([p, q]), prob, 5000) for p, q in zip(a, b, strict=True)]
    )
    decided = np.abs(clear) > 1e-3  # fine sampling cannot decide grazing segments
    assert np.array_equal(hit[decided], clear[decided] < 0)
    assert hit.any() and not hit.all()
    state_free, motion_free = point.checkers(prob, 0.05)
    assert [not motion_free(p, q) for p, q in zip(a, b, strict=True)] == hit.tolist()
    inside = segments_hit(a, a, prob.centres, prob.radii)
    assert [not state_free(p) for p in a] == inside.tolist()


def test_densify_keeps_waypoints_within_the_resolution():
    path = np.array([[-1.0, 0.0], [0.0, 0.33], [1.0, 0.0]])
    d = densify(path, 0.05)
    assert np.abs(np.diff(d, axis=0)).max() <= 0.05 + 1e-12
    for w in path:
        assert np.any(np.all(d == w, axis=1))
    np.testing.assert_array_equal(d[[0, -1]], path[[0, -1]])


def test_sampler_is_keyed_and_keeps_start_and_goal_free(point):
    a = point.sample(3, "train", 7)
    np.testing.assert_array_equal(a.centres, point.sample(3, "train", 7).centres)
    probs = point.sample_many(0, "test", range(100))
    assert {p.n_obstacles for p in probs} <= set(range(1, 7))
    for p in probs:
        for q in (point.start_q, point.goal_q):
            assert np.all(np.linalg.norm(p.centres - q, axis=1) >= p.radii)
        assert np.all(np.abs(p.centres) <= 1.2) and np.all(p.radii >= 0.05)
    f = point.features(probs[:3])
    assert f.shape == (3, 100) and np.all(f >= 0)
    assert point.problem_summary(probs)["n_obstacles"] == sum(p.n_obstacles for p in probs)


def test_prm_star_plans_around_a_disc(point, wall):
    r = plan(wall, point, seed=2, termination="vertices", n_vertices=300)
    assert r.solved and r.verified and r.path.shape[1] == 2
    np.testing.assert_array_equal(r.path[[0, -1]], [point.start_q, point.goal_q])
    assert sampled_clearance(r.path, wall) >= -1e-12
    assert r.cost > 2.0  # longer than the blocked straight line
    again = plan(wall, point, seed=2, termination="vertices", n_vertices=300)
    np.testing.assert_array_equal(r.path, again.path)
    boxed = Problem(np.array([[-1.0, 0.0]]), np.array([0.2]))  # covers the start
    assert plan(boxed, point, termination="vertices", n_vertices=10).status == (
        "invalid start or goal"
    )


def test_failure_rates_adapt_colliding_paths_and_agree_with_adapt_once(point, wall):
    straight = np.stack([point.start_q, point.goal_q])
    around = np.array([point.start_q, [0.0, -0.5], point.goal_q])
    empty = Problem(np.zeros((0, 2)), np.zeros(0))
    params = PointAdaptParams(sigma=0.1, max_rounds=30)
    problems, paths = [empty, wall], [straight, around]
    prob, prim = np.array([0, 1, 1]), np.array([0, 0, 1])
    rates, st = point.failure_rates(
        paths, problems, prob, prim, n_trials=12, seed=1, stream="s", params=params
    )
    assert st["colliding"].tolist() == [False, True, False]
    assert rates[0] == 0 and rates[2] == 0 and st["trials"] == 12
    assert 0 <= rates[1] < 1  # some trials push the path off the disc
    np.testing.assert_allclose(rates * 12, np.round(rates * 12))
    ok = []
    pair = {"seed": 1, "stream": "s", "problem_id": 1, "primitive_id": 0, "params": params}
    for t in range(12):
        s, dense, rounds, _ = point.adapt_once(straight, wall, trial=t, **pair)
        ok.append(s)
        np.testing.assert_array_equal(dense[[0, -1]], straight)
        if s:  # success is decided at e: no point of the dense path lies in the disc
            assert rounds >= 1 and not segments_hit(dense, dense, wall.centres, wall.radii).any()
            assert np.abs(np.diff(dense, axis=0)).max() <= params.resolution + 1e-12
    assert rates[1] == pytest.approx(1 - np.mean(ok))
    # a success is also certified by the exact segment test, or counted as not
    n_certified = st["successes"][1] - st["uncertified_successes"][1]
    assert 0 <= n_certified <= st["successes"][1]
    covered = Problem(np.array([[1.0, 0.0]]), np.array([0.1]))  # the goal inside a disc
    r, st = point.failure_rates(
        [around], [covered], [0], [0], n_trials=3, seed=0, stream="s", params=params
    )
    assert r.tolist() == [1.0] and st["endpoint_collisions"].tolist() == [True]


def test_the_trial_loop_with_the_points_checks_equals_the_numpy_reference(point):
    """The compiled loop on the point robot against the numpy reference with the point's own
    numpy check (segments_hit): every trial's outcome, rounds and checks."""
    problems = point.sample_many(2, "loop-vs-reference", range(8))
    straight = np.stack([point.start_q, point.goal_q])
    bent = np.array([point.start_q, [0.0, 0.6], point.goal_q])
    paths = [straight, bent]
    prob, prim = np.repeat(np.arange(8), 2), np.tile(np.arange(2), 8)
    params = PointAdaptParams(sigma=0.08, max_rounds=20)
    robot = point.robot()
    r1, s1 = point.failure_rates(
        paths, problems, prob, prim, n_trials=10, seed=4, stream="s", params=params
    )
    r2, s2 = failure_rates_reference(
        paths, problems, prob, prim, robot=robot, n_trials=10, seed=4, stream="s", params=params
    )
    assert s1["n_colliding"] >= 4 and np.any((r1 > 0) & (r1 < 1))
    np.testing.assert_array_equal(r1, r2)
    np.testing.assert_array_equal(s1["mean_checks"], s2["mean_checks"])
    np.testing.assert_array_equal(s1["mean_rounds"], s2["mean_rounds"])


def test_registry_packing_and_config(point):
    cfg = {
        "domain": "point_disc",
        "point_disc": {"start": [-0.5, -0.5], "goal": [0.5, 0.8], "sigma": 0.1},
        "problems": PROBLEMS,
        "arm": {"link_lengths": [1, 1, 1, 1], "start": [0] * 4, "goal": [0] * 4},
    }
    d = make_domain(cfg)
    assert isinstance(d, MotionDomain) and d.name == "point_disc"
    np.testing.assert_array_equal(d.goal_q, [0.5, 0.8])
    assert d.adapt_params({"resolution": 0.02, "max_rounds": 3, "length_cap": 2.0}).sigma == 0.1
    with pytest.raises(ValueError, match="without motion.problems"):
        make_domain({"domain": "point_disc"}).sample(0, "train", 0)
    with pytest.raises(ValueError, match="unknown motion domain"):
        make_domain({"domain": "hovercraft"})
    paths = [np.zeros((3, 2)), None]
    back = d.unpack_paths(**d.pack_paths(paths))
    assert back[1] is None and back[0].shape == (3, 2)
    probs = point.sample_many(1, "x", range(4))
    for p, q in zip(probs, point.unpack_problems(point.pack_problems(probs)), strict=True):
        np.testing.assert_array_equal(p.centres, q.centres)
