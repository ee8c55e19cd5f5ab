# Stage 3: tables (CSV + Markdown in the paper's layout + side by side with the paper).


rule synthetic_table:
    input:
        evals=lambda wc: expand(
            "results/synthetic/{dataset}/seed{seed}/{learner}/eval.json",
            dataset=SYN_TABLES[wc.table],
            seed=SYN_SEEDS,
            learner=FITTED,
        ),
        paper="workflow/resources/paper_results.csv",
        code=pkg("report.tables", "intervals"),
    output:
        csv=report(
            "results/tables/{table}.csv",
            caption="../report/table.rst",
            category="Tables",
            subcategory="synthetic",
        ),
        md="results/tables/{table}.md",
        vs_paper="results/tables/{table}_vs_paper.md",
        fit_seconds="results/tables/{table}_fit_seconds.csv",
        paired="results/tables/{table}_paired.csv",
    log:
        "results/logs/tables/{table}.log",
    benchmark:
        "results/benchmarks/tables/{table}.tsv"
    wildcard_constraints:
        table="|".join(SYN_TABLES),
    conda:
        ENV_FILE
    threads: 1
    params:
        datasets=lambda wc: SYN_TABLES[wc.table],
        paper_table=lambda wc: wc.table.split("_")[0],
        title=lambda wc: table_title(wc.table),
        metrics=["test_loss", "test_accuracy"],
        compare_metrics=["test_loss"],
        level=INTERVALS["level"],
    script:
        "../scripts/make_table.py"


rule motion_table:
    input:
        evals=[
            setting_file(s, "data", f"{m}/eval.json")
            for s in MAIN_SETTINGS
            for m in FITTED
        ],
        models=[
            setting_file(s, "data", f"{m}/model.npz")
            for s in MAIN_SETTINGS
            for m in FITTED
        ],
        data=main_files("data", "data.npz"),
        paper="workflow/resources/paper_results.csv",
        code=learner_code(*FITTED, extra=("report.tables", "intervals")),
    output:
        csv=report(
            "results/tables/table3_motion.csv",
            caption="../report/table.rst",
            category="Tables",
            subcategory="motion",
        ),
        md="results/tables/table3_motion.md",
        vs_paper="results/tables/table3_motion_vs_paper.md",
        fit_seconds="results/tables/table3_motion_fit_seconds.csv",
    log:
        "results/logs/tables/table3_motion.log",
    benchmark:
        "results/benchmarks/tables/table3_motion.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        **INTERVALS,
        learners=FITTED,
        seeds=MOTION_SEEDS,
        # the models' keys in input order (expand: seed outer, learner inner)
        model_keys=[f"{s}/{m}" for s in MOTION_SEEDS for m in FITTED],
        title=table_title("table3_motion"),
        metrics=["train_loss", "test_loss"],
    script:
        "../scripts/motion_table.py"


rule speedup:
    input:
        data=setting_file(FIRST, "data", "data.npz"),
        timing=setting_file(FIRST, "data", "costs_timing.json"),
        planning=setting_file(FIRST, "library", "planning_timing.json"),
        models=[setting_file(FIRST, "data", f"{m}/model.npz") for m in FITTED],
        code=learner_code(*FITTED, extra=("motion.speedup",)),
    output:
        csv="results/tables/speedup.csv",
        measured="results/tables/speedup_measured.csv",
    log:
        "results/logs/tables/speedup.log",
    benchmark:
        "results/benchmarks/tables/speedup.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        learners=FITTED,
        nominal_adapt_s=MOTION["speedup"]["nominal_adapt_s"],
        nominal_plan_s=MOTION["speedup"]["nominal_plan_s"],
    script:
        "../scripts/speedup.py"


rule speedup_report:
    input:
        csv="results/tables/speedup.csv",
        measured="results/tables/speedup_measured.csv",
        code=pkg("report.motion"),
    output:
        md="results/tables/speedup.md",
        png=report(
            "results/figures/speedup.png",
            caption="../report/speedup.rst",
            category="Motion study",
        ),
        pdf="results/figures/speedup.pdf",
    log:
        "results/logs/tables/speedup_report.log",
    benchmark:
        "results/benchmarks/tables/speedup_report.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        nominal_adapt_s=MOTION["speedup"]["nominal_adapt_s"],
        nominal_plan_s=MOTION["speedup"]["nominal_plan_s"],
    script:
        "../scripts/speedup_report.py"


# Table III with the baselines: the main study's first seed's (its data stage, motion.smk),
# copied where the tables are; a copy runs no package code, so it runs on the local host.
localrules:
    motion_baselines_table,


rule motion_baselines_table:
    input:
        csv=setting_file(FIRST, "data", "table3_baselines.csv"),
        timing=setting_file(FIRST, "data", "table3_baselines_timing.json"),
    output:
        csv="results/tables/table3_baselines.csv",
        timing="results/tables/table3_baselines_timing.json",
    log:
        "results/logs/tables/table3_baselines.log",
    benchmark:
        "results/benchmarks/tables/table3_baselines.tsv"
    conda:
        ENV_FILE
    threads: 1
    shell:
        "(cp {input.csv} {output.csv} && cp {input.timing} {output.timing}) > {log} 2>&1"


rule motion_baselines_report:
    input:
        csv="results/tables/table3_baselines.csv",
        timing="results/tables/table3_baselines_timing.json",
        code=pkg("report.baselines"),
    output:
        md="results/tables/table3_baselines.md",
    log:
        "results/logs/tables/table3_baselines_report.log",
    benchmark:
        "results/benchmarks/tables/table3_baselines_report.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        level=INTERVALS["level"],
    script:
        "../scripts/motion_baselines_report.py"


rule motion_topk:
    input:
        data=setting_file(FIRST, "data", "data.npz"),
        timing=setting_file(FIRST, "data", "costs_timing.json"),
        planning=setting_file(FIRST, "library", "planning_timing.json"),
        models=[setting_file(FIRST, "data", f"{m}/model.npz") for m in FITTED],
        code=learner_code(*FITTED, extra=("selection.topk", "intervals")),
    output:
        csv="results/tables/topk.csv",
        timing="results/tables/topk_timing.csv",
    log:
        "results/logs/tables/topk.log",
    benchmark:
        "results/benchmarks/tables/topk.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        **INTERVALS,
        learners=FITTED,
        k_max=MOTION["topk_max"],
    script:
        "../scripts/motion_topk.py"


rule motion_topk_report:
    input:
        timing="results/tables/topk_timing.csv",
        selection="results/tables/table3_baselines_timing.json",
        code=pkg("report.topk", "report.plots"),
    output:
        md="results/tables/topk.md",
        png=report(
            "results/figures/topk.png",
            caption="../report/topk.rst",
            category="Motion study",
        ),
        pdf="results/figures/topk.pdf",
    log:
        "results/logs/tables/topk_report.log",
    benchmark:
        "results/benchmarks/tables/topk_report.tsv"
    conda:
        ENV_FILE
    threads: 1
    params:
        learners=FITTED,
        k_max=MOTION["topk_max"],
        level=INTERVALS["level"],
    script:
        "../scripts/motion_topk_report.py"
