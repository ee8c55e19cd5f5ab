"""The tiny study, built once per test session for the workflow tests that read its outputs."""

import copy
import json

import pytest
import yaml

from workflow.utils import (
    REPO,
    SMALL_TARGETS,
    checkout_env,
    make_workdir,
    run_snakemake,
    small_config,
)

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())


@pytest.fixture(scope="session")
def built(tmp_path_factory):
    """A work folder holding the tiny study, fully built (``snakemake --cores 2``).

    Tests may change its config, and restore it before they return. Its jobs import the
    checkout's package, as every build of the session does (``checkout_env``); a test that
    edits package code edits a copy of its own.
    """
    work = make_workdir(tmp_path_factory.mktemp("tiny"), copy.deepcopy(TINY))
    run_snakemake(work)
    return work


@pytest.fixture(scope="session")
def small_reference(tmp_path_factory):
    """The small study's targets (``small_config``, ``SMALL_TARGETS``), built once by a plain
    local run: the reference the cluster and the kill/resume tests compare against, and the
    start of the difficulty study's build (which copies it; tests never change it).

    Returns the work folder and the environment its jobs ran in, which the tests give their
    own runs: the package is named on ``PYTHONPATH``, as a cluster job would need it.
    """
    env = checkout_env()
    work = make_workdir(tmp_path_factory.mktemp("small"), small_config(copy.deepcopy(TINY)))
    (work / ".env.json").write_text(json.dumps(env))
    run_snakemake(work, *SMALL_TARGETS)
    return work, env
