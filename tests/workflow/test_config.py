"""A bad config stops the workflow before any job runs.

The cases, one per check, are unit tests of the checker (tests/test_config_checks.py); this
one run proves the workflow calls it, on the config merged with a --configfile override,
before it writes anything. The override fails the last of the checks (check_config, after
the unknown keys and the schema), so every check ran first.
"""

import pytest
import yaml

from workflow.utils import REPO, make_workdir, run_snakemake

pytestmark = pytest.mark.workflow

TINY = REPO / "tests" / "data" / "tiny_config.yaml"


def test_a_bad_override_fails_the_run_before_any_job_naming_the_key(tmp_path):
    work = make_workdir(tmp_path, TINY)
    (work / "override.yaml").write_text(yaml.safe_dump({"motion": {"pools": {"library": 50}}}))
    proc = run_snakemake(work, "--configfile", "override.yaml", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "invalid config: motion.pools.library_candidates (18) must be >= " in out
    assert "motion.pools.library (50)" in out
    assert "Nothing to be done" not in out
    assert not (work / "results").exists()
