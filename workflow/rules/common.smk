# Config validation and helpers shared by all stages.

import sys
import threading
from functools import cache
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import Paramspace, min_version, validate

min_version("9.0")

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from primsel.codebase import write_code_stamp  # noqa: E402
from primsel.config_checks import (  # noqa: E402
    ConfigError,
    check_config,
    check_unknown_keys,
    describe_schema_errors,
)
from primsel.motion.domain import (  # noqa: E402
    ARM_DOMAINS,
    COUNT_DOMAINS,
    DEFAULT_DOMAIN,
    domain_config,
)
from primsel.report.tables import table_title  # noqa: E402
from primsel.selection.registry import entry as selector_entry  # noqa: E402
from primsel.study_settings import resolve  # noqa: E402

SCHEMA = Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.yaml"
SCHEMA_SPEC = yaml.safe_load(SCHEMA.read_text())
try:
    # Unknown keys first, at every level: a misspelt required key would otherwise be
    # reported only as missing.
    check_unknown_keys(config, SCHEMA_SPEC)
except ConfigError as err:
    raise ValueError(
        "\n".join(f"invalid config: {line}" for line in str(err).splitlines())
    ) from None
try:
    validate(config, schema=str(SCHEMA))  # also fills schema defaults
except WorkflowError:
    # Snakemake's own message dumps the whole schema; name just the keys at fault.
    raise ValueError(describe_schema_errors(config, SCHEMA_SPEC)) from None
try:
    check_config(config)
except ConfigError as err:
    raise ValueError(f"invalid config: {err}") from None


def stop_rescheduling_timers():
    """Cancel the scheduler's pending re-evaluation timers (profiles/default sets their
    timespan): the run is over, and Python would otherwise wait for them before exiting.
    """
    for thread in threading.enumerate():
        if isinstance(thread, threading.Timer):
            thread.cancel()


onsuccess:
    stop_rescheduling_timers()


onerror:
    stop_rescheduling_timers()


ENV_FILE = "../../environment.yml"
# Snakemake tracks only the script named in `script:`; every rule also takes, as one input,
# the code stamp of the package modules it runs (with everything they import, read from the
# source by primsel.codebase): a file per distinct module set with the hash of each module,
# rewritten at parse time only when one changes, so editing a learner reruns exactly that
# learner's jobs, and the scheduler sizes one file per job instead of every module.

CODE_STAMPS = "results/code"


@cache
def pkg(*modules):
    """The code stamp (``results/code/<key>.txt``) of package modules (dotted, below
    ``primsel``: ``"motion.study"``), with every package module they import, plus the
    shared job helpers."""
    names = sorted({f"primsel.{m}" for m in ("io", "runtime", *modules)})
    return write_code_stamp(CODE_STAMPS, *names)


def learner_code(*learners, extra=()):
    """The code stamp of the fit of the given selectors (and of ``extra`` modules)."""
    mods = [selector_entry(name).module.removeprefix("primsel.") for name in learners]
    return pkg("selection.nearfar", "selection.evaluation", *mods, *extra)


# The motion study's pipeline: problems, planning, adaptation (and what they import).
MOTION_CODE = ["motion.study", "motion.costs"]

# Every selector fitted by the learner rules, in table order: the paper's learners, then
# the cost predictors (not from the paper; tables mark them).
FITTED = [*config["learners"], *config["predictors"]]
# Every interval in the tables: coverage, resamples and seed (params of the table rules).
INTERVALS = dict(config["intervals"])
SYN = config["synthetic"]
SYN_SEEDS = list(SYN["seeds"])
SYN_TABLES = SYN["tables"]
SYN_DATASETS = list(dict.fromkeys(d for names in SYN_TABLES.values() for d in names))
MOTION = config["motion"]
MOTION_SEEDS = list(MOTION["seeds"])


wildcard_constraints:
    dataset="[a-z][a-z0-9_]*",
    learner="|".join(FITTED),
    seed=r"\d+",
    group=r"synthetic/[a-z][a-z0-9_]*",
    # a motion stage's key (primsel.study_settings.stage_key)
    key="[0-9a-f]{12}",
    # sweeps by name (results/sweeps/library_size/ is the motion library-size scaling)
    sweep="|".join(
        [*(config.get("sweeps") or {}), *(config.get("motion_sweeps") or {})]
    )
    or "(?!)",


def group_seeds(group):
    """Replicate seeds of a result group (``synthetic/<dataset>``)."""
    if group.startswith("synthetic/"):
        return SYN_SEEDS
    raise ValueError(f"unknown result group {group!r}")


def synthetic_targets():
    tables = [
        f"results/tables/{name}.{ext}" for name in SYN_TABLES for ext in ("csv", "md")
    ] + [f"results/tables/{name}_vs_paper.md" for name in SYN_TABLES]
    figures = [
        "results/figures/synthetic_losses.png",
        "results/figures/synthetic_losses.pdf",
        "results/figures/figure1.png",
        "results/figures/figure1.pdf",
    ]
    return tables + figures


# Sweeps of either study, by name: one Paramspace per sweep; a cell is one value
# ("param~value") in results/sweeps/{sweep}/{cell}/. Names are unique across both
# (checked with the config).
SWEEPS = {
    **{n: {**s, "study": "synthetic"} for n, s in (config.get("sweeps") or {}).items()},
    **{
        n: {**s, "study": "motion"}
        for n, s in (config.get("motion_sweeps") or {}).items()
    },
}
SWEEP_CELLS = {
    name: dict(
        zip(
            Paramspace(pd.DataFrame({s["param"]: s["values"]})).instance_patterns,
            s["values"],
        )
    )
    for name, s in SWEEPS.items()
}
SCALING_SIZES = list(MOTION["scaling"]["sizes"])

# Every motion setting (the main study's seeds, the motion sweeps' cells, the library
# sizes, the difficulty levels), resolved into stages named by content keys
# (primsel.study_settings): a stage's files are results/motion/{stage}/{key}/, so
# settings that resolve to the same stage share its files and jobs.
MOTION_RESOLVED = resolve(
    config, {n: SWEEP_CELLS[n] for n, s in SWEEPS.items() if s["study"] == "motion"}
)
SETTINGS = MOTION_RESOLVED["settings"]
STAGE = MOTION_RESOLVED["stages"]
MAIN_SETTINGS = [f"motion/seed{s}" for s in MOTION_SEEDS]
FIRST = MAIN_SETTINGS[0]  # the main study's first seed, which the single-seed parts use


def stage_dir(stage, key):
    return f"results/motion/{stage}/{key}"


def setting_file(setting, stage, name):
    """File ``name`` of a setting's stage (``stage``: problems, plan, library, data)."""
    return f"{stage_dir(stage, SETTINGS[setting][stage])}/{name}"


def main_files(stage, name):
    """File ``name`` of the stage of every main-study seed, in seed order."""
    return [setting_file(s, stage, name) for s in MAIN_SETTINGS]


def data_file(name):
    """A setting's data-stage file ``name``, as an input function of a data rule."""
    return lambda wc: f"{stage_dir('data', wc.key)}/{name}"


def fitted_files(name):
    """Every fitted selector's file ``name`` of a data stage, as an input function."""
    return lambda wc: [f"{stage_dir('data', wc.key)}/{m}/{name}" for m in FITTED]


def stage_param(stage, name):
    """Parameter ``name`` of a stage's resolved setting, as a param function."""
    return lambda wc: STAGE[stage][wc.key][name]


def upstream_file(stage, upstream, name):
    """File ``name`` of the ``upstream`` stage a stage reads, as an input function."""
    return lambda wc: f"{stage_dir(upstream, STAGE[stage][wc.key][upstream])}/{name}"


def shard_files(stage, key, suffix):
    """The shard files of a plan or cost stage."""
    n = STAGE[stage][key]["n_shards"]
    return [f"{stage_dir(stage, key)}/shard{i}{suffix}" for i in range(n)]


def data_cost_files(split, suffix):
    """The cost shards of a data stage's split (test: every column block)."""

    def files(wildcards):
        spec = STAGE["data"][wildcards.key]
        keys = [spec["train"]] if split == "train" else spec["test"]
        return [f for key in keys for f in shard_files("costs", key, suffix)]

    return files


# The arm-only parts need motion.domain planar_arm (primsel.motion.planar_arm.arm_of): the
# adaptation report (the arm kernel's diagnostics) and the collision-count selectors
# Lightning and the full scan, which the baselines table, the library-size scaling and
# the online pipeline then leave out. Everything else runs on every domain.
COLLISION_COUNT = ("lightning", "fullscan")
MOTION_HAS_ARM = MOTION.get("domain", DEFAULT_DOMAIN) in ARM_DOMAINS
if not MOTION_HAS_ARM:
    print(
        f"motion.domain {MOTION['domain']}: the parts that need motion.domain planar_arm "
        "are left out: the adaptation report (results/motion/adaptation_report.md) and "
        "the collision-count selectors lightning and fullscan in the baselines table, "
        "the library-size scaling and the online pipeline",
        file=sys.stderr,
    )
# The robot of the single-seed parts (motion.domain, primsel.motion.domain), without and
# with the problem settings.
MOTION_ROBOT = domain_config(MOTION, problems=False)
MOTION_DOMAIN = domain_config(MOTION)


def motion_targets():
    arm_only = [
        "results/motion/adaptation_report.md",
        "results/figures/adaptation_histogram.png",
    ]
    return [
        "results/motion/settings.md",
        "results/tables/table3_motion.csv",
        "results/tables/table3_motion.md",
        "results/tables/table3_motion_vs_paper.md",
        "results/tables/speedup.csv",
        "results/tables/table3_baselines.md",
        "results/tables/topk.md",
        "results/tables/speedup.md",
        "results/figures/speedup.png",
        "results/figures/figure2.png",
        "results/figures/figure2.pdf",
    ] + (arm_only if MOTION_HAS_ARM else [])


MOTION_SWEEPS = [name for name, s in SWEEPS.items() if s["study"] == "motion"]


def sweep_cell_setup(wildcards):
    """Everything one sweep cell's evaluation computes from: a changed value, eps or
    learner parameter reruns that cell only (a motion cell's costs are its data stage's).
    """
    sweep = SWEEPS[wildcards.sweep]
    setup = {
        "study": sweep["study"],
        "param": sweep["param"],
        "value": SWEEP_CELLS[wildcards.sweep][wildcards.cell],
        "eps": config["near_far"]["eps"],
        "learner_params": {
            name: config["learner_params"].get(name, {}) for name in sweep["learners"]
        },
    }
    if sweep["study"] == "motion":  # one replicate: intervals over its test problems
        return {**setup, "seed": MOTION_SEEDS[0], "intervals": INTERVALS}
    dataset = {
        **SYN["datasets"][sweep["dataset"]],
        "n_primitives": SYN["n_primitives"],
        "dim": SYN["dim"],
    }
    return {**setup, "spec": dataset, "seeds": SYN_SEEDS}


def sweep_cell_data(wildcards):
    """A motion cell's data.npz (its data stage); a synthetic cell draws its own."""
    if SWEEPS[wildcards.sweep]["study"] == "motion":
        cell = f"sweeps/{wildcards.sweep}/{wildcards.cell}"
        return [setting_file(cell, "data", "data.npz")]
    return []


def sweep_cell_code(wildcards):
    sweep = SWEEPS[wildcards.sweep]
    extra = (
        ["sweeps"] if sweep["study"] == "motion" else ["sweeps", "synthetic.datasets"]
    )
    return learner_code(*sweep["learners"], extra=extra)


def sweep_subject(wildcards):
    """What a sweep varies its parameter on, for the table title."""
    sweep = SWEEPS[wildcards.sweep]
    if sweep["study"] == "synthetic":
        return sweep["dataset"]
    return f"the motion study (first {sweep['n_test']} test problems)"


def sweep_targets():
    return [
        f"results/sweeps/{name}/{kind}"
        for name in SWEEPS
        for kind in ("table.csv", "plot.png")
    ]


# Library-size scaling (scaling.smk): the first motion seed, one setting per size.
SCALE_DIR = "results/sweeps/library_size"
SCALE_SETTINGS = [f"sweeps/library_size/size~{s}" for s in SCALING_SIZES]


def scaling_targets():
    return [
        f"{SCALE_DIR}/{name}"
        for name in ("table.csv", "scaling_summary.md", "scaling.png")
    ]


# The difficulty study (difficulty.smk): one setting per level, the first motion seed.
DIFF = config.get("difficulty") or {"levels": {}}
DIFF_LEVELS = list(DIFF["levels"])
DIFF_SEED = MOTION_SEEDS[0]
DIFF_DIR = "results/difficulty/{level}/seed{seed}"
DIFF_LOG = "results/logs/difficulty/{level}/seed{seed}"
DIFF_BENCH = "results/benchmarks/difficulty/{level}/seed{seed}"


def level_file(stage, name):
    """A level's stage file ``name``, as an input function."""
    return lambda wc: setting_file(f"difficulty/{wc.level}", stage, name)


def level_robot(wildcards):
    return STAGE["data"][SETTINGS[f"difficulty/{wildcards.level}"]["data"]]["domain"]


def difficulty_targets():
    return [
        "results/motion/settings.md",
        "results/difficulty/table.csv",
        "results/difficulty/summary.md",
        "results/difficulty/difficulty.png",
    ]


# The MotionBenchMaker study (mbm.smk): one setting per scenario, the first motion seed.
MBM = config.get("mbm") or {"scenarios": []}
MBM_SCENARIOS = list(MBM["scenarios"])
MBM_DIR = "results/mbm/{scenario}"


def mbm_file(stage, name):
    """A scenario's stage file ``name``, as an input function."""
    return lambda wc: setting_file(f"mbm/{wc.scenario}", stage, name)


def mbm_robot(wildcards):
    return STAGE["data"][SETTINGS[f"mbm/{wildcards.scenario}"]["data"]]["domain"]


def mbm_targets():
    return [
        "results/motion/settings.md",
        "results/mbm/table.csv",
        "results/mbm/summary.md",
        "results/mbm/mbm.png",
    ]
