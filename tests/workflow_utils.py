"""Run the repository's workflow on a config inside a temporary folder."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def make_workdir(tmp: Path, config: dict | Path) -> Path:
    """Copy the workflow (not its results) into ``tmp`` and write ``config.yaml`` there."""
    for name in ("Snakefile", "environment.yml"):
        shutil.copy(REPO / name, tmp / name)
    shutil.copytree(
        REPO / "workflow", tmp / "workflow", ignore=shutil.ignore_patterns("__pycache__")
    )
    if isinstance(config, Path):
        config = yaml.safe_load(config.read_text())
    write_config(tmp, config)
    return tmp


def write_config(workdir: Path, config: dict) -> None:
    (workdir / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))


def package_copy(tmp: Path) -> dict:
    """Copy the package source to ``tmp`` and return an environment that imports it.

    Workflow tests that edit package code edit this copy, never the checkout.
    """
    shutil.copytree(REPO / "src", tmp / "src", ignore=shutil.ignore_patterns("__pycache__"))
    return {**os.environ, "PYTHONPATH": str(tmp / "src")}


def run_snakemake(
    workdir: Path, *args: str, check: bool = True, env: dict | None = None
) -> subprocess.CompletedProcess:
    saved = workdir / ".env.json"  # written by tests that run the jobs on a package copy
    if env is None and saved.exists():
        env = json.loads(saved.read_text())
    proc = subprocess.run(
        [SNAKEMAKE, "--cores", "2", *args],
        cwd=workdir,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


def planned_jobs(workdir: Path, *args: str) -> list[tuple[str, str]]:
    """(rule, wildcards) of every job a dry run would execute."""
    proc = run_snakemake(workdir, "--dry-run", *args)
    out = proc.stdout + proc.stderr
    if "Nothing to be done" in out:
        return []
    jobs, rule = [], None
    for line in out.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):", line)
        if m:
            if rule is not None:
                jobs.append((rule, ""))
            rule = m.group(1)
            continue
        m = re.match(r"^\s+wildcards: (.*)$", line)
        if m and rule is not None:
            jobs.append((rule, m.group(1)))
            rule = None
    if rule is not None:
        jobs.append((rule, ""))
    return sorted(jobs)
