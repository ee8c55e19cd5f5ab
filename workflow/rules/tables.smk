# Stage 3: tables (CSV + Markdown in the paper's layout + side by side with the paper).


rule synthetic_table:
    input:
        evals=lambda wc: expand(
            "results/synthetic/{dataset}/seed{seed}/{learner}/eval.json",
            dataset=SYN_TABLES[wc.table],
            seed=SYN_SEEDS,
            learner=LEARNERS,
        ),
        paper="workflow/resources/paper_results.csv",
    output:
        csv="results/tables/{table}.csv",
        md="results/tables/{table}.md",
        vs_paper="results/tables/{table}_vs_paper.md",
        fit_seconds="results/tables/{table}_fit_seconds.csv",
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
    script:
        "../scripts/make_table.py"
