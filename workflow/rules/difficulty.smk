# Stage: the difficulty study (not from the paper), `snakemake --cores 2 difficulty`.
# Each level is a motion setting (common.smk; the study's first seed) on the level's arm
# and obstacles, with the level's pool sizes and trials per pair, built by the motion
# study's rules (motion.smk), so a level shares every stage it resolves to the same
# parameters as the main study (its planning when it plans the main study's candidates on
# the same arm; everything when main_study: true). Here: the level's online comparison,
# results/difficulty/{level}/seed{seed}/, and one combined table.
# Nothing here is part of the default target.


wildcard_constraints:
    level="[a-z][a-z0-9_]*",


rule difficulty_table:
    input:
        baselines=[
            setting_file(f"difficulty/{lv}", "data", "table3_baselines.csv")
            for lv in DIFF_LEVELS
        ],
        planners=expand(f"{DIFF_DIR}/planners.json", level=DIFF_LEVELS, seed=DIFF_SEED),
        costs=[
            setting_file(f"difficulty/{lv}", "data", "costs_timing.json")
            for lv in DIFF_LEVELS
        ],
        methods=expand(
            f"{DIFF_DIR}/online_methods.csv", level=DIFF_LEVELS, seed=DIFF_SEED
        ),
        speedups=expand(
            f"{DIFF_DIR}/online_speedups.csv", level=DIFF_LEVELS, seed=DIFF_SEED
        ),
        roles=expand(f"{DIFF_DIR}/online_roles.json", level=DIFF_LEVELS, seed=DIFF_SEED),
        code=pkg(
            "difficulty.levels",
            "online.comparison",
            "report.difficulty",
            "report.plots",
        ),
    output:
        csv="results/difficulty/table.csv",
        losses="results/difficulty/losses.csv",
        planners="results/difficulty/planners.csv",
        speedups="results/difficulty/speedups.csv",
        crossovers="results/difficulty/crossovers.csv",
        race="results/difficulty/race.csv",
        md="results/difficulty/summary.md",
        png=report(
            "results/difficulty/difficulty.png",
            caption="../report/difficulty.rst",
            category="Difficulty study",
        ),
        pdf="results/difficulty/difficulty.pdf",
    log:
        "results/logs/difficulty/table.log",
    benchmark:
        "results/benchmarks/difficulty/table.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        levels=DIFF["levels"],
        # the levels that resolve to the main study's first seed
        main_levels=[
            lv
            for lv in DIFF_LEVELS
            if SETTINGS[f"difficulty/{lv}"]["data"] == SETTINGS[FIRST]["data"]
        ],
        level=INTERVALS["level"],
        margin=MOTION["online"]["race"]["margin"],
    script:
        "../scripts/difficulty_table.py"


# The study's target, `snakemake --cores 2 difficulty`: everything it builds, recorded in a
# manifest (path, bytes, SHA-256) of the files it names.
rule difficulty:
    input:
        files=difficulty_targets(),
        code=pkg("io"),
    output:
        manifest="results/difficulty/manifest.tsv",
    log:
        "results/logs/difficulty/manifest.log",
    benchmark:
        "results/benchmarks/difficulty/manifest.tsv"
    conda:
        ENV_FILE
    threads: 1
    script:
        "../scripts/manifest.py"


rule difficulty_online:
    input:
        data=level_file("data", "data.npz"),
        baselines=level_file("data", "table3_baselines.csv"),
        models=lambda wc: [level_file("data", f"{m}/model.npz")(wc) for m in FITTED],
        code=learner_code(
            *FITTED,
            extra=(
                "difficulty.levels",
                "online.comparison",
                "online.study",
                "selection.collision_count",
                *MOTION_CODE,
            ),
        ),
    output:
        runs=f"{DIFF_DIR}/online.npz",
        methods=f"{DIFF_DIR}/online_methods.csv",
        speedups=f"{DIFF_DIR}/online_speedups.csv",
        roles=f"{DIFF_DIR}/online_roles.json",
        planners=f"{DIFF_DIR}/planners.json",
    log:
        f"{DIFF_LOG}/online.log",
    benchmark:
        f"{DIFF_BENCH}/online.tsv"
    priority: 10
    conda:
        ENV_FILE
    # the races run the library and planning from scratch on two cores (a child process plans from scratch)
    threads: 2
    params:
        name=lambda wc: wc.level,
        group="level",
        require_fullscan=True,
        domain=level_robot,
        seed=lambda wc: int(wc.seed),
        learners=config["learners"],
        fitted=FITTED,
        fullscan=MOTION["baselines"].get("fullscan", {}),
        online=DIFF.get("online", {}),
        race=MOTION["online"]["race"],
        adapt={
            k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
        },
        level=INTERVALS["level"],
        n_resamples=INTERVALS["n_resamples"],
        interval_seed=INTERVALS["seed"],
    script:
        "../scripts/setting_online.py"
