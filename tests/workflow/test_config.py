"""A misspelt key in a --configfile override stops the workflow before any job runs."""

import pytest
import yaml

from workflow.utils import REPO, make_workdir, run_snakemake

pytestmark = pytest.mark.workflow

TINY = REPO / "tests" / "data" / "tiny_config.yaml"


@pytest.mark.parametrize(
    "override, message",
    [
        ({"synthetc": {"seeds": [1]}}, "synthetc: unknown key; did you mean: synthetic?"),
        (
            {"motion": {"pools": {"libary": 3}}},
            "motion.pools.libary: unknown key; did you mean: library?",
        ),
        (
            {"synthetic": {"datasets": {"basic": {"noise_dim": 2}}}},
            "synthetic.datasets.basic.noise_dim: unknown key; did you mean: noise_dims?",
        ),
        (
            {"sweeps": {"eps": {"learner": ["random"]}}},
            "sweeps.eps.learner: unknown key; did you mean: learners?",
        ),
        (
            {"motion": {"baselines": {"lightning": {"n_candidate": 4}}}},
            "motion.baselines.lightning.n_candidate: unknown parameter; "
            "did you mean: n_candidates?",
        ),
    ],
    ids=["top-level", "section", "dataset-entry", "sweep-entry", "baseline-parameter"],
)
def test_a_misspelt_key_fails_the_dry_run_before_any_job(tmp_path, override, message):
    work = make_workdir(tmp_path, TINY)
    (work / "override.yaml").write_text(yaml.safe_dump(override))
    proc = run_snakemake(work, "--dry-run", "--configfile", "override.yaml", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert f"invalid config: {message}" in out
    assert "Nothing to be done" not in out
    assert not (work / "results").exists()
