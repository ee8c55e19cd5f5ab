"""Run the repository's workflow on a config inside a temporary folder."""

from __future__ import annotations

import copy
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
# A guard against a hung run, not a speed limit: a tiny build on a loaded 2-core machine
# takes far longer than on an idle one, and tests must not fail because a machine is slow.
RUN_TIMEOUT_S = 2 * 3600
# The local profile's scheduler settings (they keep the engine's own CPU low); the rest of
# the profile is left out, since tests choose options such as --rerun-incomplete themselves.
_PROFILE = yaml.safe_load((REPO / "profiles" / "default" / "config.yaml").read_text())
ENGINE_ARGS = [f"--{key}={_PROFILE[key]}" for key in ("max-jobs-per-timespan", "scheduler")]


def motion_settings(work: Path) -> dict:
    """The motion settings of a work folder's config (``primsel.study_settings.resolve``)."""
    from primsel.study_settings import resolve

    return resolve(yaml.safe_load((work / "config.yaml").read_text()))["settings"]


def motion_dir(work: Path, setting: str = "motion/seed0", stage: str = "data") -> Path:
    """The folder of a motion setting's stage (problems, plan, library, data) in ``work``."""
    return work / "results" / "motion" / stage / motion_settings(work)[setting][stage]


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


def checkout_env() -> dict:
    """The environment of a run whose jobs import the checkout's package, named on
    ``PYTHONPATH`` (as a cluster job needs it).

    The session's builds all import the checkout's package: numba keeps its compiled code
    beside the source files, so one package for all of them compiles every kernel once.
    """
    return {**os.environ, "PYTHONPATH": str(REPO / "src")}


def package_copy(tmp: Path) -> dict:
    """Copy the package source to ``tmp`` and return an environment that imports it.

    Workflow tests that edit package code edit this copy, never the checkout. Its numba
    cache starts empty: a run that executes compiled code on a copy compiles it again.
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
        [SNAKEMAKE, "--cores", "2", *ENGINE_ARGS, *args],
        cwd=workdir,
        env=env,
        capture_output=True,
        text=True,
        timeout=RUN_TIMEOUT_S,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


def planned_jobs(workdir: Path, *args: str, env: dict | None = None) -> list[tuple[str, str]]:
    """(rule, wildcards) of every job a dry run would execute (in ``env``, if given)."""
    proc = run_snakemake(workdir, "--dry-run", *args, env=env)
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


# Files whose content is a measurement of time (or shows one); all others must be identical.
TIMING_FILES = (
    "_timing.json",
    "_fit_seconds.csv",
    "speedup_measured.csv",
    "speedup.md",
    "speedup.png",
    "speedup.pdf",
    "table3_baselines.md",  # shows measured selection times
    # the tables' Markdown shows the measured fit and selection times (the CSVs do not)
    "table1_synthetic.md",
    "table2_ablation.md",
    "table3_motion.md",
    "topk_timing.csv",
    "topk.md",  # shows expected online times
    "topk.png",
    "topk.pdf",
    "selection_time.csv",  # library-size scaling: measured selection times
    "scaling_summary.md",
    "scaling.png",
    "scaling.pdf",
    "adaptation_report.md",  # quotes the calibration timings
    "_online.npz",  # the measured online pipeline: wall times throughout
    "online.csv",
    "online_summary.csv",
    "race.npz",  # the races: which side wins is a wall-time measurement
    "online_race.csv",
    "online.md",
    "online.png",
    "online.pdf",
    "summary.md",  # quotes the measured times of the tables above
)


def result_files(workdir: Path) -> list[Path]:
    """Files under ``workdir/results`` (relative to ``workdir``), without logs and benchmarks.

    Hidden files are left out: they are atomic-write temporaries (``.<name>.*``, see
    ``primsel.io``), which only a killed job leaves behind.
    """
    return sorted(
        p.relative_to(workdir)
        for p in (workdir / "results").rglob("*")
        if p.is_file()
        and not {"logs", "benchmarks"} & set(p.relative_to(workdir).parts)
        and not p.name.startswith(".")
    )


def _without_timings(text: bytes) -> dict:
    """An eval.json without its wall times (``fit_seconds``, ``select_seconds``,
    ``selection_timing``, ``fit_report.*_seconds``)."""
    j = json.loads(text)
    j.pop("fit_seconds", None)
    j.pop("select_seconds", None)
    j.pop("selection_timing", None)
    if isinstance(j.get("fit_report"), dict):
        j["fit_report"] = {k: v for k, v in j["fit_report"].items() if not k.endswith("_seconds")}
    return j


def compare_outputs(a: Path, b: Path, only: list | None = None) -> int:
    """Assert two work folders hold the same results; return how many files were compared.

    Both must have the same result files (``result_files``); every one that is not a timing
    (``TIMING_FILES``) must be byte-identical, and ``eval.json`` identical but for its
    timings. With ``only`` (paths relative to the folders), just those files are compared.
    """
    if only is None:
        files_a, files_b = result_files(a), result_files(b)
        only_a, only_b = sorted(set(files_a) - set(files_b)), sorted(set(files_b) - set(files_a))
        assert not only_a and not only_b, f"only in {a}: {only_a}; only in {b}: {only_b}"
    else:
        files_a = [Path(f) for f in only]
    compared = 0
    for rel in files_a:
        if rel.name.endswith(TIMING_FILES):
            continue
        da, db = (a / rel).read_bytes(), (b / rel).read_bytes()
        if rel.name == "eval.json":
            assert _without_timings(da) == _without_timings(db), rel
        else:
            assert da == db, rel
        compared += 1
    return compared


#: What the small study's runs build (``small_config``): the motion study's problems,
#: planning, costs, learners and baselines, and the adaptation report's two-thread job: the
#: stages whose outputs could depend on the order of jobs or threads. (The synthetic
#: learners run the same fit as the motion learners here, on other data.)
SMALL_TARGETS = (
    "results/tables/table3_motion.csv",
    "results/tables/table3_baselines.md",
    "results/motion/adaptation_report.md",
)


def small_config(tiny: dict) -> dict:
    """A smaller study than ``tiny`` that still runs every rule (for the slow executor tests).

    Two learners, the constant predictor, two synthetic datasets, one
    adaptation-cost shard per split; the sweeps are kept on the remaining datasets and
    learners.
    """
    cfg = copy.deepcopy(tiny)
    learners = [lr for lr in ("euclidean", "kissme_local") if lr in cfg["learners"]]
    cfg["learners"] = learners
    # the constant choice only (the intervals' second reference)
    cfg["predictors"] = [p for p in ("constant",) if p in cfg.get("predictors", [])]
    kept = [*learners, *cfg["predictors"]]
    cfg["learner_params"] = {k: v for k, v in cfg["learner_params"].items() if k in kept}
    syn = cfg["synthetic"]
    keep = [d for d in ("basic", "noisy") if d in syn["datasets"]]
    syn["datasets"] = {d: syn["datasets"][d] for d in keep}
    syn["tables"] = {
        name: [d for d in names if d in keep] or keep[-1:] for name, names in syn["tables"].items()
    }
    sweeps = {}
    for name, sweep in (cfg.get("sweeps") or {}).items():
        if sweep["dataset"] in keep:
            sweep["learners"] = [lr for lr in sweep["learners"] if lr in learners] or learners
            sweeps[name] = sweep
    if "sweeps" in cfg:
        cfg["sweeps"] = sweeps
    cfg["motion"]["adapt"]["shards"] = 1
    return cfg
