# Stage 1 (synthetic study): datasets of paper V.A, one job per dataset over all seeds.


rule synthetic_dataset:
    input:
        code=pkg("synthetic.datasets", "seeding"),
    output:
        data=expand("results/synthetic/{{dataset}}/seed{seed}/data.npz", seed=SYN_SEEDS),
    log:
        "results/logs/synthetic/{dataset}/dataset.log",
    benchmark:
        "results/benchmarks/synthetic/{dataset}/dataset.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        spec=lambda wc: {
            **SYN["datasets"][wc.dataset],
            "n_primitives": SYN["n_primitives"],
            "dim": SYN["dim"],
        },
        seeds=SYN_SEEDS,
    script:
        "../scripts/synthetic_dataset.py"
