# primsel: learning problem-space metrics for motion primitive selection.
# `snakemake --cores 2` regenerates every table and figure; see README.md.


configfile: "config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/synthetic.smk"
include: "workflow/rules/motion.smk"
include: "workflow/rules/learn.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/scaling.smk"
include: "workflow/rules/online.smk"
include: "workflow/rules/summary.smk"
include: "workflow/rules/difficulty.smk"
include: "workflow/rules/mbm.smk"


rule all:
    default_target: True
    input:
        synthetic_targets(),
        motion_targets(),
        sweep_targets(),
        scaling_targets(),
        online_targets(),
        "results/summary.md",
