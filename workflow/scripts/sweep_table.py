"""Combine a sweep's cells: a table of test losses with intervals, and a plot."""

import pandas as pd

from primsel.io import write_csv, write_text
from primsel.report.plots import plot_sweep
from primsel.report.sweeps import sweep_markdown
from primsel.runtime import limit_threads, setup_logging
from primsel.sweeps.cells import sweep_table

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
evals = pd.concat([pd.read_csv(f) for f in snakemake.input.evals], ignore_index=True)
table = sweep_table(evals, p.level)
write_csv(snakemake.output.csv, table)
title = f"Sweep of {p.param} on {p.dataset}: test loss"
write_text(snakemake.output.md, sweep_markdown(table, p.values, title, p.level))
plot_sweep(table, p.param, title, snakemake.output.png, snakemake.output.pdf)
log.info("\n%s", table.to_string())
