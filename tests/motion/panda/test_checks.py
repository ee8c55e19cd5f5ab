"""The compiled configuration check against the numpy oracle, and the valid problems."""

import numpy as np
import pytest

from primsel.motion.panda.checks import (
    clearances,
    config_collides,
    configs_collide,
    motion_sampled_collides,
    workspace,
)
from primsel.motion.panda.oracle import clearance_np, collisions_np, obstacle_gaps
from primsel.motion.panda.oracle import sphere_centres_np as centres_np
from primsel.motion.panda.robot import panda_model
from primsel.motion.panda.scenes import (
    INVALID_PROBLEMS,
    SCENARIOS,
    PandaScene,
    load_all,
    load_problem,
)

#: Rounding band: configurations this close to contact may be decided either way.
BAND = 1e-9


@pytest.fixture(scope="module")
def model():
    return panda_model()


@pytest.fixture(scope="module")
def kernel(model):
    return model.kernel()


@pytest.fixture(scope="module")
def problems():
    """Two problems of every scenario."""
    return [load_problem(s, i) for s in SCENARIOS for i in (7, 64)]


def empty_problem(like):
    """``like`` without obstacles: only self collision and the limits remain."""
    from dataclasses import replace

    z3, z33 = np.zeros((0, 3)), np.zeros((0, 3, 3))
    return replace(like, box_centre=z3, box_axes=z33, box_half=z3, capsule_a=z3,
                   capsule_b=z3, capsule_radius=np.zeros(0), names=())  # fmt: skip


def near_contact(model, problem, g, n):
    """Configurations at graded distances from contact: a free and a colliding
    configuration, the contact between them found by bisection, then offsets along the
    line of 1e-2 .. 1e-7 of its length either side."""
    out = []
    while len(out) < n:
        a = problem.start + g.normal(0, 0.05, 7)
        b = g.uniform(model.lower, model.upper)
        ca, cb = clearance_np(model, problem, np.stack([a, b]))
        if not (ca > 0 >= cb):
            continue
        lo, hi = 0.0, 1.0
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            if clearance_np(model, problem, (a + mid * (b - a))[None])[0] > 0:
                lo = mid
            else:
                hi = mid
        for off in (1e-2, 1e-3, 1e-5, 1e-7, -1e-7, -1e-5, -1e-3, -1e-2):
            out.append(a + np.clip(lo + off, 0, 1) * (b - a))
    return np.array(out)


def test_the_compiled_check_decides_as_the_numpy_oracle(model, kernel, problems):
    g = np.random.default_rng(5)
    n_hit = n_free = n_near = n_band = 0
    for p in problems:
        scene = PandaScene.of(p)
        Q = np.vstack([
            g.uniform(model.lower, model.upper, (60, 7)),  # mostly colliding
            p.start + g.normal(0, 0.3, (30, 7)),  # near the start, graded
            p.goal + g.normal(0, 0.3, (30, 7)),
            near_contact(model, p, g, 16),
            np.clip(p.goal + g.normal(0, 0.3, (4, 7)), -10, 10) * [1, 1, 1, 1, 1, 5, 1],
        ])  # fmt: skip
        hit = np.empty(len(Q), dtype=bool)
        configs_collide(kernel, scene, Q, hit)
        oracle = collisions_np(model, p, Q)
        gap = clearance_np(model, p, Q)
        inside = np.all((Q >= model.lower) & (Q <= model.upper), axis=1)
        decided = ~inside | (np.abs(gap) > BAND)
        np.testing.assert_array_equal(hit[decided], oracle[decided])
        assert [config_collides(kernel, scene, q) for q in Q[:10]] == hit[:10].tolist()
        n_hit += hit.sum()
        n_free += (~hit).sum()
        n_near += (inside & (np.abs(gap) < 1e-3)).sum()
        n_band += (~decided).sum()
    assert n_hit > 300 and n_free > 300  # both outcomes, in quantity
    assert n_near > 100  # many configurations within 1 mm of contact, either side
    assert n_band <= 2


def test_self_collision_alone_is_detected(model, kernel):
    p = empty_problem(load_problem("cage", 1))
    g = np.random.default_rng(6)
    Q = g.uniform(model.lower, model.upper, (400, 7))
    hit = np.empty(len(Q), dtype=bool)
    configs_collide(kernel, PandaScene.of(p), Q, hit)
    oracle = collisions_np(model, p, Q)
    decided = np.abs(clearance_np(model, p, Q)) > BAND
    np.testing.assert_array_equal(hit[decided], oracle[decided])
    assert 0.05 < hit.mean() < 0.95


def test_clearances_are_lower_bounds_and_exact_near_contact(model, kernel, problems):
    g = np.random.default_rng(7)
    for p in problems[::3]:
        scene = PandaScene.of(p)
        ws = workspace(kernel)
        d_link, d_pair = np.empty(11), np.empty(21)
        lb = np.empty(p.n_boxes + p.n_capsules)
        Q = p.goal + g.normal(0, 0.4, (40, 7))
        X = centres_np(model, Q)
        per_sphere = obstacle_gaps(model, p, X).min(axis=2)  # (p, S)
        for i, q in enumerate(Q):
            worst = clearances(kernel, scene, q, ws, d_link, d_pair, lb)
            exact = np.array([per_sphere[i, model.sphere_link == k].min() for k in range(11)])
            np.testing.assert_allclose(d_link, exact, atol=1e-12)  # obstacles: exact
            true = clearance_np(model, p, q[None])[0]
            assert worst <= true + 1e-12
            if true < 0.1:
                assert worst == pytest.approx(true, abs=1e-12)


def test_the_sampled_motion_check_samples_32_per_unit(model, kernel, problems):
    g = np.random.default_rng(8)
    p = problems[4]
    scene = PandaScene.of(p)
    for _ in range(20):
        a = p.start
        b = p.start + g.normal(0, 0.5, 7)
        k = max(1, int(np.ceil(32 * np.linalg.norm(b - a))))
        samples = a + np.linspace(0, 1, k + 1)[:, None] * (b - a)
        expected = collisions_np(model, p, samples).any()
        assert motion_sampled_collides(kernel, scene, a, b, 32.0) == expected


def test_699_of_the_700_problems_are_valid_the_invalid_one_a_goal(model, kernel):
    """VAMP reports 699 of 700 valid. Here the invalid one is table_pick 41: at its goal a
    sphere of the hand penetrates the thin box Object3 by 3.6 mm."""
    problems = load_all()
    assert len(problems) == 700
    bad = []
    for p in problems:
        scene = PandaScene.of(p)
        for end, q in (("start", p.start), ("goal", p.goal)):
            if config_collides(kernel, scene, q):
                bad.append((p.name, end))
    assert len(problems) - len({name for name, _ in bad}) == 699
    assert bad == [("table_pick/41", "goal")]
    assert {n for n, _ in bad} == {f"{s}/{i}" for s, ids in INVALID_PROBLEMS.items() for i in ids}
    p = load_problem("table_pick", 41)
    gaps = obstacle_gaps(model, p, centres_np(model, p.goal[None]))[0]
    s, o = np.unravel_index(np.argmin(gaps), gaps.shape)
    assert model.link_names[model.sphere_link[s]] == "panda_hand"
    assert p.names[o] == "Object3"
    assert gaps[s, o] == pytest.approx(-0.0036, abs=1e-4)
    assert collisions_np(model, p, p.goal[None])[0]
