# Stage: the difficulty study (not from the paper), `snakemake --cores 2 difficulty`.
# One folder per level, results/difficulty/{level}/seed{seed}/ (the study's first seed):
# the motion study's rules on the level's arm and obstacles, with the level's pool sizes
# and trials per pair; then the level's online comparison and one combined table. A level
# that plans the main study's candidates on its arm builds its library from the main
# study's planning shards; a main-study level (main_study: true) is the main study's first
# seed as it is, and only its online comparison runs.
# Nothing here is part of the default target.


wildcard_constraints:
    level="[a-z][a-z0-9_]*",


use rule motion_problems as difficulty_problems with:
    output:
        problems=f"{DIFF_DIR}/problems.npz",
        summary=f"{DIFF_DIR}/problems_summary.json",
    log:
        f"{DIFF_LOG}/problems.log",
    benchmark:
        f"{DIFF_BENCH}/problems.tsv"
    params:
        domain=level_domain,
        pools=lambda wc: level_pools(wc.level),


use rule motion_plan_shard as difficulty_plan_shard with:
    input:
        problems=f"{DIFF_DIR}/problems.npz",
        code=pkg(*MOTION_CODE),
    output:
        shard=f"{DIFF_DIR}/plan/shard{{shard}}.npz",
        timing=f"{DIFF_DIR}/plan/shard{{shard}}_timing.json",
    log:
        f"{DIFF_LOG}/plan_shard{{shard}}.log",
    benchmark:
        f"{DIFF_BENCH}/plan_shard{{shard}}.tsv"
    params:
        domain=level_robot,
        planning={k: v for k, v in MOTION["planning"].items() if k != "shards"},
        n_shards=MOTION["planning"]["shards"],
        resolution=MOTION["adapt"]["resolution"],


use rule motion_library as difficulty_library with:
    input:
        problems=f"{DIFF_DIR}/problems.npz",
        shards=level_plan_files(".npz"),
        timings=level_plan_files("_timing.json"),
        code=pkg(*MOTION_CODE),
    output:
        library=f"{DIFF_DIR}/library.npz",
        pool=f"{DIFF_DIR}/pool.npz",
        summary=f"{DIFF_DIR}/planning_summary.json",
        timing=f"{DIFF_DIR}/planning_timing.json",
    log:
        f"{DIFF_LOG}/library.log",
    benchmark:
        f"{DIFF_BENCH}/library.tsv"
    params:
        domain=level_robot,
        n_library=DIFF["pools"]["library"] if DIFF_LEVELS else 0,
        n_pool=DIFF["pools"]["library"] if DIFF_LEVELS else 0,
        distinct_paths=True,
        resolution=MOTION["adapt"]["resolution"],


use rule motion_costs_shard as difficulty_costs_shard with:
    input:
        problems=f"{DIFF_DIR}/problems.npz",
        library=f"{DIFF_DIR}/library.npz",
        code=pkg(*MOTION_CODE),
    output:
        costs=f"{DIFF_DIR}/costs/{{split}}_shard{{shard}}.npz",
        timing=f"{DIFF_DIR}/costs/{{split}}_shard{{shard}}_timing.json",
    log:
        f"{DIFF_LOG}/costs_{{split}}_shard{{shard}}.log",
    benchmark:
        f"{DIFF_BENCH}/costs_{{split}}_shard{{shard}}.tsv"
    params:
        domain=level_robot,
        adapt={
            k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
        },
        n_trials=DIFF["n_trials"] if DIFF_LEVELS else 0,
        n_shards=MOTION["adapt"]["shards"],
        edges_per_problem=MOTION["edges_per_problem"],
        seed=lambda wc: int(wc.seed),
        n_library=DIFF["pools"]["library"] if DIFF_LEVELS else 0,
        first_test_primitive=0,


use rule motion_data as difficulty_data with:
    input:
        problems=f"{DIFF_DIR}/problems.npz",
        library=f"{DIFF_DIR}/library.npz",
        train=level_cost_files("train", ".npz"),
        test=level_cost_files("test", ".npz"),
        train_timing=level_cost_files("train", "_timing.json"),
        test_timing=level_cost_files("test", "_timing.json"),
        code=pkg(*MOTION_CODE),
    output:
        data=f"{DIFF_DIR}/data.npz",
        summary=f"{DIFF_DIR}/costs_summary.json",
        timing=f"{DIFF_DIR}/costs_timing.json",
    log:
        f"{DIFF_LOG}/data.log",
    benchmark:
        f"{DIFF_BENCH}/data.tsv"


use rule near_far_split as difficulty_near_far_split with:
    input:
        data=[f"{DIFF_DIR}/data.npz"],
        code=pkg("selection.nearfar"),
    output:
        split=[f"{DIFF_DIR}/split.npz"],
        summary=f"{DIFF_DIR}/split_summary.json",
    log:
        f"{DIFF_LOG}/split.log",
    benchmark:
        f"{DIFF_BENCH}/split.tsv"
    params:
        eps=config["near_far"]["eps"],
        seeds=lambda wc: [int(wc.seed)],
        cost_key="train_cost",


use rule fit_learner as difficulty_fit_learner with:
    input:
        data=[f"{DIFF_DIR}/data.npz"],
        split=[f"{DIFF_DIR}/split.npz"],
        code=lambda wc: learner_code(wc.learner),
    output:
        evals=[f"{DIFF_DIR}/{{learner}}/eval.json"],
        models=[f"{DIFF_DIR}/{{learner}}/model.npz"],
    log:
        f"{DIFF_LOG}/{{learner}}.log",
    benchmark:
        f"{DIFF_BENCH}/{{learner}}.tsv"
    params:
        learner_params=lambda wc: config["learner_params"].get(wc.learner, {}),
        timing=config["selection_timing"],
        seeds=lambda wc: [int(wc.seed)],
        train_cost_key="train_cost",
        group=lambda wc: f"difficulty/{wc.level}",


use rule motion_baselines as difficulty_baselines with:
    input:
        data=f"{DIFF_DIR}/data.npz",
        split=f"{DIFF_DIR}/split.npz",
        evals=level_fitted_files("eval.json"),
        models=level_fitted_files("model.npz"),
        code=learner_code(
            *FITTED,
            extra=("extensions.baselines", "extensions.intervals", *MOTION_CODE),
        ),
    output:
        csv=f"{DIFF_DIR}/table3_baselines.csv",
        timing=f"{DIFF_DIR}/table3_baselines_timing.json",
    log:
        f"{DIFF_LOG}/table3_baselines.log",
    benchmark:
        f"{DIFF_BENCH}/table3_baselines.tsv"
    params:
        **INTERVALS,
        learners=FITTED,
        baselines=MOTION["baselines"],
        repeats=MOTION["timing_repeats"],
        timing_queries=config["selection_timing"]["queries"],
        domain=level_robot,


rule difficulty_table:
    input:
        baselines=[level_baselines_file(lv, DIFF_SEED) for lv in DIFF_LEVELS],
        planners=expand(f"{DIFF_DIR}/planners.json", level=DIFF_LEVELS, seed=DIFF_SEED),
        costs=[f"{level_folder(lv, DIFF_SEED)}/costs_timing.json" for lv in DIFF_LEVELS],
        methods=expand(
            f"{DIFF_DIR}/online_methods.csv", level=DIFF_LEVELS, seed=DIFF_SEED
        ),
        speedups=expand(
            f"{DIFF_DIR}/online_speedups.csv", level=DIFF_LEVELS, seed=DIFF_SEED
        ),
        roles=expand(f"{DIFF_DIR}/online_roles.json", level=DIFF_LEVELS, seed=DIFF_SEED),
        code=pkg(
            "extensions.difficulty",
            "extensions.difficulty_online",
            "report.difficulty",
            "report.plots",
        ),
    output:
        csv="results/difficulty/table.csv",
        losses="results/difficulty/losses.csv",
        planners="results/difficulty/planners.csv",
        speedups="results/difficulty/speedups.csv",
        crossovers="results/difficulty/crossovers.csv",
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
        level=INTERVALS["level"],
    script:
        "../scripts/difficulty_table.py"


rule difficulty:
    input:
        difficulty_targets(),


rule difficulty_online:
    input:
        data=level_file("data.npz"),
        baselines=lambda wc: level_baselines_file(wc.level, wc.seed),
        models=lambda wc: [level_file(f"{m}/model.npz")(wc) for m in FITTED],
        code=learner_code(
            *FITTED,
            extra=(
                "extensions.difficulty",
                "extensions.difficulty_online",
                "extensions.online.study",
                "extensions.collision_count",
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
    threads: 1
    params:
        domain=level_robot,
        seed=lambda wc: int(wc.seed),
        learners=config["learners"],
        fitted=FITTED,
        fullscan=MOTION["baselines"].get("fullscan", {}),
        online=DIFF.get("online", {}),
        adapt={
            k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
        },
        level=INTERVALS["level"],
        n_resamples=INTERVALS["n_resamples"],
        interval_seed=INTERVALS["seed"],
    script:
        "../scripts/difficulty_online.py"
