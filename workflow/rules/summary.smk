# Stage: results/summary.md, every number read from the tables of the same run.


rule summary:
    input:
        synthetic=expand("results/tables/{table}.csv", table=list(SYN_TABLES)),
        paired=expand("results/tables/{table}_paired.csv", table=list(SYN_TABLES)),
        paper="workflow/resources/paper_results.csv",
        table3="results/tables/table3_motion.csv",
        speedup="results/tables/speedup.csv",
        speedup_measured="results/tables/speedup_measured.csv",
        topk="results/tables/topk.csv",
        topk_timing="results/tables/topk_timing.csv",
        baselines="results/tables/table3_baselines.csv",
        baseline_times="results/tables/table3_baselines_timing.json",
        scaling=f"{SCALE_DIR}/table.csv",
        scaling_time=f"{SCALE_DIR}/selection_time.csv",
        online="results/tables/online_summary.csv",
        race="results/tables/online_race.csv",
        planning=main_files("library", "planning_summary.json"),
        costs=main_files("data", "costs_summary.json"),
        sweeps=expand("results/sweeps/{name}/table.csv", name=list(SWEEPS)),
        code=pkg("report.summary", "report.conclusions", "report.race"),
    output:
        md=report(
            "results/summary.md",
            caption="../report/summary.rst",
            category="Summary",
        ),
    log:
        "results/logs/summary.log",
    benchmark:
        "results/benchmarks/summary.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        synthetic={name: list(datasets) for name, datasets in SYN_TABLES.items()},
        paper_tables={name: name.split("_")[0] for name in SYN_TABLES},
        motion_seeds=MOTION_SEEDS,
        level=INTERVALS["level"],
        margin=MOTION["online"]["race"]["margin"],
        # sweep name -> what it varies its parameter on (as in the sweep's own table)
        sweeps={name: sweep_subject(SimpleNamespace(sweep=name)) for name in SWEEPS},
    script:
        "../scripts/summary.py"
