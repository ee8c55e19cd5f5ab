"""Render the speedup table and figure from the speedup data files."""

import pandas as pd

from primsel.io import write_text
from primsel.report.motion import plot_speedup, speedup_markdown
from primsel.runtime import setup_logging

log = setup_logging(snakemake.log[0])
p = snakemake.params
df = pd.read_csv(snakemake.input.csv).merge(pd.read_csv(snakemake.input.measured), on="learner")
rows = df.to_dict("records")
write_text(snakemake.output.md, speedup_markdown(rows, p.nominal_adapt_s, p.nominal_plan_s))
plot_speedup(rows, snakemake.output.png, snakemake.output.pdf)
