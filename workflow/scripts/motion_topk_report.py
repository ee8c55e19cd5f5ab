"""Render the top-k table and figure from the top-k data file."""

import pandas as pd

from primsel.io import read_json, write_text
from primsel.report.plots import plot_topk
from primsel.report.topk import topk_markdown
from primsel.runtime import setup_logging

log = setup_logging(snakemake.log[0])
p = snakemake.params
df = pd.read_csv(snakemake.input.timing)
select_s = read_json(snakemake.input.selection)["selection_seconds_median"]
md = topk_markdown(df, p.learners, p.k_max, float(df["plan_s"].iloc[0]), p.level, select_s)
write_text(snakemake.output.md, md)
plot_topk(df, snakemake.output.png, snakemake.output.pdf)
