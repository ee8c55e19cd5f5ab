# Stage: library-size scaling of the motion study (not from the paper), one folder per size.
# A size-s library is the first s primitives of the planned pool; each size has its own
# training edges (motion.edges_per_problem of its s primitives); the test costs of the
# main library's columns are reused and only the columns beyond it are computed (once,
# for the largest size). Runs on the first motion seed.


rule scaling_costs_shard:
    input:
        problems=f"{SCALE_SRC}/problems.npz",
        library=f"{SCALE_SRC}/pool.npz",
        code=pkg(*MOTION_CODE),
    output:
        costs=f"{SCALE_DIR}/costs/{{split}}_size{{size}}_shard{{shard}}.npz",
        timing=f"{SCALE_DIR}/costs/{{split}}_size{{size}}_shard{{shard}}_timing.json",
    log:
        "results/logs/sweeps/library_size/costs_{split}_size{size}_shard{shard}.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/costs_{split}_size{size}_shard{shard}.tsv"
    wildcard_constraints:
        split="train|test",
        size=r"\d+",
        shard=r"\d+",
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    threads: 1
    params:
        seed=SCALE_SEED,
        domain=MOTION_ROBOT,
        adapt={
            k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
        },
        n_trials=MOTION["adapt"]["n_trials"],
        n_shards=MOTION["adapt"]["shards"],
        edges_per_problem=MOTION["edges_per_problem"],
        n_library=lambda wc: int(wc.size),
        # the main study has the first columns of every test problem already
        first_test_primitive=MAIN_LIBRARY,
    script:
        "../scripts/motion_costs.py"


rule scaling_data:
    input:
        problems=f"{SCALE_SRC}/problems.npz",
        library=f"{SCALE_SRC}/pool.npz",
        train=lambda wc: scaling_shards(wc, ".npz")["train"],
        test=lambda wc: scaling_shards(wc, ".npz")["test"],
        train_timing=lambda wc: scaling_shards(wc, "_timing.json")["train"],
        test_timing=lambda wc: scaling_shards(wc, "_timing.json")["test"],
        code=pkg(*MOTION_CODE),
    output:
        data=f"{SCALE_CELL}/data.npz",
        summary=f"{SCALE_CELL}/costs_summary.json",
        timing=f"{SCALE_CELL}/costs_timing.json",
    log:
        "results/logs/sweeps/library_size/size~{size}/data.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/size~{size}/data.tsv"
    wildcard_constraints:
        size=r"\d+",
    conda:
        ENV_FILE
    threads: 1
    params:
        size=lambda wc: int(wc.size),
    script:
        "../scripts/motion_data.py"


use rule near_far_split as scaling_near_far_split with:
    input:
        data=[f"{SCALE_CELL}/data.npz"],
        code=pkg("selection.nearfar"),
    output:
        split=[f"{SCALE_CELL}/split.npz"],
        summary=f"{SCALE_CELL}/split_summary.json",
    log:
        "results/logs/sweeps/library_size/size~{size}/split.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/size~{size}/split.tsv"
    wildcard_constraints:
        size=r"\d+",
    params:
        eps=config["near_far"]["eps"],
        seeds=[SCALE_SEED],
        cost_key="train_cost",


use rule fit_learner as scaling_fit_learner with:
    input:
        data=[f"{SCALE_CELL}/data.npz"],
        split=[f"{SCALE_CELL}/split.npz"],
        code=lambda wc: learner_code(wc.learner),
    output:
        evals=[f"{SCALE_CELL}/{{learner}}/eval.json"],
        models=[f"{SCALE_CELL}/{{learner}}/model.npz"],
    log:
        "results/logs/sweeps/library_size/size~{size}/{learner}.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/size~{size}/{learner}.tsv"
    wildcard_constraints:
        size=r"\d+",
    params:
        learner_params=lambda wc: config["learner_params"].get(wc.learner, {}),
        timing=config["selection_timing"],
        seeds=[SCALE_SEED],
        train_cost_key="train_cost",
        group=lambda wc: f"library_size/size~{wc.size}",


rule scaling_table:
    input:
        data=expand(f"{SCALE_DIR}/{{cell}}/data.npz", cell=SCALE_CELLS),
        evals=expand(
            f"{SCALE_DIR}/{{cell}}/{{learner}}/eval.json",
            cell=SCALE_CELLS,
            learner=FITTED,
        ),
        models=expand(
            f"{SCALE_DIR}/{{cell}}/{{learner}}/model.npz",
            cell=SCALE_CELLS,
            learner=FITTED,
        ),
        code=learner_code(*FITTED, extra=("extensions.scaling", *MOTION_CODE)),
    output:
        csv=f"{SCALE_DIR}/table.csv",
        timing=f"{SCALE_DIR}/selection_time.csv",
    log:
        "results/logs/sweeps/library_size/table.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/table.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        sizes=SCALING_SIZES,
        learners=FITTED,
        # the full scan counts the arm's collisions: left out without it
        fullscan=MOTION["baselines"]["fullscan"] if MOTION_HAS_ARM else None,
        domain=MOTION_ROBOT,
        repeats=MOTION["timing_repeats"],
        timing_queries=config["selection_timing"]["queries"],
        intervals=INTERVALS,
    script:
        "../scripts/scaling_table.py"


rule scaling_report:
    input:
        csv=f"{SCALE_DIR}/table.csv",
        timing=f"{SCALE_DIR}/selection_time.csv",
        adapt_timing=f"{SCALE_SRC}/costs_timing.json",
        code=pkg("report.extensions", "report.plots"),
    output:
        md=f"{SCALE_DIR}/scaling_summary.md",
        png=report(
            f"{SCALE_DIR}/scaling.png",
            caption="../report/scaling.rst",
            category="Sweeps",
        ),
        pdf=f"{SCALE_DIR}/scaling.pdf",
    log:
        "results/logs/sweeps/library_size/report.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/report.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        nominal_adapt_s=MOTION["speedup"]["nominal_adapt_s"],
        level=INTERVALS["level"],
    script:
        "../scripts/scaling_report.py"
