"""The Panda behind the trial loop's seam: the loop against the numpy reference."""

import numpy as np
import pytest

from primsel.motion.adaptation import AdaptParams, adapt_once, failure_rates
from primsel.motion.adaptation.reference import failure_rates_reference
from primsel.motion.panda.loop_robot import panda_robot
from primsel.motion.panda.oracle import collisions_np
from primsel.motion.panda.robot import panda_model
from primsel.motion.panda.scenes import load_problem

PARAMS = AdaptParams(max_rounds=20)
FIELDS = ("success", "rounds", "checks", "cap_hit", "max_length_ratio")
#: Valid problems whose straight start-goal path is free (table_pick 1) or collides at a few
#: of its configurations at e = 0.05 (the others), so that some rates are graded.
CASES = [
    ("table_pick", 1),
    ("bookshelf_tall", 1),
    ("bookshelf_tall", 5),
    ("bookshelf_tall", 9),
    ("bookshelf_tall", 13),
    ("bookshelf_small", 1),
]


@pytest.fixture(scope="module")
def case():
    problems = [load_problem(s, i) for s, i in CASES]
    paths = [np.stack([p.start, p.goal]) for p in problems]
    own = np.arange(len(problems))
    # each problem with its own path, and two paths in another problem's scene
    prob = np.concatenate([own, [2, 5]])
    prim = np.concatenate([own, [1, 0]])
    return problems, paths, prob, prim


def test_the_loop_on_the_panda_equals_the_numpy_reference_trial_by_trial(case):
    problems, paths, prob, prim = case
    kw = {"n_trials": 6, "seed": 2, "params": PARAMS, "robot": panda_robot()}
    r1, s1 = failure_rates(paths, problems, prob, prim, return_trials=True, **kw)
    r2, s2 = failure_rates_reference(paths, problems, prob, prim, **kw)
    assert not s1["colliding"][0] and r1[0] == 0  # a free path costs nothing
    assert ((r1 > 0) & (r1 < 1)).sum() >= 2, r1  # graded rates
    np.testing.assert_array_equal(r1, r2)
    for key in ("colliding", "endpoint_collisions", "mean_checks", "mean_rounds"):
        np.testing.assert_array_equal(s1[key], s2[key], err_msg=key)
    for key in ("pair", "trial", *FIELDS):
        np.testing.assert_array_equal(s1["trials_detail"][key], s2["trials_detail"][key])
    # a success is decided at e; its certification is reported beside it
    assert 0 <= s1["uncertified_successes"].sum() <= s1["successes"].sum()


def test_adapt_once_is_trial_t_of_failure_rates_and_its_path_is_free(case):
    problems, paths, prob, prim = case
    robot = panda_robot()
    model = panda_model()
    _, st = failure_rates(
        paths, problems, [2], [2], n_trials=6, seed=2, params=PARAMS, robot=robot,
        return_trials=True,
    )  # fmt: skip
    for t in range(6):
        ok, dense, rounds, _ = adapt_once(
            paths[2], problems[2], seed=2, stream="adapt", problem_id=2, primitive_id=2,
            trial=t, params=PARAMS, robot=robot,
        )  # fmt: skip
        assert ok == st["trials_detail"]["success"][t]
        assert rounds == st["trials_detail"]["rounds"][t]
        np.testing.assert_array_equal(dense[[0, -1]], paths[2])
        if ok:  # every configuration of the adapted dense path is free
            assert not collisions_np(model, problems[2], dense).any()
            assert np.all((dense >= robot.lower) & (dense <= robot.upper))


def test_paths_must_have_seven_joints(case):
    problems, _, _, _ = case
    with pytest.raises(ValueError):
        failure_rates([np.zeros((2, 4))], problems[:1], [0], [0], robot=panda_robot())
