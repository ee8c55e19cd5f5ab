# Stage: library-size scaling of the motion study (not from the paper), one setting per
# size (common.smk: SCALE_SETTINGS). A size-s library is the first s primitives of the
# planned pool; each size has its own training edges (motion.edges_per_problem of its s
# primitives); the test costs of the main library's columns are the study's and only the
# columns beyond it are computed (once, for the largest size): primsel.study_settings.
# The main size is the main study. Runs on the first motion seed.


rule scaling_table:
    input:
        data=[setting_file(s, "data", "data.npz") for s in SCALE_SETTINGS],
        evals=[
            setting_file(s, "data", f"{m}/eval.json")
            for s in SCALE_SETTINGS
            for m in FITTED
        ],
        models=[
            setting_file(s, "data", f"{m}/model.npz")
            for s in SCALE_SETTINGS
            for m in FITTED
        ],
        code=learner_code(*FITTED, extra=("scaling.selection_time", *MOTION_CODE)),
    output:
        csv=f"{SCALE_DIR}/table.csv",
        timing=f"{SCALE_DIR}/selection_time.csv",
    log:
        "results/logs/sweeps/library_size/table.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/table.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        sizes=SCALING_SIZES,
        learners=FITTED,
        # the full scan counts the arm's collisions: left out without it
        fullscan=MOTION["baselines"]["fullscan"] if MOTION_HAS_ARM else None,
        domain=MOTION_ROBOT,
        repeats=MOTION["timing_repeats"],
        timing_queries=config["selection_timing"]["queries"],
        intervals=INTERVALS,
    script:
        "../scripts/scaling_table.py"


rule scaling_report:
    input:
        csv=f"{SCALE_DIR}/table.csv",
        timing=f"{SCALE_DIR}/selection_time.csv",
        adapt_timing=setting_file(FIRST, "data", "costs_timing.json"),
        code=pkg("report.scaling", "report.plots"),
    output:
        md=f"{SCALE_DIR}/scaling_summary.md",
        png=report(
            f"{SCALE_DIR}/scaling.png",
            caption="../report/scaling.rst",
            category="Sweeps",
        ),
        pdf=f"{SCALE_DIR}/scaling.pdf",
    log:
        "results/logs/sweeps/library_size/report.log",
    benchmark:
        "results/benchmarks/sweeps/library_size/report.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        nominal_adapt_s=MOTION["speedup"]["nominal_adapt_s"],
        level=INTERVALS["level"],
    script:
        "../scripts/scaling_report.py"
