"""The tiny study, built once per test session for the workflow tests that read its outputs."""

import copy
import json

import pytest
import yaml

from workflow.utils import REPO, make_workdir, package_copy, run_snakemake, small_config

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())


@pytest.fixture(scope="session")
def built(tmp_path_factory):
    """A work folder holding the tiny study, fully built (``snakemake --cores 2``).

    Tests may change its config or package copy, and restore them before they return.
    """
    work = make_workdir(tmp_path_factory.mktemp("tiny"), copy.deepcopy(TINY))
    # The jobs import a private copy of the package, so a test can edit its code; the
    # environment is remembered in the work folder for every later call.
    env = package_copy(tmp_path_factory.mktemp("pkg"))
    (work / ".env.json").write_text(json.dumps(env))
    run_snakemake(work)
    return work


@pytest.fixture(scope="session")
def small_reference(tmp_path_factory):
    """The small study (``small_config``), built once by a plain local run: the reference
    the cluster and the kill/resume tests compare against, and the start of the difficulty
    study's build (which copies it; tests never change it).

    Returns the work folder and the environment its jobs ran in (a private package copy,
    which the tests give their own runs, so all compared runs import the same code).
    """
    env = package_copy(tmp_path_factory.mktemp("small_pkg"))
    work = make_workdir(tmp_path_factory.mktemp("small"), small_config(copy.deepcopy(TINY)))
    (work / ".env.json").write_text(json.dumps(env))
    run_snakemake(work)
    return work, env
