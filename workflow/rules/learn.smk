# Stage 2: the near/far split and the learners (fit + evaluate).
# One job per (dataset, learner) over all seeds: start-up stays small beside the work,
# and a changed learner parameter reruns only that learner's jobs.


rule near_far_split:
    input:
        data=expand("results/synthetic/{{dataset}}/seed{seed}/data.npz", seed=SYN_SEEDS),
        code=pkg("selection.nearfar"),
    output:
        split=expand(
            "results/synthetic/{{dataset}}/seed{seed}/split.npz", seed=SYN_SEEDS
        ),
        summary="results/synthetic/{dataset}/split_summary.json",
    log:
        "results/logs/synthetic/{dataset}/split.log",
    benchmark:
        "results/benchmarks/synthetic/{dataset}/split.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        eps=config["near_far"]["eps"],
        seeds=SYN_SEEDS,
        cost_key="train_cost",
    script:
        "../scripts/near_far_split.py"


rule fit_learner:
    input:
        data=expand("results/synthetic/{{dataset}}/seed{seed}/data.npz", seed=SYN_SEEDS),
        split=expand(
            "results/synthetic/{{dataset}}/seed{seed}/split.npz", seed=SYN_SEEDS
        ),
        code=lambda wc: learner_code(wc.learner),
    output:
        evals=expand(
            "results/synthetic/{{dataset}}/seed{seed}/{{learner}}/eval.json",
            seed=SYN_SEEDS,
        ),
        models=expand(
            "results/synthetic/{{dataset}}/seed{seed}/{{learner}}/model.npz",
            seed=SYN_SEEDS,
        ),
    log:
        "results/logs/synthetic/{dataset}/{learner}.log",
    benchmark:
        "results/benchmarks/synthetic/{dataset}/{learner}.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        learner_params=lambda wc: config["learner_params"].get(wc.learner, {}),
        timing=config["selection_timing"],
        seeds=SYN_SEEDS,
        # The synthetic study knows every training cost, so its train loss uses them all.
        train_cost_key="train_cost_full",
    script:
        "../scripts/fit_learner.py"


# The motion study reuses both rules unchanged, on its own data.npz files.
use rule near_far_split as motion_near_far_split with:
    input:
        data=expand("results/motion/seed{seed}/data.npz", seed=MOTION_SEEDS),
        code=pkg("selection.nearfar"),
    output:
        split=expand("results/motion/seed{seed}/split.npz", seed=MOTION_SEEDS),
        summary="results/motion/split_summary.json",
    log:
        "results/logs/motion/split.log",
    benchmark:
        "results/benchmarks/motion/split.tsv"
    params:
        eps=config["near_far"]["eps"],
        seeds=MOTION_SEEDS,
        cost_key="train_cost",


use rule fit_learner as motion_fit_learner with:
    input:
        data=expand("results/motion/seed{seed}/data.npz", seed=MOTION_SEEDS),
        split=expand("results/motion/seed{seed}/split.npz", seed=MOTION_SEEDS),
        code=lambda wc: learner_code(wc.learner),
    output:
        evals=expand(
            "results/motion/seed{seed}/{{learner}}/eval.json", seed=MOTION_SEEDS
        ),
        models=expand(
            "results/motion/seed{seed}/{{learner}}/model.npz", seed=MOTION_SEEDS
        ),
    log:
        "results/logs/motion/{learner}.log",
    benchmark:
        "results/benchmarks/motion/{learner}.tsv"
    params:
        learner_params=lambda wc: config["learner_params"].get(wc.learner, {}),
        timing=config["selection_timing"],
        seeds=MOTION_SEEDS,
        # Training problems have 20 of 100 edges: the train loss counts the problems whose
        # selected primitive is among them (train_coverage in eval.json).
        train_cost_key="train_cost",
        group="motion",
