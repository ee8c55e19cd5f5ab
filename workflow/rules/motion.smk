# Stage: the motion study (paper V.B): problems, the PRM* library, adaptation costs, the
# near/far split and the learners, for every motion setting (common.smk: SETTINGS).
# Each stage's files are results/motion/{stage}/{key}/, its key derived from what they
# depend on (primsel.study_settings), so one rule per stage serves every setting and
# settings that resolve to the same stage share its jobs.


rule motion_problems:
    input:
        code=pkg(*MOTION_CODE),
    output:
        problems="results/motion/problems/{key}/problems.npz",
        summary="results/motion/problems/{key}/problems_summary.json",
    log:
        "results/logs/motion/problems/{key}.log",
    benchmark:
        "results/benchmarks/motion/problems/{key}.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=stage_param("problems", "domain"),
        pools=stage_param("problems", "pools"),
        seed=stage_param("problems", "seed"),
    script:
        "../scripts/motion_problems.py"


rule motion_plan_shard:
    input:
        problems=upstream_file("plan", "problems", "problems.npz"),
        code=pkg(*MOTION_CODE),
    output:
        shard="results/motion/plan/{key}/shard{shard}.npz",
        timing="results/motion/plan/{key}/shard{shard}_timing.json",
    log:
        "results/logs/motion/plan/{key}/shard{shard}.log",
    benchmark:
        "results/benchmarks/motion/plan/{key}/shard{shard}.tsv"
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=stage_param("plan", "domain"),
        planning=stage_param("plan", "planning"),
        n_shards=stage_param("plan", "n_shards"),
        resolution=stage_param("plan", "resolution"),
        seed=stage_param("plan", "seed"),
    script:
        "../scripts/motion_plan.py"


rule motion_library:
    input:
        problems=upstream_file("library", "problems", "problems.npz"),
        shards=lambda wc: shard_files("plan", STAGE["library"][wc.key]["plan"], ".npz"),
        timings=lambda wc: shard_files(
            "plan", STAGE["library"][wc.key]["plan"], "_timing.json"
        ),
        code=pkg(*MOTION_CODE),
    output:
        library="results/motion/library/{key}/library.npz",
        pool="results/motion/library/{key}/pool.npz",
        summary="results/motion/library/{key}/planning_summary.json",
        timing="results/motion/library/{key}/planning_timing.json",
    log:
        "results/logs/motion/library/{key}.log",
    benchmark:
        "results/benchmarks/motion/library/{key}.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=stage_param("library", "domain"),
        n_library=stage_param("library", "n_library"),
        n_pool=stage_param("library", "n_pool"),
        distinct_paths=stage_param("library", "distinct_paths"),
        resolution=stage_param("library", "resolution"),
    script:
        "../scripts/motion_library.py"


rule motion_costs_shard:
    input:
        problems=upstream_file("costs", "problems", "problems.npz"),
        pool=upstream_file("costs", "library", "pool.npz"),
        code=pkg(*MOTION_CODE),
    output:
        costs="results/motion/costs/{key}/shard{shard}.npz",
        timing="results/motion/costs/{key}/shard{shard}_timing.json",
    log:
        "results/logs/motion/costs/{key}/shard{shard}.log",
    benchmark:
        "results/benchmarks/motion/costs/{key}/shard{shard}.tsv"
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    threads: 1
    params:
        split=stage_param("costs", "split"),
        domain=stage_param("costs", "domain"),
        adapt=stage_param("costs", "adapt"),
        n_trials=stage_param("costs", "n_trials"),
        n_shards=stage_param("costs", "n_shards"),
        edges_per_problem=stage_param("costs", "edges_per_problem"),
        seed=stage_param("costs", "seed"),
        n_problems=stage_param("costs", "n_problems"),
        n_library=stage_param("costs", "n_library"),
        first_test_primitive=stage_param("costs", "first_test_primitive"),
    script:
        "../scripts/motion_costs.py"


rule motion_data:
    input:
        problems=upstream_file("data", "problems", "problems.npz"),
        pool=upstream_file("data", "library", "pool.npz"),
        train=data_cost_files("train", ".npz"),
        test=data_cost_files("test", ".npz"),
        train_timing=data_cost_files("train", "_timing.json"),
        test_timing=data_cost_files("test", "_timing.json"),
        code=pkg(*MOTION_CODE),
    output:
        data="results/motion/data/{key}/data.npz",
        summary="results/motion/data/{key}/costs_summary.json",
        timing="results/motion/data/{key}/costs_timing.json",
    log:
        "results/logs/motion/data/{key}/data.log",
    benchmark:
        "results/benchmarks/motion/data/{key}/data.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        n_library=stage_param("data", "n_library"),
        library_size=stage_param("data", "library_size"),
        n_train=stage_param("data", "n_train"),
        n_test=stage_param("data", "n_test"),
    script:
        "../scripts/motion_data.py"


# The synthetic study's scripts, on one seed: its inputs and outputs are lists of one.
rule motion_near_far_split:
    input:
        data=lambda wc: [data_file("data.npz")(wc)],
        code=pkg("selection.nearfar"),
    output:
        split=["results/motion/data/{key}/split.npz"],
        summary="results/motion/data/{key}/split_summary.json",
    log:
        "results/logs/motion/data/{key}/split.log",
    benchmark:
        "results/benchmarks/motion/data/{key}/split.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        eps=config["near_far"]["eps"],
        seeds=lambda wc: [STAGE["data"][wc.key]["seed"]],
        cost_key="train_cost",
    script:
        "../scripts/near_far_split.py"


rule motion_fit_learner:
    input:
        data=lambda wc: [data_file("data.npz")(wc)],
        split=lambda wc: [data_file("split.npz")(wc)],
        code=lambda wc: learner_code(wc.learner),
    output:
        evals=["results/motion/data/{key}/{learner}/eval.json"],
        models=["results/motion/data/{key}/{learner}/model.npz"],
    log:
        "results/logs/motion/data/{key}/{learner}.log",
    benchmark:
        "results/benchmarks/motion/data/{key}/{learner}.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        learner_params=lambda wc: config["learner_params"].get(wc.learner, {}),
        timing=config["selection_timing"],
        seeds=lambda wc: [STAGE["data"][wc.key]["seed"]],
        # Training problems have edges_per_problem of the library's edges: the train loss
        # counts the problems whose selected primitive is among them (train_coverage).
        train_cost_key="train_cost",
        group=stage_param("data", "group"),
    script:
        "../scripts/fit_learner.py"


rule motion_baselines:
    input:
        data=data_file("data.npz"),
        split=data_file("split.npz"),
        evals=fitted_files("eval.json"),
        models=fitted_files("model.npz"),
        code=learner_code(
            *FITTED,
            extra=("selection.baselines", "intervals", *MOTION_CODE),
        ),
    output:
        csv="results/motion/data/{key}/table3_baselines.csv",
        regrets="results/motion/data/{key}/table3_regrets.npz",
        timing="results/motion/data/{key}/table3_baselines_timing.json",
    log:
        "results/logs/motion/data/{key}/table3_baselines.log",
    benchmark:
        "results/benchmarks/motion/data/{key}/table3_baselines.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        **INTERVALS,
        learners=FITTED,
        # Lightning and the full scan need a domain that counts collisions
        baselines=lambda wc: {
            k: v
            for k, v in MOTION["baselines"].items()
            if STAGE["data"][wc.key]["domain"]["domain"] in COUNT_DOMAINS
            or k not in COLLISION_COUNT
        },
        repeats=MOTION["timing_repeats"],
        timing_queries=config["selection_timing"]["queries"],
        domain=stage_param("data", "domain"),
    script:
        "../scripts/motion_baselines.py"


rule motion_settings_index:
    input:
        code=pkg("study_settings"),
    output:
        md="results/motion/settings.md",
    log:
        "results/logs/motion/settings.log",
    benchmark:
        "results/benchmarks/motion/settings.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        settings=SETTINGS,
    script:
        "../scripts/motion_settings_index.py"


rule motion_adaptation_diagnostics:
    input:
        problems=setting_file(FIRST, "problems", "problems.npz"),
        library=setting_file(FIRST, "library", "library.npz"),
        code=pkg(*MOTION_CODE, "motion.adaptation.calibration"),
    output:
        data="results/motion/adaptation_diagnostics.json",
        timing="results/motion/adaptation_timing.json",
    log:
        "results/logs/motion/adaptation_diagnostics.log",
    benchmark:
        "results/benchmarks/motion/adaptation_diagnostics.tsv"
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    threads: 2
    params:
        seed=MOTION_SEEDS[0],
        domain=MOTION_ROBOT,
        adapt={
            k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
        },
        n_trials=MOTION["adapt"]["n_trials"],
        report=MOTION["report"],
        nominal_adapt_s=MOTION["speedup"]["nominal_adapt_s"],
        n_full_pairs=MOTION["pools"]["library"] * MOTION["pools"]["test"]
        + MOTION["pools"]["train"] * MOTION["edges_per_problem"],
    script:
        "../scripts/motion_adaptation_diagnostics.py"


rule motion_adaptation_report:
    input:
        data="results/motion/adaptation_diagnostics.json",
        timing="results/motion/adaptation_timing.json",
        code=pkg("report.motion", "motion.adaptation.calibration"),
    output:
        report="results/motion/adaptation_report.md",
        png=report(
            "results/figures/adaptation_histogram.png",
            caption="../report/adaptation.rst",
            category="Motion study",
        ),
        pdf="results/figures/adaptation_histogram.pdf",
    log:
        "results/logs/motion/adaptation_report.log",
    benchmark:
        "results/benchmarks/motion/adaptation_report.tsv"
    conda:
        ENV_FILE
    threads: 1
    script:
        "../scripts/motion_report.py"
