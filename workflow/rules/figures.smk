# Stage 4: figures.


rule synthetic_bar_chart:
    input:
        tables=expand("results/tables/{table}.csv", table=list(SYN_TABLES)),
        code=pkg("report.plots", "report.tables"),
    output:
        png=report(
            "results/figures/synthetic_losses.png",
            caption="../report/synthetic_losses.rst",
            category="Synthetic study",
        ),
        pdf="results/figures/synthetic_losses.pdf",
    log:
        "results/logs/figures/synthetic_losses.log",
    benchmark:
        "results/benchmarks/figures/synthetic_losses.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        titles=list(SYN_TABLES),
    script:
        "../scripts/plot_bars.py"


rule figure1:
    input:
        code=learner_code(
            *config["figure1"]["learners"],
            extra=("synthetic.figure1", "report.plots", "synthetic.datasets"),
        ),
    output:
        png=report(
            "results/figures/figure1.png",
            caption="../report/figure1.rst",
            category="Synthetic study",
        ),
        pdf="results/figures/figure1.pdf",
        data="results/figures/figure1_data.npz",
    log:
        "results/logs/figures/figure1.log",
    benchmark:
        "results/benchmarks/figures/figure1.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        fig=config["figure1"],
        eps=config["near_far"]["eps"],
        learner_params={
            name: config["learner_params"].get(name, {})
            for name in config["figure1"]["learners"]
        },
    script:
        "../scripts/figure1.py"


rule figure2:
    input:
        library=setting_file(FIRST, "library", "library.npz"),
        code=pkg("report.motion", "report.plots", "motion.domain", "motion.study"),
    output:
        png=report(
            "results/figures/figure2.png",
            caption="../report/figure2.rst",
            category="Motion study",
        ),
        pdf="results/figures/figure2.pdf",
    log:
        "results/logs/figures/figure2.log",
    benchmark:
        "results/benchmarks/figures/figure2.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        domain=MOTION_DOMAIN,
        problem=MOTION["figure2"]["problem"],
    script:
        "../scripts/figure2.py"
