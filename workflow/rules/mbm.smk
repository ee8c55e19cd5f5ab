# Stage: MotionBenchMaker's Franka Panda problems (not from the paper),
# `snakemake --cores 2 mbm`. Each scenario is a motion setting (common.smk: mbm/{scenario},
# the study's first seed) of the panda_mbm domain, built by the motion study's rules
# (motion.smk). Here: each scenario's online comparison, results/mbm/{scenario}/, and the
# study's tables, figure and summary, results/mbm/. Nothing here is part of the default
# target.


wildcard_constraints:
    scenario="[a-z][a-z_]*",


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
        regrets=[
            setting_file(f"mbm/{s}", "data", "table3_regrets.npz")
            for s in MBM_SCENARIOS
        ],
        costs_timing=[
            setting_file(f"mbm/{s}", "data", "costs_timing.json")
            for s in MBM_SCENARIOS
        ],
        methods=expand(f"{MBM_DIR}/online_methods.csv", scenario=MBM_SCENARIOS),
        speedups=expand(f"{MBM_DIR}/online_speedups.csv", scenario=MBM_SCENARIOS),
        planners=expand(f"{MBM_DIR}/planners.json", scenario=MBM_SCENARIOS),
        roles=expand(f"{MBM_DIR}/online_roles.json", scenario=MBM_SCENARIOS),
        code=pkg("mbm.tables", "report.mbm", "report.plots"),
    output:
        csv="results/mbm/table.csv",
        losses="results/mbm/losses.csv",
        pooled="results/mbm/pooled.csv",
        scenarios="results/mbm/scenarios.csv",
        speedups="results/mbm/speedups.csv",
        planners="results/mbm/planners.csv",
        race="results/mbm/race.csv",
        md="results/mbm/summary.md",
        png=report(
            "results/mbm/mbm.png",
            caption="../report/mbm.rst",
            category="MotionBenchMaker",
        ),
        pdf="results/mbm/mbm.pdf",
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
        n_resamples=INTERVALS["n_resamples"],
        interval_seed=INTERVALS["seed"],
        margin=MOTION["online"]["race"]["margin"],
    script:
        "../scripts/mbm_table.py"


# The study's target, `snakemake --cores 2 mbm`: everything it builds, recorded in a
# manifest (path, bytes, SHA-256) of the files it names.
rule mbm:
    input:
        files=mbm_targets(),
        code=pkg("io"),
    output:
        manifest="results/mbm/manifest.tsv",
    log:
        "results/logs/mbm/manifest.log",
    benchmark:
        "results/benchmarks/mbm/manifest.tsv"
    conda:
        ENV_FILE
    threads: 1
    script:
        "../scripts/manifest.py"


rule mbm_online:
    input:
        data=mbm_file("data", "data.npz"),
        baselines=mbm_file("data", "table3_baselines.csv"),
        models=lambda wc: [mbm_file("data", f"{m}/model.npz")(wc) for m in FITTED],
        code=learner_code(
            *FITTED,
            extra=(
                "difficulty.levels",
                "online.comparison",
                "online.study",
                "motion.panda.domain",
                "selection.collision_count",
                *MOTION_CODE,
            ),
        ),
    output:
        runs=f"{MBM_DIR}/online.npz",
        methods=f"{MBM_DIR}/online_methods.csv",
        speedups=f"{MBM_DIR}/online_speedups.csv",
        roles=f"{MBM_DIR}/online_roles.json",
        planners=f"{MBM_DIR}/planners.json",
    log:
        "results/logs/mbm/{scenario}/online.log",
    benchmark:
        "results/benchmarks/mbm/{scenario}/online.tsv"
    priority: 10
    conda:
        ENV_FILE
    # the races run the library and planning from scratch on two cores (a child process plans from scratch)
    threads: 2
    params:
        name=lambda wc: wc.scenario,
        group="scenario",
        # a scenario's baselines table has the full scan (the Panda counts collisions)
        require_fullscan=False,
        domain=mbm_robot,
        seed=DIFF_SEED,
        learners=config["learners"],
        fitted=FITTED,
        fullscan=MOTION["baselines"].get("fullscan", {}),
        online=MBM.get("online", {}),
        race=MOTION["online"]["race"],
        adapt=lambda wc: STAGE["costs"][SETTINGS[f"mbm/{wc.scenario}"]["train"]][
            "adapt"
        ],
        level=INTERVALS["level"],
        n_resamples=INTERVALS["n_resamples"],
        interval_seed=INTERVALS["seed"],
    script:
        "../scripts/setting_online.py"
