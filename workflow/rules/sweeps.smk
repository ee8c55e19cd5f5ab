# Stage: parameter sweeps of either study (snakemake.utils.Paramspace), one folder per
# cell, results/sweeps/{sweep}/{param}~{value}/: every cell fits and evaluates the sweep's
# learners (sweep_cell; a motion cell reads its data stage, a motion setting of
# common.smk, so the cell at the study's own settings reads the study's costs), and each
# sweep has one table and plot (sweep_table).


rule sweep_cell:
    input:
        data=sweep_cell_data,
        code=sweep_cell_code,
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
        code=pkg("sweeps.cells", "report.sweeps", "report.tables", "report.plots"),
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
        dataset=sweep_subject,
        level=INTERVALS["level"],
    script:
        "../scripts/sweep_table.py"
