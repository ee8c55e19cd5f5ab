# Stage 2 (synthetic study): the near/far split and the learners (fit + evaluate).
# One job per (dataset, learner) over all seeds: start-up stays small beside the work,
# and a changed learner parameter reruns only that learner's jobs. The motion study runs
# the same scripts per data stage (motion.smk).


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
