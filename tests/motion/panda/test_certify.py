"""The certified motion check against fine sampling with the numpy oracle."""

import numpy as np
import pytest

from primsel.motion.panda.certify import MIN_CLEARANCE, motion_certified, path_certified
from primsel.motion.panda.oracle import clearance_np
from primsel.motion.panda.robot import panda_model
from primsel.motion.panda.scenes import PandaScene, load_problem

#: The oracle's sampling: no sphere moves more than GAP (m) between two samples.
GAP = 1e-3


@pytest.fixture(scope="module")
def model():
    return panda_model()


@pytest.fixture(scope="module")
def kernel(model):
    return model.kernel()


def samples(kernel, a, b):
    """Samples of a -> b at which no sphere moves more than GAP between two of them."""
    speed = np.abs(b - a) @ kernel.axis_bound.max(axis=0)  # bound on any sphere's path length
    return max(16, int(np.ceil(speed / GAP)))


def sampled_clearance(model, problem, a, b, n):
    """The oracle: least clearance over n + 1 evenly spaced configurations of a -> b."""
    Q = a + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a)
    return clearance_np(model, problem, Q).min()


def random_motions(model, problem, g, n):
    """Motions from free configurations near the start or the goal, of graded lengths."""
    out = []
    while len(out) < n:
        base = problem.start if len(out) % 2 else problem.goal
        a = np.clip(base + g.normal(0, 0.1, 7), model.lower, model.upper)
        if clearance_np(model, problem, a[None])[0] <= 0:
            continue
        b = np.clip(a + g.normal(0, g.choice([0.05, 0.2, 0.5]), 7), model.lower, model.upper)
        out.append((a, b))
    return out


@pytest.mark.parametrize(
    ("scenario", "index"), [("bookshelf_thin", 3), ("table_pick", 12), ("box", 30), ("cage", 9)]
)
def test_certified_motions_are_free_under_fine_sampling(model, kernel, scenario, index):
    p = load_problem(scenario, index)
    scene = PandaScene.of(p)
    g = np.random.default_rng(index)
    n_cert = n_hit = n_clear = n_clear_cert = 0
    for a, b in random_motions(model, p, g, 16):
        cert = motion_certified(kernel, scene, a, b)
        assert cert == motion_certified(kernel, scene, b, a)  # symmetric
        fine = sampled_clearance(model, p, a, b, samples(kernel, a, b))
        if cert:
            assert fine > 0.0  # never a contact where the certificate says free
        n_cert += cert
        n_hit += fine <= 0.0
        # not trivially conservative: the certificate rejects only configurations within
        # MIN_CLEARANCE of contact, so a motion whose samples keep more than that plus what
        # a sphere can move between two samples is certified
        if fine > MIN_CLEARANCE + GAP:
            n_clear += 1
            n_clear_cert += cert
    assert n_hit >= 2 and n_cert >= 5
    assert n_clear_cert == n_clear


def test_paths_are_certified_motion_by_motion(model, kernel):
    p = load_problem("cage", 9)
    scene = PandaScene.of(p)
    g = np.random.default_rng(3)
    a = p.goal
    free = [a]
    while len(free) < 5:
        b = np.clip(free[-1] + g.normal(0, 0.05, 7), model.lower, model.upper)
        if motion_certified(kernel, scene, free[-1], b):
            free.append(b)
    C = np.array(free)
    assert path_certified(kernel, scene, C)
    assert path_certified(kernel, scene, C[:1])
    outside = C.copy()
    outside[2, 5] = model.upper[5] + 0.1  # beyond a joint limit
    assert not path_certified(kernel, scene, outside)
    # a path through the start and the goal of a scene with shelves between: not free
    blocked = load_problem("bookshelf_tall", 2)
    straight = np.stack([blocked.start, blocked.goal])
    assert sampled_clearance(model, blocked, *straight, 2000) < 0
    assert not path_certified(kernel, PandaScene.of(blocked), straight)
