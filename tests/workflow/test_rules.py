"""Every rule has a log, a benchmark file, a thread count and the environment, read from
the rule files themselves; only rule all, the default target, runs nothing."""

import re

import pytest

from workflow.utils import REPO

RULE_FILES = sorted((REPO / "workflow" / "rules").glob("*.smk")) + [REPO / "Snakefile"]
#: The directives every job-running rule declares.
REQUIRED = {"log", "benchmark", "threads", "conda"}
#: What a target rule may declare: it names the files to build and runs nothing.
TARGET_KEYS = {"input", "default_target"}


def _rules():
    for path in RULE_FILES:
        for block in re.split(r"^(?=rule \w+:)", path.read_text(), flags=re.MULTILINE):
            m = re.match(r"rule (\w+):", block)
            if m:
                keys = set(re.findall(r"^    (\w+):", block, flags=re.MULTILINE))
                yield path.name, m.group(1), keys, block


RULES = list(_rules())


def test_the_rule_files_were_read():
    names = {name for _, name, _, _ in RULES}
    assert {"all", "difficulty", "mbm", "motion_online_race"} <= names
    assert len(RULES) > 30


@pytest.mark.parametrize(("file", "rule", "keys", "block"), RULES, ids=[r[1] for r in RULES])
def test_every_rule_but_all_runs_with_log_and_benchmark(file, rule, keys, block):
    if rule == "all":
        assert keys <= TARGET_KEYS, f"{file}: rule all declares {keys}"
        return
    assert "output" in keys, f"{file}: rule {rule} has no output"
    assert REQUIRED <= keys, f"{file}: rule {rule} lacks {sorted(REQUIRED - keys)}"
    assert ("script" in keys) != ("shell" in keys), f"{file}: rule {rule}"
    script = re.search(r'^    script:\s*\n\s*"([^"]+)"', block, flags=re.MULTILINE)
    if script:
        assert (REPO / "workflow" / "rules" / script.group(1)).resolve().is_file()
