"""Shared fixtures: small synthetic datasets and a tiny motion library; and, for a parallel
session, the compiled kernels warmed before the workers start."""

import subprocess
import sys
import time

import numpy as np
import pytest

from primsel.motion.arm import Arm
from primsel.motion.planar_arm import PlanarArmDomain, ProblemSampler
from primsel.motion.planning import plan
from primsel.motion.problems import Problem
from primsel.synthetic.datasets import SyntheticSpec, make_synthetic
from primsel.warmup import WARM_GROUPS


def pytest_sessionstart(session):
    """Before pytest-xdist's workers start (``-n``), fill the kernel cache once
    (:mod:`primsel.warmup`, one process per group): otherwise both workers and the first
    jobs of every workflow build compile the same kernels side by side."""
    config = session.config
    if hasattr(config, "workerinput") or not getattr(config.option, "numprocesses", None):
        return
    t0 = time.monotonic()
    procs = {
        group: subprocess.Popen(
            [sys.executable, "-m", "primsel.warmup", group],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        for group in WARM_GROUPS
    }
    failed = []
    for group, proc in procs.items():
        out, _ = proc.communicate()
        if proc.returncode != 0:  # the tests compile what is missing, and report real errors
            failed.append(f"{group}: {out.strip().splitlines()[-1:]}")
    reporter = config.pluginmanager.get_plugin("terminalreporter")
    if reporter is not None:
        reporter.write_line(
            f"kernel cache warmed in {time.monotonic() - t0:.0f} s ({', '.join(procs)})"
            + (f"; failed: {failed}" if failed else "")
        )


@pytest.fixture(scope="session")
def noisy_small():
    """A small Noisy dataset (k=5, 300 train, 200 test) for fast learner tests."""
    return make_synthetic(
        SyntheticSpec(n_primitives=5, dim=4, alpha=2.0, noise_dims=2, n_train=300, n_test=200),
        seed=3,
    )


@pytest.fixture()
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def arm() -> Arm:
    return Arm()


@pytest.fixture(scope="session")
def arm_domain(arm) -> PlanarArmDomain:
    """The planar-arm domain of ``arm`` (without problem settings), for the pipelines."""
    return PlanarArmDomain.for_arm(arm)


@pytest.fixture(scope="session")
def tiny_library():
    """(paths, problems): 4 planned primitives and 12 new problems (deterministic)."""
    sampler = ProblemSampler()
    paths = []
    pid = 0
    while len(paths) < 4:
        r = plan(
            sampler.sample(7, "test-library", pid),
            Arm(),
            seed=pid,
            termination="vertices",
            n_vertices=400,
        )
        pid += 1
        if r.solved:
            paths.append(r.path)
    problems = sampler.sample_many(7, "test-problems", range(12))
    return paths, problems


@pytest.fixture(scope="session")
def straight_path(arm) -> np.ndarray:
    return np.stack([arm.start_q, arm.goal_q])


@pytest.fixture(scope="session")
def blocking_problem(arm) -> Problem:
    """An obstacle on the straight start-goal sweep (tip passes (0, 1)) but clear of both."""
    return Problem(np.array([[0.0, 0.8]]), np.array([0.15]))


@pytest.fixture(scope="session")
def base_blocker() -> Problem:
    """Unsolvable: joint 1 must pass pi/2 (its limits forbid the way round below), and then
    link 1 (0,0)-(0,0.25) is inside this obstacle; it is clear of the start and the goal."""
    return Problem(np.array([[0.0, 0.2]]), np.array([0.1]))
