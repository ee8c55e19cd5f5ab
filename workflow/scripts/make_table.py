"""Aggregate eval.json files into a table: CSV, paper-layout Markdown, comparison, timings."""

import pandas as pd

from primsel.io import read_json, write_csv, write_text
from primsel.report.tables import (
    compare_with_paper,
    comparison_markdown,
    metric_tables_markdown,
    summarise,
)
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

records = [read_json(p) for p in snakemake.input.evals]
summary = summarise(records)
datasets = list(snakemake.params.datasets)
title = snakemake.params.title
write_csv(snakemake.output.csv, summary)
write_text(
    snakemake.output.md,
    metric_tables_markdown(summary, snakemake.params.metrics, datasets, title),
)
paper = pd.read_csv(snakemake.input.paper)
cmp = compare_with_paper(
    summary, paper, snakemake.params.paper_table, metrics=tuple(snakemake.params.compare_metrics)
)
write_text(snakemake.output.vs_paper, comparison_markdown(cmp, f"{title}: ours vs the paper"))
# Timings vary between runs; they live apart from the deterministic tables.
times = summarise(records, metrics=("fit_seconds",))
write_csv(snakemake.output.fit_seconds, times)
log.info("%d records -> %s\n%s", len(records), snakemake.output.csv, summary.to_string())
