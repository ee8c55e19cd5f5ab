# Config validation and helpers shared by all stages.

import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("9.0")

sys.path.insert(0, str(Path(workflow.basedir) / "src"))

from primsel.config_checks import (  # noqa: E402
    ConfigError,
    check_config,
    describe_schema_errors,
)
from primsel.tables import table_title  # noqa: E402

SCHEMA = Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.yaml"
try:
    validate(config, schema=str(SCHEMA))  # also fills schema defaults
except WorkflowError:
    import yaml

    # Snakemake's own message dumps the whole schema; name just the keys at fault.
    raise ValueError(
        describe_schema_errors(config, yaml.safe_load(SCHEMA.read_text()))
    ) from None
try:
    check_config(config)
except ConfigError as err:
    raise ValueError(f"invalid config: {err}") from None


ENV_FILE = "../../environment.yml"
# Snakemake tracks only the script named in `script:`; every rule also takes the package
# modules it runs as inputs, so editing a learner reruns exactly that learner's jobs.
import primsel  # noqa: E402

PKG = Path(primsel.__file__).parent
LEARNER_MODULES = {
    "random": ["simple"],
    "euclidean": ["simple"],
    "covariance_local": ["covariance"],
    "kissme_global": ["covariance"],
    "kissme_local": ["covariance"],
    "lmnn_global": ["lmnn", "optim"],
    "lmnn_local": ["lmnn", "optim"],
    "direct_global": ["direct", "optim"],
}


def pkg(*modules):
    """Paths of package modules (``"io"``, ``"motion/study"``) plus the shared job helpers."""
    names = dict.fromkeys(["io", "runtime", *modules])
    return [str(PKG / f"{m}.py") for m in names]


def learner_code(*learners, extra=()):
    """Package modules of the given learners (and of ``extra`` modules), no duplicates."""
    mods = ["learners/base", "nearfar", "evaluation"]
    for name in learners:
        mods += [f"learners/{m}" for m in LEARNER_MODULES[name]]
    return pkg(*mods, *extra)


MOTION_CODE = [
    "motion/arm",
    "motion/problems",
    "motion/study",
    "motion/planning",
    "motion/adaptation",
    "motion/rng",
    "seeding",
]

LEARNERS = list(config["learners"])
SYN = config["synthetic"]
SYN_SEEDS = list(SYN["seeds"])
SYN_TABLES = SYN["tables"]
MOTION = config["motion"]
MOTION_SEEDS = list(MOTION["seeds"])
MOTION_DIR = "results/motion/seed{seed}"
SYN_DATASETS = list(dict.fromkeys(d for names in SYN_TABLES.values() for d in names))


wildcard_constraints:
    dataset="[a-z][a-z0-9_]*",
    learner="|".join(LEARNERS),
    seed=r"\d+",
    group=r"synthetic/[a-z][a-z0-9_]*",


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


def motion_targets():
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
        "results/motion/adaptation_report.md",
        "results/figures/adaptation_histogram.png",
    ]


def motion_cost_files(split, kind):
    suffix = ".npz" if kind == "costs" else "_timing.json"
    return expand(
        f"{MOTION_DIR}/costs/{split}_shard{{shard}}{suffix}",
        shard=range(MOTION["adapt"]["shards"]),
        allow_missing=True,
    )


# Ablation sweeps: one Paramspace per sweep; a cell is one value ("param~value").
import pandas as pd  # noqa: E402
from snakemake.utils import Paramspace  # noqa: E402

SWEEPS = config.get("sweeps") or {}
SWEEP_SPACES = {
    name: Paramspace(pd.DataFrame({s["param"]: s["values"]}))
    for name, s in SWEEPS.items()
}
SWEEP_CELLS = {
    name: dict(zip(space.instance_patterns, SWEEPS[name]["values"]))
    for name, space in SWEEP_SPACES.items()
}


def sweep_cell_setup(wildcards):
    """Everything one sweep cell computes from: a changed value reruns that cell only."""
    sweep = SWEEPS[wildcards.sweep]
    dataset = {
        **SYN["datasets"][sweep["dataset"]],
        "n_primitives": SYN["n_primitives"],
        "dim": SYN["dim"],
    }
    return {
        "param": sweep["param"],
        "value": SWEEP_CELLS[wildcards.sweep][wildcards.cell],
        "spec": dataset,
        "eps": config["near_far"]["eps"],
        "seeds": SYN_SEEDS,
        "learner_params": {
            name: config["learner_params"].get(name, {}) for name in sweep["learners"]
        },
    }


def sweep_targets():
    return [
        f"results/sweeps/{name}/{kind}"
        for name in SWEEPS
        for kind in ("table.csv", "plot.png")
    ]
