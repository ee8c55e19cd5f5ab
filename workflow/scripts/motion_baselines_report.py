"""Render Table III with the baselines from its data files."""

import pandas as pd

from primsel.io import read_json, write_text
from primsel.report.baselines import baselines_markdown
from primsel.runtime import setup_logging

log = setup_logging(snakemake.log[0])
table = pd.read_csv(snakemake.input.csv)
seconds = read_json(snakemake.input.timing)["selection_seconds_median"]
write_text(snakemake.output.md, baselines_markdown(table, seconds, snakemake.params.level))
