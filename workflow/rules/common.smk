# Config validation and helpers shared by all stages.

import sys
from functools import cache
from pathlib import Path

import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("9.0")

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from primsel.config_checks import (  # noqa: E402
    ConfigError,
    check_config,
    check_unknown_keys,
    describe_schema_errors,
)
from primsel.report.tables import table_title  # noqa: E402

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


ENV_FILE = "../../environment.yml"
# Snakemake tracks only the script named in `script:`; every rule also takes, as one input,
# the code stamp of the package modules it runs (with everything they import, read from the
# source by primsel.codebase): a file per distinct module set with the hash of each module,
# rewritten at parse time only when one changes, so editing a learner reruns exactly that
# learner's jobs, and the scheduler sizes one file per job instead of every module.
from primsel.codebase import write_code_stamp  # noqa: E402
from primsel.selection.registry import entry as selector_entry  # noqa: E402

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
MOTION = config["motion"]
MOTION_SEEDS = list(MOTION["seeds"])
MOTION_DIR = "results/motion/seed{seed}"
# The planned pool: the main library is its first pools.library primitives, the
# library-size scaling takes other prefixes of it (no problem is planned twice).
SCALING_SIZES = list(MOTION["scaling"]["sizes"])
MOTION_POOL_SIZE = max([MOTION["pools"]["library"], *SCALING_SIZES])
SYN_DATASETS = list(dict.fromkeys(d for names in SYN_TABLES.values() for d in names))


wildcard_constraints:
    dataset="[a-z][a-z0-9_]*",
    learner="|".join(FITTED),
    seed=r"\d+",
    group=r"synthetic/[a-z][a-z0-9_]*",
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


# The arm-only parts need motion.domain planar_arm (primsel.motion.planar_arm.arm_of): the
# adaptation report (the arm kernel's diagnostics) and the collision-count selectors
# Lightning and the full scan, which the baselines table, the library-size scaling and
# the online pipeline then leave out. Everything else runs on every domain.
from primsel.motion.domain import ARM_DOMAINS, DEFAULT_DOMAIN  # noqa: E402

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


def motion_targets():
    arm_only = [
        "results/motion/adaptation_report.md",
        "results/figures/adaptation_histogram.png",
    ]
    return [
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


def motion_cost_files(split, kind):
    suffix = ".npz" if kind == "costs" else "_timing.json"
    return expand(
        f"{MOTION_DIR}/costs/{split}_shard{{shard}}{suffix}",
        shard=range(MOTION["adapt"]["shards"]),
        allow_missing=True,
    )


# Sweeps of either study, by name: one Paramspace per sweep; a cell is one value
# ("param~value") in results/sweeps/{sweep}/{cell}/. Names are unique across both
# (checked with the config).
import pandas as pd  # noqa: E402
from snakemake.utils import Paramspace  # noqa: E402

from primsel.extensions.adaptation_sweep import is_study_setting  # noqa: E402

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
MOTION_SWEEPS = [name for name, s in SWEEPS.items() if s["study"] == "motion"]


def sweep_cell_setup(wildcards):
    """Everything one sweep cell's evaluation computes from: a changed value, eps or
    learner parameter reruns that cell only (a motion cell's costs are its data job's).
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
    """A motion cell's data.npz (computed by its own job); a synthetic cell draws its own."""
    if SWEEPS[wildcards.sweep]["study"] == "motion":
        return [f"results/sweeps/{wildcards.sweep}/{wildcards.cell}/data.npz"]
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


def motion_sweep_data_setup(wildcards):
    """What a motion sweep cell's costs depend on (not eps or the learners: a changed
    learner parameter refits the cell without recomputing its costs)."""
    sweep = SWEEPS[wildcards.sweep]
    return {
        "param": sweep["param"],
        "value": SWEEP_CELLS[wildcards.sweep][wildcards.cell],
        "n_train": sweep["n_train"],
        "n_test": sweep["n_test"],
        "seed": MOTION_SEEDS[0],
        "domain": MOTION_ROBOT,
        "adapt": {
            k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
        },
        "n_trials": MOTION["adapt"]["n_trials"],
        "edges_per_problem": MOTION["edges_per_problem"],
    }


def sweep_cell_is_study(wildcards):
    """Whether a motion sweep cell's settings are the study's own (its costs are then
    assembled from the study's cost shards instead of computed again)."""
    s = motion_sweep_data_setup(wildcards)
    return is_study_setting(
        s["param"], s["value"], s["adapt"], s["n_trials"], s["edges_per_problem"]
    )


def motion_sweep_data_input(wildcards):
    """Inputs of a motion sweep cell's costs: the study's pools and library, and for the
    cell at the study's own settings its cost shards too."""
    src = f"results/motion/seed{MOTION_SEEDS[0]}"
    files = {
        "problems": f"{src}/problems.npz",
        "library": f"{src}/library.npz",
        "code": pkg("extensions.adaptation_sweep", *MOTION_CODE),
    }
    if sweep_cell_is_study(wildcards):
        seed = {"seed": MOTION_SEEDS[0]}
        for split in ("train", "test"):
            for kind, key in (("costs", split), ("timing", f"{split}_timing")):
                files[key] = [f.format(**seed) for f in motion_cost_files(split, kind)]
    return files


def sweep_targets():
    return [
        f"results/sweeps/{name}/{kind}"
        for name in SWEEPS
        for kind in ("table.csv", "plot.png")
    ]


# Library-size scaling (scaling.smk): the first motion seed, one folder per size.
SCALE_SEED = MOTION_SEEDS[0]
SCALE_SRC = f"results/motion/seed{SCALE_SEED}"
SCALE_DIR = "results/sweeps/library_size"
SCALE_CELLS = list(Paramspace(pd.DataFrame({"size": SCALING_SIZES})).instance_patterns)
SCALE_CELL = f"{SCALE_DIR}/size~{{size}}"
MAIN_LIBRARY = MOTION["pools"]["library"]


def scaling_cost_files(split, size, suffix):
    shards = range(MOTION["adapt"]["shards"])
    return [f"{SCALE_DIR}/costs/{split}_size{size}_shard{s}{suffix}" for s in shards]


def scaling_shards(wildcards, suffix):
    """Cost shards of one size: its own training edges (the main study's at the main size),
    the main test columns plus, beyond the main size, the extra test columns."""
    size = int(wildcards.size)
    if size == MAIN_LIBRARY:
        train = motion_cost_files("train", "costs" if suffix == ".npz" else "timing")
    else:
        train = scaling_cost_files("train", size, suffix)
    test = motion_cost_files("test", "costs" if suffix == ".npz" else "timing")
    if size > MAIN_LIBRARY:
        test += scaling_cost_files("test", max(SCALING_SIZES), suffix)
    seed = {"seed": SCALE_SEED}
    return {
        "train": [f.format(**seed) for f in train],
        "test": [f.format(**seed) for f in test],
    }


def scaling_targets():
    return [
        f"{SCALE_DIR}/{name}"
        for name in ("table.csv", "scaling_summary.md", "scaling.png")
    ]


# The difficulty study (difficulty.smk): one folder per level, the first motion seed.
from primsel.extensions.difficulty import (  # noqa: E402
    is_main_study,
    level_motion as motion_of_level,
    plans_the_study_candidates,
)
from primsel.motion.domain import domain_config  # noqa: E402

DIFF = config.get("difficulty") or {"levels": {}}
DIFF_LEVELS = list(DIFF["levels"])
DIFF_SEED = MOTION_SEEDS[0]
DIFF_DIR = "results/difficulty/{level}/seed{seed}"
DIFF_LOG = "results/logs/difficulty/{level}/seed{seed}"
DIFF_BENCH = "results/benchmarks/difficulty/{level}/seed{seed}"


def level_motion(level):
    """The ``motion`` section of a level: the study's, with the level's arm and obstacles."""
    return motion_of_level(MOTION, DIFF["levels"][level])


def level_folder(level, seed):
    """A level's motion-study files: the main study's seed folder for a main-study level."""
    if is_main_study(DIFF["levels"][level]):
        return MOTION_DIR.format(seed=seed)
    return DIFF_DIR.format(level=level, seed=seed)


def level_file(name):
    """The file ``name`` of the level's motion-study files, as an input function."""
    return lambda wc: f"{level_folder(wc.level, wc.seed)}/{name}"


def level_baselines_file(level, seed):
    """A level's Table III baselines (the main study's table for a main-study level)."""
    if is_main_study(DIFF["levels"][level]):
        return "results/tables/table3_baselines.csv"
    return f"{level_folder(level, seed)}/table3_baselines.csv"


def level_pools(level):
    """``difficulty.pools`` with the level's own ``library_candidates``, if it has one."""
    pools = dict(DIFF["pools"])
    if "library_candidates" in DIFF["levels"][level]:
        pools["library_candidates"] = DIFF["levels"][level]["library_candidates"]
    return pools


def level_plans_the_study(level):
    """The level plans the main study's candidates: take its library from the study's shards."""
    return plans_the_study_candidates(
        MOTION,
        level_motion(level),
        MOTION["pools"]["library_candidates"],
        level_pools(level)["library_candidates"],
    )


def level_plan_files(suffix):
    """The planning shards of a level's library: the main study's when it plans the same."""

    def files(wildcards):
        folder = MOTION_DIR if level_plans_the_study(wildcards.level) else DIFF_DIR
        return [
            f"{folder}/plan/shard{s}{suffix}".format(**wildcards)
            for s in range(MOTION["planning"]["shards"])
        ]

    return files


def level_domain(wildcards):
    return domain_config(level_motion(wildcards.level))


def level_robot(wildcards):
    return domain_config(level_motion(wildcards.level), problems=False)


def level_cost_files(split, suffix):
    return [
        f"{DIFF_DIR}/costs/{split}_shard{s}{suffix}"
        for s in range(MOTION["adapt"]["shards"])
    ]


def level_fitted_files(name):
    return expand(f"{DIFF_DIR}/{{learner}}/{name}", learner=FITTED, allow_missing=True)


def difficulty_targets():
    return [
        "results/difficulty/table.csv",
        "results/difficulty/summary.md",
        "results/difficulty/difficulty.png",
    ]
