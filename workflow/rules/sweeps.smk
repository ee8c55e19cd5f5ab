# Stage: ablation sweeps (snakemake.utils.Paramspace), one job per cell.


rule sweep_cell:
    input:
        code=learner_code(*LEARNERS, extra=("sweeps", "synthetic", "seeding")),
    output:
        evals="results/sweeps/{sweep}/{cell}/evals.csv",
    log:
        "results/logs/sweeps/{sweep}/{cell}.log",
    benchmark:
        "results/benchmarks/sweeps/{sweep}/{cell}.tsv"
    wildcard_constraints:
        cell=r"[a-z_]+~[-0-9.e+]+",
    conda:
        ENV_FILE
    threads: 1
    params:
        setup=sweep_cell_setup,
    script:
        "../scripts/sweep_cell.py"


rule sweep_table:
    input:
        evals=lambda wc: expand(
            "results/sweeps/{sweep}/{cell}/evals.csv",
            sweep=wc.sweep,
            cell=list(SWEEP_CELLS[wc.sweep]),
        ),
        code=pkg("tables", "plots"),
    output:
        csv="results/sweeps/{sweep}/table.csv",
        md="results/sweeps/{sweep}/table.md",
        png=report(
            "results/sweeps/{sweep}/plot.png",
            caption="../report/sweep.rst",
            category="Sweeps",
        ),
        pdf="results/sweeps/{sweep}/plot.pdf",
    log:
        "results/logs/sweeps/{sweep}/table.log",
    benchmark:
        "results/benchmarks/sweeps/{sweep}/table.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        param=lambda wc: SWEEPS[wc.sweep]["param"],
        values=lambda wc: list(SWEEP_CELLS[wc.sweep].values()),
        dataset=lambda wc: SWEEPS[wc.sweep]["dataset"],
    script:
        "../scripts/sweep_table.py"
