"""Render the library-size scaling summary and figure from its data files."""

import pandas as pd

from primsel.io import read_json, write_text
from primsel.report.plots import plot_library_scaling
from primsel.report.scaling import scaling_markdown
from primsel.runtime import setup_logging

log = setup_logging(snakemake.log[0])
losses = pd.read_csv(snakemake.input.csv)
times = pd.read_csv(snakemake.input.timing)
adapt = read_json(snakemake.input.adapt_timing)
adapt_s = adapt["trial_seconds"] / adapt["trials"]
md = scaling_markdown(
    losses, times, adapt_s, snakemake.params.nominal_adapt_s, snakemake.params.level
)
write_text(snakemake.output.md, md)
plot_library_scaling(losses, times, snakemake.output.png, snakemake.output.pdf)
