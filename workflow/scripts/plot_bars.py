"""Bar chart of the synthetic tables (test loss, mean ± std over seeds)."""

import pandas as pd

from primsel.report.plots import plot_loss_bars
from primsel.report.tables import table_title
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

tables = {
    table_title(title): pd.read_csv(path)
    for title, path in zip(snakemake.params.titles, snakemake.input.tables, strict=True)
}
plot_loss_bars(tables, snakemake.output.png, snakemake.output.pdf)
log.info("wrote %s", snakemake.output.png)
