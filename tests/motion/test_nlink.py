"""The n-link planar arm: kinematics, exact and certified checks, the n-link rule, clutter.

The oracles are independent of the code under test: forward kinematics as products of unit
complex numbers, collisions as numpy point-to-disc distances over many points per link,
motions interpolated finely. A sampled clearance is an upper bound of the true one, so a
certified motion must be oracle-free and a collision the oracle finds is real.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from primsel.motion.arm import Arm
from primsel.motion.certify import config_clearance, motion_certified, path_is_certified
from primsel.motion.collision import (
    config_collides,
    config_collides_q,
    configs_collide,
    densify,
    motion_collides,
    motion_collides_q,
    n_steps,
    n_steps_q,
    obstacle_tables,
    path_collision_mask,
    path_is_free,
)
from primsel.motion.features import feature_grid
from primsel.motion.geometry import link_collisions
from primsel.motion.planar_arm import (
    PlanarArmDomain,
    ProblemSampler,
    arm_of,
    make_arm,
    make_sampler,
)
from primsel.motion.planning import plan
from primsel.motion.problems import Problem
from primsel.seeding import rng as keyed_rng

REPO = Path(__file__).resolve().parents[2]
SIZES = (2, 7, 10)


def _joints_complex(q, lengths):
    """(p, n + 1) complex joint positions: z_k = sum_{j < k} L_j prod_{i <= j} e^{i q_i}."""
    q = np.atleast_2d(q)
    units = np.cumprod(np.exp(1j * q), axis=1)
    return np.concatenate([np.zeros((q.shape[0], 1)), np.cumsum(lengths * units, axis=1)], 1)


def _link_points(q, lengths, n_points):
    """(p, n * n_points) complex points spread evenly along every link."""
    z = _joints_complex(q, lengths)
    f = np.linspace(0.0, 1.0, n_points)
    pts = z[:, :-1, None] + f[None, None, :] * (z[:, 1:, None] - z[:, :-1, None])
    return pts.reshape(q.shape[0] if np.ndim(q) == 2 else 1, -1)


def _oracle_clearance(q, lengths, centres, radii, n_points=100):
    """Sampled clearance (p,) of configurations: min over points and discs of |p - c| - r."""
    pts = _link_points(q, lengths, n_points)
    out = np.full(pts.shape[0], np.inf)
    for c, r in zip(centres, radii, strict=True):
        out = np.minimum(out, np.abs(pts - complex(*c)).min(axis=1) - r)
    return out


def _oracle_motion_clearance(a, b, lengths, centres, radii, steps=1000):
    s = np.linspace(0.0, 1.0, steps + 1)[:, None]
    q = a[None, :] + s * (b - a)[None, :]
    return float(_oracle_clearance(q, lengths, centres, radii).min())


def _problems(arm, n, seed):
    return ProblemSampler(arm=arm).sample_many(seed, f"test-nlink-{arm.n_links}", range(n))


def _tables(arm, problem):
    return (arm.lengths, *obstacle_tables(arm.lengths, problem.centres, problem.radii))


# ---------------------------------------------------------------- the arm and its rule


@pytest.mark.parametrize("n", SIZES)
def test_forward_kinematics_matches_complex_products(n):
    rng = np.random.default_rng(n)
    arm = Arm(link_lengths=tuple(rng.uniform(0.05, 0.3, n)), start=(0.0,) * n, goal=(0.0,) * n)
    q = rng.uniform(-np.pi, np.pi, (40, n))
    pts = arm.joint_positions(q)
    assert pts.shape == (40, n + 1, 2)
    z = _joints_complex(q, arm.lengths)
    np.testing.assert_allclose(pts[..., 0], z.real, atol=1e-10)
    np.testing.assert_allclose(pts[..., 1], z.imag, atol=1e-10)
    np.testing.assert_allclose(arm.joint_positions(q[3]), pts[3], atol=0)


@pytest.mark.parametrize("n", (2, 3, 4, 7, 10))
def test_the_n_link_rule(n):
    arm = Arm.with_links(n)
    assert arm.n_links == arm.state_dim == n
    np.testing.assert_allclose(arm.lengths, 1.0 / n)
    assert math.isclose(arm.lengths.sum(), 1.0)
    assert arm.start == (math.pi / 4, -math.pi / 4) + (0.0,) * (n - 2)
    assert arm.goal == (3 * math.pi / 4, math.pi / 4) + (0.0,) * (n - 2)
    low, high = arm.state_bounds()
    np.testing.assert_array_equal(low, -np.pi)
    np.testing.assert_array_equal(high, np.pi)
    assert low.shape == (n,)
    # the goal is the start's mirror image in the y axis
    zs = _joints_complex(arm.start_q, arm.lengths)[0]
    zg = _joints_complex(arm.goal_q, arm.lengths)[0]
    np.testing.assert_allclose(zg, -np.conj(zs), atol=1e-12)


def test_four_links_by_the_rule_is_the_papers_arm():
    arm = Arm.with_links(4)
    assert arm == Arm()
    assert arm.link_lengths == (0.25, 0.25, 0.25, 0.25)
    assert arm.start == (math.pi / 4, -math.pi / 4, 0.0, 0.0)
    assert arm.goal == (3 * math.pi / 4, math.pi / 4, 0.0, 0.0)


def test_arm_validation_for_n_links():
    for bad in (1, 0, 2.5, True, "7"):
        with pytest.raises(ValueError, match="n_links"):
            Arm.with_links(bad)
    with pytest.raises(ValueError, match="2 or more links"):
        Arm(link_lengths=(1.0,), start=(0.0,), goal=(0.0,))
    with pytest.raises(ValueError, match="start must have 2 joint angles"):
        Arm(link_lengths=(0.5, 0.5))
    with pytest.raises(ValueError, match="goal must have 3"):
        Arm(link_lengths=(0.3, 0.3, 0.3), start=(0, 0, 0), goal=(0, 0))
    arm = Arm(link_lengths=(0.5, 0.5), start=(0.0, 0.0), goal=(1.0, 1.0))
    assert arm.state_dim == 2


def test_sweep_point_lies_on_the_arm():
    arm = Arm.with_links(7)
    for s, u in ((0.0, 1.0), (1.0, 0.0), (0.3, 0.5), (0.8, 0.93)):
        q = arm.start_q + s * (arm.goal_q - arm.start_q)
        p = arm.sweep_point(s, u)
        assert abs(np.abs(_link_points(q, arm.lengths, 20001)[0] - complex(*p)).min()) < 1e-4
        # at arc length u along the arm: beyond exactly floor(7 u) joints
        z = _joints_complex(q, arm.lengths)[0]
        k = min(int(u * 7), 6)
        assert abs(abs(complex(*p) - z[k]) - (u - k / 7)) < 1e-9


# ---------------------------------------------------------------- exact checks


@pytest.mark.parametrize("n", SIZES)
def test_exact_configuration_check_against_the_oracle(n):
    arm = Arm.with_links(n)
    rng = np.random.default_rng(10 + n)
    q = rng.uniform(-np.pi, np.pi, (400, n))
    n_decided = 0
    for problem in _problems(arm, 6, 1):
        flags = configs_collide(q, arm.lengths, problem.centres, problem.radii)
        clearance = _oracle_clearance(q, arm.lengths, problem.centres, problem.radii, 200)
        # 200 points per link: a sampled clearance is at most half a spacing above the truth
        spacing = (1.0 / n) / 199
        assert np.all(flags[clearance < 0])
        assert not np.any(flags[clearance > spacing])
        n_decided += int(np.sum((clearance < 0) | (clearance > spacing)))
        tables = _tables(arm, problem)
        state_free, _ = arm.checkers(problem, 0.05)
        for i in range(0, 400, 40):
            assert config_collides_q(q[i], *tables) == flags[i]
            assert state_free(q[i]) == (not flags[i])
            assert (config_clearance(q[i], *tables) < 0) == flags[i]
        np.testing.assert_array_equal(
            flags, link_collisions(q, arm.lengths, problem.centres, problem.radii).any(axis=1)
        )
    assert n_decided > 0.98 * 6 * 400


@pytest.mark.parametrize("n", SIZES)
def test_exact_check_near_grazing(n):
    """A disc placed at distance r +- 1e-7 from a point inside link k (perpendicular)."""
    arm = Arm.with_links(n)
    rng = np.random.default_rng(n)
    r = 0.02
    done = 0
    while done < 20:
        q = rng.uniform(-1.0, 1.0, n)
        k = int(rng.integers(n))
        z = _joints_complex(q, arm.lengths)[0]
        d = (z[k + 1] - z[k]) / abs(z[k + 1] - z[k])
        p = z[k] + rng.uniform(0.2, 0.8) * (z[k + 1] - z[k])
        normal = d * 1j * rng.choice([-1, 1])
        centre = p + normal * r
        # the other links must keep clear of the disc for the construction to decide
        others = np.delete(_link_points(q, arm.lengths, 400).reshape(n, 400), k, axis=0)
        if others.size and np.abs(others - centre).min() < r + 0.01:
            continue
        for delta, hit in ((1e-7, False), (-1e-7, True)):
            c = p + normal * (r + delta)
            prob = Problem(np.array([[c.real, c.imag]]), np.array([r]))
            assert config_collides_q(q, *_tables(arm, prob)) == hit
            assert configs_collide(q, arm.lengths, prob.centres, prob.radii)[0] == hit
        done += 1


def test_n_link_forms_equal_the_four_link_kernel_functions(arm):
    rng = np.random.default_rng(4)
    q = rng.uniform(-np.pi, np.pi, (2000, 4))
    for problem in _problems(arm, 5, 2):
        tables = _tables(arm, problem)
        for i in range(0, 2000, 10):
            assert config_collides_q(q[i], *tables) == config_collides(*q[i], *tables)
        for i in range(0, 200, 2):
            a, b = q[i], q[i] + rng.uniform(-0.4, 0.4, 4)
            assert n_steps_q(a, b, 0.05) == n_steps(*a, *b, 0.05)
            assert motion_collides_q(a, b, 0.05, *tables) == motion_collides(*a, *b, 0.05, *tables)


@pytest.mark.parametrize("n", SIZES)
def test_sampled_motion_check_and_densify_for_n_links(n):
    arm = Arm.with_links(n)
    rng = np.random.default_rng(20 + n)
    path = np.stack([arm.start_q, rng.uniform(-1, 1, n), arm.goal_q])
    dense = densify(path, 0.05)
    assert dense.shape[1] == n
    assert np.max(np.abs(np.diff(dense, axis=0))) <= 0.05 + 1e-15
    for w in path:
        assert np.any(np.all(dense == w, axis=1))
    for problem in _problems(arm, 5, 3):
        tables = _tables(arm, problem)
        mask = path_collision_mask(path, 0.05, arm.lengths, problem.centres, problem.radii)
        per_segment = [
            motion_collides_q(a, b, 0.05, *tables) for a, b in zip(path, path[1:], strict=False)
        ]
        assert any(per_segment) == bool(mask.any())
        assert path_is_free(path, 0.05, arm.lengths, problem.centres, problem.radii) == (
            not mask.any()
        )
    with pytest.raises(ValueError, match="shape"):
        configs_collide(np.zeros((2, n + 1)), arm.lengths, np.zeros((1, 2)), np.ones(1))
    with pytest.raises(ValueError, match="shape"):
        path_is_certified(path, arm.lengths[:-1], np.zeros((1, 2)), np.ones(1))


# ---------------------------------------------------------------- certified motions


@pytest.mark.parametrize("n", SIZES)
def test_certified_motions_against_the_oracle(n):
    """Motions between free configurations near the start-goal line, across cluttered
    problems (6-8 discs): many collide, many pass close to a disc."""
    arm = Arm.with_links(n)
    rng = np.random.default_rng(30 + n)
    sampler = ProblemSampler(arm=arm, min_obstacles=6, clutter=0.5)
    line = arm.goal_q - arm.start_q
    certified, clearance = [], []
    for problem in sampler.sample_many(4, "test-nlink-certify", range(4)):
        tables = _tables(arm, problem)
        got = 0
        while got < 20:
            a, b = (arm.start_q + rng.uniform() * line + rng.normal(0, 0.3, n) for _ in "ab")
            if not (config_clearance(a, *tables) > 0 and config_clearance(b, *tables) > 0):
                continue
            got += 1
            ok = motion_certified(a, b, *tables)
            assert ok == motion_certified(b, a, *tables)
            certified.append(ok)
            clearance.append(
                _oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii)
            )
    certified, clearance = np.array(certified), np.array(clearance)
    assert np.all(clearance[certified] > 0)
    assert np.sum(clearance < 0) >= 10 and not np.any(certified[clearance < 0])
    assert np.any(clearance[certified] < 0.01)  # some certified motions pass within 1 cm
    clear = clearance > 0.02
    assert clear.sum() >= 10 and certified[clear].mean() > 0.9


@pytest.mark.parametrize("n", SIZES)
def test_certified_near_grazing_motions(n):
    """The last joint turns 1.2 rad; a 5 cm disc beside the tip's circle at a gap from
    0.3 mm to 2 cm: certified and oracle-free; 1 mm inside the circle: caught by both."""
    arm = Arm.with_links(n)
    a = np.zeros(n)
    b = np.zeros(n)
    b[-1] = 1.2
    joint = (n - 1) / n

    def disc(rho):
        c = np.array([joint + rho * np.cos(0.6), rho * np.sin(0.6)])
        return Problem(c[None, :], np.array([0.05]))

    for gap in (3e-4, 1e-3, 5e-3, 2e-2):
        problem = disc(1.0 / n + gap + 0.05)
        assert motion_certified(a, b, *_tables(arm, problem))
        clearance = _oracle_motion_clearance(
            a, b, arm.lengths, problem.centres, problem.radii, steps=4000
        )
        assert 0 < clearance < gap + 1e-3
    problem = disc(1.0 / n - 1e-3 + 0.05)
    assert not motion_certified(a, b, *_tables(arm, problem))
    assert _oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii) < 0


@pytest.mark.parametrize("n", SIZES)
def test_a_motion_free_at_e_that_sweeps_through_a_disc_is_not_certified(n):
    """Joint 0 turns by e = 0.05 rad: the point 0.9 m out moves 4.5 cm; a 3 cm disc
    between the two sampled configurations."""
    arm = Arm.with_links(n)
    a = np.zeros(n)
    b = np.zeros(n)
    b[0] = 0.05
    mid = 0.9 * np.array([np.cos(0.025), np.sin(0.025)])
    problem = Problem(mid[None, :], np.array([0.015]))
    tables = _tables(arm, problem)
    assert not motion_collides_q(a, b, 0.05, *tables)
    assert path_is_free(np.stack([a, b]), 0.05, arm.lengths, problem.centres, problem.radii)
    assert _oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii) < 0
    assert not motion_certified(a, b, *tables)
    assert not arm.path_is_valid(np.stack([a, b]), problem, 0.05)
    _, motion_free = arm.checkers(problem, 0.05)
    assert not motion_free(a, b)


# ---------------------------------------------------------------- problems and clutter


def _todays_draw(seed, pool, pid, arm):
    """The sampler's documented stream without clutter: count, then centre and radius per
    obstacle, redrawn while it touches the arm at start or goal."""
    g = keyed_rng(seed, pool, pid)
    m = int(g.integers(1, 9))
    q = np.stack([arm.start_q, arm.goal_q])
    centres, radii = [], []
    for _ in range(m):
        while True:
            c = g.uniform(-1.2, 1.2, size=2)
            r = float(g.uniform(0.05, 0.25))
            if not link_collisions(q, arm.lengths, c[None, :], np.array([r])).any():
                break
        centres.append(c)
        radii.append(r)
    return np.array(centres), np.array(radii)


def test_four_links_by_the_rule_draws_todays_problems_and_features():
    default = PlanarArmDomain(Arm(), ProblemSampler(), 10)
    ruled = make_arm({"n_links": 4})
    by_rule = PlanarArmDomain(ruled, make_sampler(ruled, _problems_cfg(clutter=0.0)), 10)
    for pool in ("library", "train", "test"):
        a = default.sample_many(0, pool, range(50))
        b = by_rule.sample_many(0, pool, range(50))
        for pid, (p, q) in enumerate(zip(a, b, strict=True)):
            np.testing.assert_array_equal(p.centres, q.centres)
            np.testing.assert_array_equal(p.radii, q.radii)
            assert p.n_rejected == q.n_rejected
            if pid < 10:
                centres, radii = _todays_draw(0, pool, pid, Arm())
                np.testing.assert_array_equal(q.centres, centres)
                np.testing.assert_array_equal(q.radii, radii)
        np.testing.assert_array_equal(default.features(a), by_rule.features(b))


def test_features_do_not_depend_on_the_arm():
    probs = ProblemSampler().sample_many(1, "test-nlink-features", range(20))
    grid = feature_grid(1.2, 10)
    want = np.array(
        [
            np.maximum(
                (np.hypot(*(grid[:, None, :] - p.centres[None]).transpose(2, 0, 1)) - p.radii).min(
                    axis=1
                ),
                0.0,
            )
            for p in probs
        ]
    )
    for n in (4, 10):
        arm = Arm.with_links(n)
        domain = PlanarArmDomain(arm, ProblemSampler(arm=arm), 10)
        np.testing.assert_allclose(domain.features(probs), want, atol=1e-12)


def _straight_collides(arm, problem):
    straight = np.stack([arm.start_q, arm.goal_q])
    q = densify(straight, 0.005)
    return bool(configs_collide(q, arm.lengths, problem.centres, problem.radii).any())


def test_clutter_blocks_the_straight_path_and_keeps_the_rules():
    arm = Arm.with_links(10)
    plain = ProblemSampler(arm=arm).sample_many(0, "train", range(100))
    cluttered_sampler = ProblemSampler(arm=arm, clutter=0.5)
    cluttered = cluttered_sampler.sample_many(0, "train", range(100))
    rate_plain = np.mean([_straight_collides(arm, p) for p in plain])
    rate_cluttered = np.mean([_straight_collides(arm, p) for p in cluttered])
    assert rate_cluttered >= 0.9
    assert rate_cluttered >= rate_plain + 0.15
    # the other rules hold: clear of start and goal, radii and box, same counts, keyed
    q = np.stack([arm.start_q, arm.goal_q])
    for p, r in zip(plain, cluttered, strict=True):
        assert p.n_obstacles == r.n_obstacles  # the count is the stream's first draw
        assert not link_collisions(q, arm.lengths, r.centres, r.radii).any()
        assert np.all((r.radii >= 0.05) & (r.radii <= 0.25))
        assert np.all(np.abs(r.centres) <= 1.2)
    again = cluttered_sampler.sample(0, "train", 17)
    np.testing.assert_array_equal(again.centres, cluttered[17].centres)


def test_full_clutter_puts_every_obstacle_by_the_sweep():
    arm = Arm.with_links(7)
    s = np.linspace(0, 1, 201)[:, None]
    sweep = _link_points(arm.start_q + s * (arm.goal_q - arm.start_q), arm.lengths, 50).ravel()
    for p in ProblemSampler(arm=arm, clutter=1.0).sample_many(2, "x", range(40)):
        for c, r in zip(p.centres, p.radii, strict=True):
            # offset within [-r, r]^2, then at most 5 cm of clipping to the box
            assert np.abs(sweep - complex(*c)).min() <= math.sqrt(2) * (r + 0.05) + 0.01


def test_clutter_validation():
    with pytest.raises(ValueError, match="clutter"):
        ProblemSampler(clutter=1.5)
    for bad in (-0.1, 1.5, "a", True, None):
        with pytest.raises(ValueError, match=r"motion\.problems\.clutter"):
            make_sampler(Arm(), _problems_cfg(clutter=bad))


# ---------------------------------------------------------------- config and the kernel


def _problems_cfg(**extra):
    cfg = {"min_obstacles": 1, "max_obstacles": 8, "box": 1.2, "min_radius": 0.05}
    return {**cfg, "max_radius": 0.25, "grid": 10, **extra}


def test_config_arm_forms_and_errors():
    config = yaml.safe_load((REPO / "config.yaml").read_text())
    assert make_arm(config["motion"]["arm"]) == Arm()
    assert make_arm({"n_links": 7}) == Arm.with_links(7)
    cases = [
        ({"n_links": 7, "start": [0] * 7}, "not both"),
        ({"n_links": 1}, r"motion\.arm\.n_links"),
        ({"n_links": 2.5}, r"motion\.arm\.n_links"),
        ({"link_lengths": [0.5, 0.5], "start": [0, 0]}, "missing goal"),
        ({"link_lengths": [0.5, 0.5], "start": [0, 0, 0], "goal": [0, 0]}, r"motion\.arm: start"),
        ({"n_link": 7}, r"motion\.arm: unknown keys \['n_link'\]"),
    ]
    for cfg, match in cases:
        with pytest.raises(ValueError, match=match):
            make_arm(cfg)
    domain = PlanarArmDomain.from_config(
        {"arm": {"n_links": 7}, "problems": _problems_cfg(clutter=0.25)}
    )
    assert domain.state_dim == 7 and domain.sampler.clutter == 0.25
    assert domain.sample(0, "train", 3).n_obstacles >= 1


def test_schema_accepts_the_new_keys_only_in_their_forms():
    jsonschema = pytest.importorskip("jsonschema")
    schema = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
    config = yaml.safe_load((REPO / "config.yaml").read_text())
    validator = jsonschema.Draft202012Validator(schema)
    assert not list(validator.iter_errors(config))

    def errors(arm=None, clutter=None):
        c = copy.deepcopy(config)
        if arm is not None:
            c["motion"]["arm"] = arm
        if clutter is not None:
            c["motion"]["problems"]["clutter"] = clutter
        return list(validator.iter_errors(c))

    assert not errors(arm={"n_links": 7}, clutter=0.5)
    assert not errors(arm={"link_lengths": [0.5] * 2, "start": [0, 0], "goal": [1, 1]})
    assert errors(arm={"n_links": 7, "goal": [0] * 7})
    assert errors(arm={"n_links": 1})
    assert errors(arm={"link_lengths": [0.5, 0.5]})
    assert errors(clutter=1.5)


def test_the_arm_of_a_four_link_domain_is_the_papers_arm():
    assert arm_of(PlanarArmDomain(Arm.with_links(4)), "x") == Arm()
    assert arm_of(PlanarArmDomain(Arm.with_links(7)), "x").n_links == 7


# ---------------------------------------------------------------- planning


def test_planning_a_seven_link_problem_returns_a_certified_path():
    arm = Arm.with_links(7)
    sampler = ProblemSampler(arm=arm, clutter=0.5)
    solved = 0
    for pid in range(4):
        problem = sampler.sample(0, "test-nlink-plan", pid)
        r = plan(problem, arm, seed=pid, termination="vertices", n_vertices=300)
        if not r.solved:
            continue
        solved += 1
        assert r.verified and r.path.shape[1] == 7
        np.testing.assert_array_equal(r.path[0], arm.start_q)
        np.testing.assert_array_equal(r.path[-1], arm.goal_q)
        assert path_is_certified(r.path, arm.lengths, problem.centres, problem.radii)
        for a, b in zip(r.path[:-1], r.path[1:], strict=True):
            assert _oracle_motion_clearance(a, b, arm.lengths, problem.centres, problem.radii) > 0
        via_domain = plan(
            problem, PlanarArmDomain(arm), seed=pid, termination="vertices", n_vertices=300
        )
        np.testing.assert_array_equal(via_domain.path, r.path)
    assert solved >= 2
