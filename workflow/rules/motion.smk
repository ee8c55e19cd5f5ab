# Stage: the motion study (paper V.B): problems, the PRM* library, adaptation costs.

from primsel.motion.domain import domain_config

# The robot (motion.domain, primsel.motion.domain): the jobs get the domain's name and
# parameters; those that sample problems or compute features also the problem settings.
MOTION_DOMAIN = domain_config(MOTION)
MOTION_ROBOT = domain_config(MOTION, problems=False)


rule motion_problems:
    input:
        code=pkg(*MOTION_CODE),
    output:
        problems=f"{MOTION_DIR}/problems.npz",
        summary=f"{MOTION_DIR}/problems_summary.json",
    log:
        "results/logs/motion/seed{seed}/problems.log",
    benchmark:
        "results/benchmarks/motion/seed{seed}/problems.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=MOTION_DOMAIN,
        pools=MOTION["pools"],
    script:
        "../scripts/motion_problems.py"


rule motion_plan_shard:
    input:
        problems=f"{MOTION_DIR}/problems.npz",
        code=pkg(*MOTION_CODE),
    output:
        shard=f"{MOTION_DIR}/plan/shard{{shard}}.npz",
        timing=f"{MOTION_DIR}/plan/shard{{shard}}_timing.json",
    log:
        "results/logs/motion/seed{seed}/plan_shard{shard}.log",
    benchmark:
        "results/benchmarks/motion/seed{seed}/plan_shard{shard}.tsv"
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=MOTION_ROBOT,
        planning={k: v for k, v in MOTION["planning"].items() if k != "shards"},
        n_shards=MOTION["planning"]["shards"],
        resolution=MOTION["adapt"]["resolution"],
    script:
        "../scripts/motion_plan.py"


rule motion_library:
    input:
        problems=f"{MOTION_DIR}/problems.npz",
        shards=expand(
            f"{MOTION_DIR}/plan/shard{{shard}}.npz",
            shard=range(MOTION["planning"]["shards"]),
            allow_missing=True,
        ),
        timings=expand(
            f"{MOTION_DIR}/plan/shard{{shard}}_timing.json",
            shard=range(MOTION["planning"]["shards"]),
            allow_missing=True,
        ),
        code=pkg(*MOTION_CODE),
    output:
        library=f"{MOTION_DIR}/library.npz",
        pool=f"{MOTION_DIR}/pool.npz",
        summary=f"{MOTION_DIR}/planning_summary.json",
        timing=f"{MOTION_DIR}/planning_timing.json",
    log:
        "results/logs/motion/seed{seed}/library.log",
    benchmark:
        "results/benchmarks/motion/seed{seed}/library.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=MOTION_ROBOT,
        n_library=MOTION["pools"]["library"],
        n_pool=MOTION_POOL_SIZE,
        distinct_paths=MOTION["pools"]["distinct_paths"],
        resolution=MOTION["adapt"]["resolution"],
    script:
        "../scripts/motion_library.py"


rule motion_costs_shard:
    input:
        problems=f"{MOTION_DIR}/problems.npz",
        library=f"{MOTION_DIR}/library.npz",
        code=pkg(*MOTION_CODE),
    output:
        costs=f"{MOTION_DIR}/costs/{{split}}_shard{{shard}}.npz",
        timing=f"{MOTION_DIR}/costs/{{split}}_shard{{shard}}_timing.json",
    log:
        "results/logs/motion/seed{seed}/costs_{split}_shard{shard}.log",
    benchmark:
        "results/benchmarks/motion/seed{seed}/costs_{split}_shard{shard}.tsv"
    wildcard_constraints:
        split="train|test",
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=MOTION_ROBOT,
        adapt={
            k: v for k, v in MOTION["adapt"].items() if k not in ("shards", "n_trials")
        },
        n_trials=MOTION["adapt"]["n_trials"],
        n_shards=MOTION["adapt"]["shards"],
        edges_per_problem=MOTION["edges_per_problem"],
        seed=lambda wc: int(wc.seed),
        n_library=MOTION["pools"]["library"],
        first_test_primitive=0,
    script:
        "../scripts/motion_costs.py"


rule motion_data:
    input:
        problems=f"{MOTION_DIR}/problems.npz",
        library=f"{MOTION_DIR}/library.npz",
        train=motion_cost_files("train", "costs"),
        test=motion_cost_files("test", "costs"),
        train_timing=motion_cost_files("train", "timing"),
        test_timing=motion_cost_files("test", "timing"),
        code=pkg(*MOTION_CODE),
    output:
        data=f"{MOTION_DIR}/data.npz",
        summary=f"{MOTION_DIR}/costs_summary.json",
        timing=f"{MOTION_DIR}/costs_timing.json",
    log:
        "results/logs/motion/seed{seed}/data.log",
    benchmark:
        "results/benchmarks/motion/seed{seed}/data.tsv"
    conda:
        ENV_FILE
    threads: 1
    script:
        "../scripts/motion_data.py"


rule motion_adaptation_diagnostics:
    input:
        problems=f"results/motion/seed{MOTION_SEEDS[0]}/problems.npz",
        library=f"results/motion/seed{MOTION_SEEDS[0]}/library.npz",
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
