"""Combine a sweep's cells: a table (mean ± std over seeds per value) and a plot."""

import pandas as pd

from primsel.io import write_csv, write_text
from primsel.report.plots import plot_sweep
from primsel.report.tables import fmt, markdown_table, method_label
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

df = pd.concat([pd.read_csv(p) for p in snakemake.input.evals], ignore_index=True)
g = df.groupby(["learner", "value"], sort=False)["test_loss"]
table = g.agg(test_loss_mean="mean", test_loss_std="std", n_seeds="count").reset_index()
table["test_loss_std"] = table["test_loss_std"].fillna(0.0)
table.insert(0, "param", snakemake.params.param)
write_csv(snakemake.output.csv, table)
values = snakemake.params.values
rows = []
for learner in dict.fromkeys(table["learner"]):
    sub = table[table["learner"] == learner].set_index("value")
    rows.append(
        [method_label(learner, " *")]
        + [fmt(sub.at[v, "test_loss_mean"], sub.at[v, "test_loss_std"]) for v in values]
    )
title = f"Sweep of {snakemake.params.param} on {snakemake.params.dataset}: test loss"
write_text(
    snakemake.output.md,
    f"## {title}\n\n" + markdown_table(["Learner"] + [f"{v:g}" for v in values], rows),
)
plot_sweep(table, snakemake.params.param, title, snakemake.output.png, snakemake.output.pdf)
log.info("\n%s", table.to_string())
