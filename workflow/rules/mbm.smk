# Stage: MotionBenchMaker's Franka Panda problems (not from the paper),
# `snakemake --cores 2 mbm`. Each scenario is a motion setting (common.smk: mbm/{scenario},
# the study's first seed) of the panda_mbm domain, built by the motion study's rules
# (motion.smk). Here: the study's tables and summary, results/mbm/. Nothing here is part
# of the default target.


rule mbm_table:
    input:
        baselines=[
            setting_file(f"mbm/{s}", "data", "table3_baselines.csv")
            for s in MBM_SCENARIOS
        ],
        planning=[
            setting_file(f"mbm/{s}", "library", "planning_summary.json")
            for s in MBM_SCENARIOS
        ],
        costs=[
            setting_file(f"mbm/{s}", "data", "costs_summary.json")
            for s in MBM_SCENARIOS
        ],
        code=pkg("mbm.tables", "report.mbm"),
    output:
        csv="results/mbm/table.csv",
        scenarios="results/mbm/scenarios.csv",
        md="results/mbm/summary.md",
    log:
        "results/logs/mbm/table.log",
    benchmark:
        "results/benchmarks/mbm/table.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        scenarios=MBM_SCENARIOS,
        level=INTERVALS["level"],
    script:
        "../scripts/mbm_table.py"


rule mbm:
    input:
        mbm_targets(),
