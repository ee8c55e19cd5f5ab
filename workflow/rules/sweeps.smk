# Stage: ablation sweeps (snakemake.utils.Paramspace), one job per cell: the synthetic
# study's (sweeps:) and the motion study's adaptation settings (motion_sweeps:).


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


rule motion_sweep_data:
    input:
        problems=f"results/motion/seed{MOTION_SEEDS[0]}/problems.npz",
        library=f"results/motion/seed{MOTION_SEEDS[0]}/library.npz",
        code=pkg("motion/sweep", *MOTION_CODE),
    output:
        data="results/sweeps/{msweep}/{cell}/data.npz",
        summary="results/sweeps/{msweep}/{cell}/costs_summary.json",
        timing="results/sweeps/{msweep}/{cell}/costs_timing.json",
    log:
        "results/logs/sweeps/{msweep}/{cell}_data.log",
    benchmark:
        "results/benchmarks/sweeps/{msweep}/{cell}_data.tsv"
    wildcard_constraints:
        cell=r"[a-z_]+~[-0-9.e+]+",
    conda:
        ENV_FILE
    threads: 2
    params:
        setup=motion_sweep_data_setup,
    script:
        "../scripts/motion_sweep_data.py"


rule motion_sweep_cell:
    input:
        data="results/sweeps/{msweep}/{cell}/data.npz",
        code=learner_code(*LEARNERS, extra=("motion/sweep",)),
    output:
        evals="results/sweeps/{msweep}/{cell}/evals.csv",
    log:
        "results/logs/sweeps/{msweep}/{cell}.log",
    benchmark:
        "results/benchmarks/sweeps/{msweep}/{cell}.tsv"
    wildcard_constraints:
        cell=r"[a-z_]+~[-0-9.e+]+",
    conda:
        ENV_FILE
    threads: 1
    params:
        setup=motion_sweep_fit_setup,
    script:
        "../scripts/motion_sweep_cell.py"


use rule sweep_table as motion_sweep_table with:
    input:
        evals=lambda wc: expand(
            "results/sweeps/{msweep}/{cell}/evals.csv",
            msweep=wc.msweep,
            cell=list(MOTION_SWEEP_CELLS[wc.msweep]),
        ),
        code=pkg("tables", "plots"),
    output:
        csv="results/sweeps/{msweep}/table.csv",
        md="results/sweeps/{msweep}/table.md",
        png=report(
            "results/sweeps/{msweep}/plot.png",
            caption="../report/sweep.rst",
            category="Sweeps",
        ),
        pdf="results/sweeps/{msweep}/plot.pdf",
    log:
        "results/logs/sweeps/{msweep}/table.log",
    benchmark:
        "results/benchmarks/sweeps/{msweep}/table.tsv"
    params:
        param=lambda wc: MOTION_SWEEPS[wc.msweep]["param"],
        values=lambda wc: list(MOTION_SWEEP_CELLS[wc.msweep].values()),
        dataset=lambda wc: f"the motion study (first {MOTION_SWEEPS[wc.msweep]['n_test']} test problems)",
