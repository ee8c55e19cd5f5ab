"""The domain seam: the planar arm behind primsel.motion.domain behaves as the arm itself."""

import numpy as np
import pytest

from primsel.codebase import direct_imports
from primsel.motion.adaptation import AdaptParams, failure_rates
from primsel.motion.adaptation.arm_robot import arm_robot
from primsel.motion.arm import Arm
from primsel.motion.costs import COST_STREAMS, cost_shard
from primsel.motion.domain import (
    ADAPT_KEYS,
    ARM_DOMAINS,
    MotionDomain,
    domain_config,
    make_domain,
)
from primsel.motion.features import feature_grid, features
from primsel.motion.planar_arm import PlanarArmDomain, ProblemSampler, arm_of
from primsel.motion.planning import plan
from primsel.motion.study import pool_problems, sample_pools

ARM = {"link_lengths": [0.3, 0.25, 0.25, 0.2], "start": [0.5, -0.5, 0, 0], "goal": [2, 1, 0, 0]}
PROBLEMS = {
    "min_obstacles": 2,
    "max_obstacles": 5,
    "box": 1.1,
    "min_radius": 0.05,
    "max_radius": 0.2,
    "grid": 6,
}
MOTION = {"seeds": [0], "arm": ARM, "problems": PROBLEMS, "pools": {"train": 3}}


def test_config_selects_the_domain_and_its_sections():
    assert domain_config(MOTION) == {"domain": "planar_arm", "arm": ARM, "problems": PROBLEMS}
    assert domain_config({**MOTION, "domain": "point_disc"}, problems=False) == {
        "domain": "point_disc",
        "point_disc": {},
    }
    with pytest.raises(ValueError, match="unknown motion domain"):
        domain_config({**MOTION, "domain": "snake"})
    d = make_domain(MOTION)
    assert isinstance(d, MotionDomain) and d.name == "planar_arm"
    assert d.arm == Arm(tuple(ARM["link_lengths"]), tuple(ARM["start"]), tuple(ARM["goal"]))


def test_the_arm_domain_samples_and_features_like_the_arm_sampler():
    d = make_domain(MOTION)
    sampler = ProblemSampler(arm=d.arm, min_obstacles=2, max_obstacles=5, box=1.1, max_radius=0.2)
    for i in range(5):
        a, b = d.sample(4, "train", i), sampler.sample(4, "train", i)
        np.testing.assert_array_equal(a.centres, b.centres)
        np.testing.assert_array_equal(a.radii, b.radii)
    probs = d.sample_many(4, "train", range(5))
    np.testing.assert_array_equal(d.features(probs), features(probs, feature_grid(1.1, 6)))
    arrays, summary = sample_pools(d, 4, {"train": 5})
    assert arrays["train_X"].shape == (5, 36) and summary["train"]["n_problems"] == 5
    for p, q in zip(probs, pool_problems(arrays, "train", d), strict=True):
        np.testing.assert_array_equal(p.centres, q.centres)
        assert p.n_rejected == q.n_rejected
    with pytest.raises(ValueError, match="without motion.problems"):
        make_domain(domain_config(MOTION, problems=False)).features(probs)


def test_planning_through_the_domain_equals_planning_with_the_arm(arm, blocking_problem):
    domain = PlanarArmDomain.for_arm(arm)
    assert isinstance(domain, PlanarArmDomain) and domain.arm is arm
    a = plan(blocking_problem, domain, seed=3, termination="vertices", n_vertices=250)
    b = plan(blocking_problem, arm, seed=3, termination="vertices", n_vertices=250)
    assert a.solved and a.vertices == b.vertices == 250
    np.testing.assert_array_equal(a.path, b.path)
    assert domain.path_is_valid(a.path, blocking_problem, 0.05)


def test_costs_through_the_domain_equal_the_arm_kernel(tiny_library, arm):
    paths, problems = tiny_library
    params = AdaptParams(max_rounds=4)
    kw = {"seed": 2, "n_trials": 5, "params": params}
    pairs = (np.array([0, 1, 3, 7]), np.array([0, 2, 1, 3]))
    by_domain, _ = cost_shard(
        paths, problems, *pairs, split="train", domain=PlanarArmDomain.for_arm(arm), **kw
    )
    by_kernel, stats = failure_rates(
        paths, problems, *pairs, stream=COST_STREAMS["train"], robot=arm_robot(arm), **kw
    )
    np.testing.assert_array_equal(by_domain["rate"], by_kernel)
    np.testing.assert_array_equal(by_domain["colliding"], stats["colliding"])
    with pytest.raises(TypeError, match="need an Arm"):
        PlanarArmDomain.for_arm("arm")


def test_every_domain_has_an_empty_problem_and_default_adaptation_settings(arm):
    for d in (PlanarArmDomain(arm), make_domain({"domain": "point_disc"})):
        empty = d.empty_problem()
        assert d.path_is_valid(np.stack([d.start_q, d.goal_q]), empty, 0.05)
        assert d.adapt_params().resolution > 0
        # a motion.adapt section with only the keys the domain reads is enough
        cfg = dict.fromkeys(ADAPT_KEYS[d.name], 1)
        cfg.update(resolution=0.02, time_limit_s=None, length_cap=2.0)
        params = d.adapt_params({k: v for k, v in cfg.items() if k in ADAPT_KEYS[d.name]})
        assert params.resolution == 0.02 and params.max_rounds == 1
    assert PlanarArmDomain(arm).adapt_params() == AdaptParams()


def test_only_the_arm_domain_hands_out_the_compiled_arm(arm):
    assert arm_of(arm, "x") is arm and arm_of(PlanarArmDomain(arm), "x") is arm
    assert "planar_arm" in ARM_DOMAINS and "point_disc" not in ARM_DOMAINS
    with pytest.raises(ValueError, match=r"the report needs the planar_arm domain .*point_disc"):
        arm_of(make_domain({"domain": "point_disc"}), "the report")
    with pytest.raises(TypeError, match="needs an Arm"):
        arm_of(None, "the report")


ARM_INTERNALS = (
    "primsel.motion.arm",
    "primsel.motion.geometry",
    "primsel.motion.collision",
    "primsel.motion.problems",
    "primsel.motion.features",
    "primsel.motion.problem_files",
    "primsel.motion.disc_domain",
    "primsel.motion.adaptation",
    "primsel.motion.planar_arm",
    "primsel.motion.point_robot",
    "primsel.selection.collision_count",
)


@pytest.mark.parametrize(
    "module",
    [
        "primsel.motion.study",
        "primsel.motion.costs",
        "primsel.online.pipeline",
        "primsel.online.study",
        "primsel.online.stats",
        "primsel.sweeps.adaptation",
    ],
)
def test_the_pipelines_reach_the_robot_through_the_seam_only(module):
    reached = {m for m in direct_imports(module) if m.startswith(ARM_INTERNALS)}
    assert not reached, f"{module} imports {sorted(reached)}"
