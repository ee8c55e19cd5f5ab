"""Aggregate eval.json files into a table: CSV, paper-layout Markdown, paired comparisons
over seeds, comparison with the paper, timings."""

import pandas as pd

from primsel.intervals import seed_comparison_rows
from primsel.io import read_json, write_csv, write_text
from primsel.report.tables import (
    compare_with_paper,
    comparison_markdown,
    metric_tables_markdown,
    seed_comparison_markdown,
    summarise,
    timing_markdown,
)
from primsel.runtime import limit_threads, setup_logging
from primsel.selection.registry import COST_PREDICTORS

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
records = [read_json(path) for path in snakemake.input.evals]
summary = summarise(records)
datasets = list(p.datasets)
write_csv(snakemake.output.csv, summary)
paired = pd.DataFrame(seed_comparison_rows(records, COST_PREDICTORS, level=p.level))
write_csv(snakemake.output.paired, paired)
# Timings vary between runs; they live apart from the deterministic tables.
times = summarise(records, metrics=("fit_seconds", "select_seconds"))
write_csv(snakemake.output.fit_seconds, times)
write_text(
    snakemake.output.md,
    "\n".join(
        [
            metric_tables_markdown(summary, p.metrics, datasets, p.title),
            seed_comparison_markdown(paired, datasets, p.level),
            timing_markdown(times, datasets),
        ]
    ),
)
paper = pd.read_csv(snakemake.input.paper)
cmp = compare_with_paper(summary, paper, p.paper_table, metrics=tuple(p.compare_metrics))
write_text(snakemake.output.vs_paper, comparison_markdown(cmp, f"{p.title}: ours vs the paper"))
log.info("%d records -> %s\n%s", len(records), snakemake.output.csv, summary.to_string())
