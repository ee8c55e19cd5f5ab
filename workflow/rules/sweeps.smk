# Stage: parameter sweeps of either study (snakemake.utils.Paramspace), one folder per
# cell, results/sweeps/{sweep}/{param}~{value}/: a motion cell first computes its costs
# (motion_sweep_data; the cell at the study's own settings takes them from the study's
# cost shards), then every cell fits and evaluates the sweep's learners
# (sweep_cell), and each sweep has one table and plot (sweep_table).


rule motion_sweep_data:
    input:
        unpack(motion_sweep_data_input),
    output:
        data="results/sweeps/{sweep}/{cell}/data.npz",
        summary="results/sweeps/{sweep}/{cell}/costs_summary.json",
        timing="results/sweeps/{sweep}/{cell}/costs_timing.json",
    log:
        "results/logs/sweeps/{sweep}/{cell}_data.log",
    benchmark:
        "results/benchmarks/sweeps/{sweep}/{cell}_data.tsv"
    wildcard_constraints:
        sweep="|".join(MOTION_SWEEPS) or "(?!)",
        cell=r"[a-z_]+~[-0-9.e+]+",
    # long jobs first, so short ones fill the cores at the end
    priority: 10
    conda:
        ENV_FILE
    # the cell at the study's own settings only assembles the study's cost shards
    threads: lambda wc: 1 if sweep_cell_is_study(wc) else 2
    params:
        setup=motion_sweep_data_setup,
    script:
        "../scripts/motion_sweep_data.py"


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
        code=pkg("sweeps", "report.extensions", "report.tables", "report.plots"),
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
