# primsel: learning problem-space metrics for motion primitive selection.
# `snakemake --cores 2` regenerates every table and figure; see README.md.


configfile: "config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/synthetic.smk"
include: "workflow/rules/motion.smk"
include: "workflow/rules/learn.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"


rule all:
    default_target: True
    input:
        synthetic_targets(),
        motion_targets(),
